"""Section 12 checked (docs/motion-base.md#section-12): in linear operation the lead terms cancel
the base's lag, so the achieved pose follows the uncompensated motion x_m half a frame late (the
hold): within the derived tolerance on every axis of every named scenario with linear frames, with
gain 1 and the hold's 25 ms where the motion is large, against about B + 25 ms = 305 ms for the
same base without the lead terms."""
import numpy as np
import pytest

from kss747 import base, catalog, compare, harness
from kss747 import lead_lag as LL

ACT = base.actuator()
LINEAR = [n for n in catalog.scenario_names() if n != "rest"]
"""Every named scenario with a motion (rest has none)."""
ROUGH = ("turbulence",)
"""Motion with power above 3 rad/s, where the lead over-compensates the held lag (up to 1.20
times: ``lead_lag.cab_response``, tests/kss747/test_omct.py): the fitted gain is up to 1.015 and the
delay without the lead terms up to 322.5 ms; the derived tolerance holds all the same."""


@pytest.fixture(scope="module")
def looky():
    return compare.looky_error_lsb()


def test_the_error_gains_follow_from_the_base():
    """F(z) -> B T / 2 at low frequency (the backward differences lag the derivatives by half
    a frame), its peak 0.0101 s^2; the held lag's gain peaks at 1.0057 (zeta = 0.667)."""
    sup_f, sup_g = LL.sup_gains()
    assert sup_f == pytest.approx(0.01012, abs=1e-5) and sup_g == pytest.approx(1.0057, abs=1e-4)
    num, den = LL.hold_and_lag()
    z = np.exp(1j * 1e-2 * 0.05)
    g = np.polyval(num, z) / np.polyval(den, z)
    d = (1 - 1 / z) / 0.05
    f = (g * (1 + ACT.b * d + ACT.a * d * d) - (1 + 1 / z) / 2) / d**2
    assert abs(f) == pytest.approx(ACT.b * 0.05 / 2, rel=0.1)


def test_linear_frames_leave_two_seconds_after_a_limit():
    limits = {"x": np.zeros((100, 6), bool)}
    limits["x"][10, 3] = True
    mask = LL.linear_frames(limits)
    assert mask[:10].all() and not mask[10:50].any() and mask[50:].all()
    held = np.zeros(100, bool)
    held[60:62] = True
    assert not LL.linear_frames(limits, held)[60:102].any()


@pytest.mark.parametrize("name", LINEAR)
def test_the_achieved_motion_follows_the_uncompensated_one(name, looky):
    flight = harness.fly(name, 60.0)
    assert LL.linear_frames(flight.achieved.limits, flight.discretes["freeze"]).sum() > 800
    for axis, r in LL.check_against_theory(flight, looky).items():
        if r.signal < (1e-3 if axis in "xyz" else 1e-4):
            continue                                    # this axis hardly moves
        assert r.error <= r.tolerance, (axis, r)
        if r.signal >= (0.05 if axis in "xyz" else 0.01):       # a large motion
            assert r.error < r.lag_error / 2, (axis, r)        # the lead does something
            if name in ROUGH:
                continue
            assert abs(r.gain - 1) < 0.01 and abs(r.delay - 0.025) <= 0.0075, (axis, r)
            assert abs(r.lag_delay - (ACT.b + 0.025)) <= 0.015, (axis, r)


def test_a_base_the_lead_does_not_fit_fails_the_check(looky, monkeypatch):
    """Mutation: a base half as fast as the program assumes (A x 4, B x 2: the same zeta) is
    not cancelled: the error leaves the tolerance, the motion comes late."""
    slow = base.Actuator(4 * ACT.a, 2 * ACT.b, ACT.speed_max, ACT.acceleration_max,
                         ACT.leg_min, ACT.leg_max)
    with monkeypatch.context() as patch:
        patch.setattr(base, "actuator", lambda geometry=None: slow)
        flight = harness.fly("aileron-step", 60.0)
    rows = LL.check_against_theory(flight, looky)
    assert rows["y"].error > 3 * rows["y"].tolerance and rows["y"].delay > 0.1
