"""The findings of docs/DEVIATIONS.md#findings, measured on the three models.

Rules: (a) the wrong-way lateral cue of aileron-step is larger in the report's own equations
than in the program, because the +g phi_hp compensation of the cab's roll tilt reaches the cab
only through the 2 s translational washout; KR12 has no visible effect, the half-scale roll cue
reduces it, KY1 alone makes it worse. (b) The rotational washout's MUL product floors to 0
below 2^16 / w(KP24) angle words (Part 2 lines 220-226, 260-266): after long enough the
emulator's pitch and roll sit on that stop, the float model at 0. (c) Return to ground (Part 2
lines 142-156) clears only the Euler rates and angles; the body filters' stored angles come
back as a cab attitude with the aircraft at rest.
"""
import numpy as np
import pytest

from kss747 import findings
from kss747 import variables as V


@pytest.fixture(scope="module")
def lateral():
    return findings.lateral_cue()


def test_the_report_gives_the_larger_wrong_way_lateral_cue(lateral):
    prog, written = lateral["program (emulator)"], lateral["as written"]
    assert written[0] < prog[0] < -0.3 and written[1] < prog[1]      # mean and minimum
    assert lateral["as written, every program choice"] == pytest.approx(prog, abs=0.02)


def test_the_compensation_reaches_the_cab_through_the_washout_only_in_part(lateral):
    tilt = lateral["as written: the tilt alone"][0]
    shift = lateral["as written: the translation alone"][0]
    bare = lateral["as written, no +g phi_hp compensation"][0]
    assert tilt < -1.0 and 0 < shift < 0.4 * -tilt                   # cancels under 40 %
    assert bare < lateral["as written"][0]                            # it does help a little


def test_kr12_none_half_scale_less_ky1_more(lateral):
    written = lateral["as written"][0]
    assert lateral["as written, KR12 alone"][0] == pytest.approx(written, abs=0.01)
    assert lateral["as written, half-scale roll cue alone"][0] > written + 0.3
    assert lateral["as written, KY1 alone"][0] < written - 0.2


def test_the_washout_stops_on_one_lsb_of_its_product():
    assert findings.dead_zone_words("KP24") == findings.dead_zone_words("KR23") == 199
    d = findings.dead_zone(900.0)
    for name in ("MPITCHSM", "MROLLSM"):
        assert d[f"{name}_end_words"] == d["stop_words"]             # exactly on the stop
        assert d[f"{name}_stopped_from_s"] < 800.0
        assert abs(d[f"{name}_written_deg"]) < 0.02                   # the float washes on
    assert d["stop_deg"] == pytest.approx(199 * V.VARIABLES["MPITCHSM"].lsb * 180 / np.pi)
    assert d["MPITCHC_emulator_deg"] == pytest.approx(d["stop_deg"], abs=0.01)


def test_return_to_ground_leaves_the_body_filters_to_tilt_the_cab_again():
    r = findings.return_to_ground(90.0)
    assert abs(r["MPITCHSM_at_release_deg"]) < 0.1 and abs(r["MROLLSM_at_release_deg"]) < 0.1
    assert abs(r["MPITCHM_at_release_deg"]) > 1 and abs(r["MROLLM_at_release_deg"]) > 1
    assert r["MPITCHC_emulator_at_60s_deg"] == pytest.approx(-3.4, abs=0.1)
    assert r["MROLLC_emulator_at_60s_deg"] == pytest.approx(-1.6, abs=0.1)
    assert r["MPITCHC_float_at_60s_deg"] == pytest.approx(r["MPITCHC_emulator_at_60s_deg"],
                                                          abs=0.1)
    assert r["MPITCHC_written_at_60s_deg"] == pytest.approx(-3.4, abs=0.1)   # the equations'
