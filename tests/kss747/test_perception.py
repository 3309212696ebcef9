"""Perceived motion (kss747.perception): the vestibular models, thresholds and false cues,
and their block in ``kss747 compare``."""
from __future__ import annotations

import json

import numpy as np
import pytest
from click.testing import CliRunner
from scipy import signal

from kss747 import cues, harness, perception
from kss747.cli import cli
from kss747.frame import FRAME_S
from kss747.variables import G


def gain(num, den, w: float) -> float:
    return abs(np.polyval(num, 1j * w) / np.polyval(den, 1j * w))


@pytest.mark.parametrize("name", perception.sets())
def test_canals_pass_mid_frequencies_and_wash_out_sustained_rates(name):
    """Both canal models (Telban-Cardullo; Merfeld's observer, tau 5.7 s, adaptation 80 s):
    gain about 1 at 1 rad/s, below 0.2 at 0.01 rad/s; the otolith passes a sustained
    specific force at gain 1. The 20 Hz filters agree with their s-domain forms at 1 rad/s."""
    (cn, cd), (on, od) = perception.transfer_functions(name)
    assert gain(cn, cd, 1.0) == pytest.approx(1.0, abs=0.05)
    assert gain(cn, cd, 0.01) < 0.2
    assert gain(on, od, 0.0) == pytest.approx(1.0)
    b, a = perception._discrete(cn, cd)
    _, h = signal.freqz(b, a, worN=[1.0 * FRAME_S])
    assert abs(h[0]) == pytest.approx(gain(cn, cd, 1.0), rel=1e-3)


def test_rest_is_perceived_as_rest_from_the_first_frame():
    """1 g down at rest is perceived as 1 g from frame 0 (filters start in steady state): no
    perceived change of the aircraft or of the commanded cab motion; the achieved cab moves by
    MOTOUT's rest error (its words at rest are 1-2 LSB, 30-61 um, off the neutral words the
    base starts from), a perceived change under 2 % of every threshold. No time above
    threshold, no false cue."""
    f = harness.fly("rest", 10.0)
    a = perception.assess(f)
    commanded = perception.perceive(cues.cab(f.si)) - perception.REST
    assert np.max(np.abs(a.aircraft)) < 1e-9 and np.max(np.abs(commanded)) < 1e-9
    assert np.all(np.max(np.abs(a.simulator), axis=0) < 0.02 * perception.thresholds())
    j = a.as_json()
    assert all(v["simulator_above_s"] == 0 for v in j["axes"].values()) and not a.false


def test_thresholds_are_the_cited_ones():
    th = perception.thresholds()
    assert np.degrees(th[:3]) == pytest.approx([3.0, 3.6, 2.6])
    assert th[3:] == pytest.approx([0.17, 0.17, 0.28])


def test_false_cue_definition():
    """Above threshold and of the opposite sign to the aircraft's; one interval per run of
    frames, with its peak."""
    air = np.zeros((6, 6))
    sim = np.zeros((6, 6))
    air[:, 4] = 0.01                       # the aircraft a little to the right
    sim[1:4, 4] = [-0.2, -0.5, -0.3]       # the cab well to the left: a false cue
    sim[5, 4] = 0.9                        # same sign: no false cue
    sim[2, 0] = -1.0                       # above threshold, aircraft zero: not opposite
    (f,) = perception.false_cues(air, sim)
    assert (f.axis, f.start_s, f.end_s, f.peak) == ("fy", FRAME_S, 3 * FRAME_S, -0.5)


def test_aileron_step_roll_entry_gives_a_false_lateral_cue():
    """Section 9.2: during the roll entry of Fig. 1 the cab's roll, whose gravity component
    the program's sway does not cancel, gives a leftward perceived specific force while the
    aircraft's (coordinated) is slightly to the right: a false lateral cue, in both sets."""
    flight = harness.fly("aileron-step", 20.0)
    for name in perception.sets():
        entry = [f for f in perception.assess(flight, name).false
                 if f.axis == "fy" and 1.0 <= f.start_s <= 3.0]
        assert entry, name
        assert entry[0].peak < -perception.thresholds()[4] and entry[0].aircraft > 0


def test_cues_are_the_cabs_achieved_motion_commanded_beside():
    """The simulator side is cues.flight_cab: the cab motion the base achieves (Flight.achieved,
    docs/motion-base.md#achieved); cues.cab is the commanded one, Flight.cab_specific_force and the
    body rates of MYAWSM, MPITCHSM, MROLLSM. The assessment names its source."""
    f = harness.fly("aileron-step", 5.0)
    c = cues.flight_cab(f)
    assert c.source == cues.SOURCE_ACHIEVED
    assert np.array_equal(c.specific_force, f.achieved.specific_force)
    assert np.array_equal(c.rates, f.achieved.rates)
    assert c.specific_force[0] == pytest.approx([0, 0, -G], abs=1e-3)
    m = cues.cab(f.si)
    assert m.source == cues.SOURCE_COMMANDED
    assert np.array_equal(m.specific_force, f.cab_specific_force)
    assert perception.assess(f).as_json()["simulator_cues"] == cues.SOURCE_ACHIEVED


def test_compare_json_lists_false_cues_per_scenario():
    r = CliRunner().invoke(cli, ["compare", "--scenario", "aileron-step", "--seconds", "10",
                                  "--json"])
    assert r.exit_code == 0, r.output
    p = json.loads(r.stdout)["scenarios"]["aileron-step"]["perceived_motion"]
    assert p["vestibular_set"] == perception.DEFAULT_SET
    assert set(p["axes"]) == set(perception.AXES)
    assert any(f["axis"] == "fy" for f in p["false_cues"])
    text = CliRunner().invoke(cli, ["compare", "--scenario", "aileron-step", "--seconds", "10"])
    assert "perceived motion, scenario aileron-step" in text.output
    assert "false cue fy:" in text.output
