"""The output program in ``kss747 timing`` (docs/timing.md): MOTOUT accounted as a program of
its own, with the LOOKY calls it makes, per frame in ``--json``; the gap to Table 3's 7.0 ms
and what the output program closes of it."""
import json

import numpy as np
import pytest
from click.testing import CliRunner

from kss747 import harness, output_timing, timing_text
from kss747 import timing_report as tr
from kss747.cli import cli
from sigma2.state import Counter
from sigma2.timing import DEFAULT_TIMING


@pytest.fixture(scope="module")
def freeze_report():
    """The freeze scenario (12 s): MAINMN2 skips its LOOKY calls in 40 frames, MOTOUT never."""
    return tr.from_flight(harness.fly("freeze", 12.0, profile=True), DEFAULT_TIMING)


def test_the_looky_calls_are_counted_per_caller(freeze_report):
    r = freeze_report
    frozen = int(np.sum(r.paths == "freeze"))
    assert frozen == 40
    assert r.looky_calls == {"MAINMN1": 0, "MAINMN2": 6 * (r.frames - frozen),
                             "EXEC": 0, "MOTOUT": 6 * r.frames}
    looky = r.counts[:, r.programs.index("LOOKY"), Counter.INSTRUCTIONS]
    assert looky.sum() == 8 * sum(r.looky_calls.values())


def test_the_split_adds_up_to_the_frame(freeze_report):
    r = freeze_report
    s = output_timing.split(r, r.looky_calls)
    us = dict(zip(r.programs, r.microseconds.T))
    assert s.output_calls == 6 and s.call_us == pytest.approx(17.2, abs=0.05)
    np.testing.assert_allclose(s.output, us["MOTOUT"] + 6 * s.call_us)
    np.testing.assert_allclose(s.motion + s.output + us["EXEC"] + us["other"], r.frame_us)
    frozen = r.paths == "freeze"                           # MAINMN1 4, MAINMN2 6 instructions
    np.testing.assert_allclose(s.motion[frozen], us["MAINMN1"][frozen] + us["MAINMN2"][frozen])


def test_timing_json_lists_motout_per_frame_and_the_gap():
    result = CliRunner().invoke(cli, ["timing", "--scenario", "aileron-step", "--seconds", "3",
                                       "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    per = data["per_frame"]
    assert "MOTOUT" in data["programs"] and len(per["programs"]["MOTOUT"]["instructions"]) == 60
    assert min(per["programs"]["MOTOUT"]["instructions"]) > 1400
    summary = data["summary"]
    assert summary["output_looky_calls_per_frame"] == 6
    np.testing.assert_allclose(np.add(per["motion_microseconds"], per["output_microseconds"])
                               + np.array(per["programs"]["EXEC"]["microseconds"]),
                               per["frame_microseconds"])
    gap = summary["gap"]
    assert gap["gap_ms"] == pytest.approx(7.0 - gap["without_output_ms"])
    assert gap["left_ms"] == pytest.approx(gap["gap_ms"] - gap["output_ms"])
    assert 0.6 < gap["closed_share"] < 0.75 and summary["motion_ms"] == pytest.approx(2.1, 0.05)


def test_the_text_names_both_programs_and_the_gap(freeze_report):
    text = timing_text.format_text(freeze_report)
    assert "motion programs (MAINMN1 + MAINMN2 + their LOOKY calls): modelled" in text
    assert "output program (MOTOUT + its 6 LOOKY calls): modelled" in text
    assert "the output program closes" in text and "ms remain" in text
