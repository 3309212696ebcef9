"""What the pilot gets, downstream (docs/fly.md#outputs): ``kss747 fly`` reports the achieved stroke
(never over 100 %) beside the commanded one and the frames where limiting acted; ``--out`` and
``--csv`` carry the achieved motion; the cue metrics come from the achieved cab motion."""
import re

import numpy as np
import pytest
from click.testing import CliRunner

from kss747 import harness, motout
from kss747.cli import cli
from kss747.cues import cue_errors
from kss747.sweep import stroke_used


def fly(*args):
    result = CliRunner().invoke(cli, ["fly", *args])
    assert result.exit_code == 0, result.output
    return result.output


@pytest.mark.slow
def test_fly_reports_the_achieved_stroke_and_the_limiting():
    """touchdown: the commands would drive a leg 179 % of the way to a stroke end; the base
    achieves 82 %; MOTOUT's soft stop and leg speed acted, and the base's velocity limit."""
    out = fly("--scenario", "touchdown")
    achieved = float(re.search(r"leg stroke used : achieved ([\d.]+) %", out).group(1))
    commanded = float(re.search(r"\n +commanded ([\d.]+) %", out).group(1))
    flight = harness.fly("touchdown", 60.0)
    assert achieved == round(stroke_used(flight.achieved.legs, flight.geometry), 1) < 100
    assert commanded == round(stroke_used(flight.legs, flight.geometry), 1) > 160
    limiting = re.search(r"limiting        : (.*)", out).group(1)
    for name, frames in flight.achieved.limited_frames().items():
        assert f"{name} {len(frames)} frame(s) from {flight.t[frames[0]]:.2f} s" in limiting
    assert "leg speed" in limiting and "velocity" in limiting
    assert "limiting        : none acted" in fly("--scenario", "rest", "--seconds", "1")


def test_the_saved_flight_carries_the_achieved_motion(tmp_path):
    path = tmp_path / "f.npz"
    fly("--scenario", "aileron-step", "--seconds", "5", "--out", str(path))
    saved = np.load(path)
    flight = harness.fly("aileron-step", 5.0)
    for i in range(6):
        np.testing.assert_array_equal(saved[f"achieved_leg{i + 1}"], flight.achieved.legs[:, i])
    np.testing.assert_array_equal(saved["achieved_phi"], flight.achieved.poses[:, 5])
    np.testing.assert_array_equal(saved["achieved_fz"], flight.achieved.specific_force[:, 2])
    np.testing.assert_array_equal(saved["achieved_q"], flight.achieved.rates[:, 1])
    legzero = motout.image_constants(harness.build_image()).legzero_m   # MLEG1: m from it
    np.testing.assert_allclose(saved["MLEG1"] + legzero, flight.actuator_legs[:, 0], atol=1e-12)
    csv = tmp_path / "f.csv"
    fly("--scenario", "aileron-step", "--seconds", "5", "--csv", str(csv))
    header = csv.read_text().splitlines()[2].split(",")
    assert {"achieved_leg6", "achieved_x", "achieved_fx", "achieved_r"} <= set(header)


def test_the_cues_are_the_achieved_cab_motions_with_the_commanded_beside():
    """The cue errors (the sweep's and compare's) of the achieved cab motion against the
    aircraft at the program's pilot station, the commanded ones beside (cmd_)."""
    flight = harness.fly("aileron-step", 20.0)
    cues = cue_errors(flight)
    d = flight.achieved.specific_force[:, 0] - flight.history.aircraft["fx_station"]
    assert cues["fx_peak_m_s2"] == np.max(np.abs(d))
    d = flight.cab_specific_force[:, 0] - flight.history.aircraft["fx_station"]
    assert cues["cmd_fx_peak_m_s2"] == np.max(np.abs(d))
    assert cues["p_peak_rad_s"] != cues["cmd_p_peak_rad_s"]
