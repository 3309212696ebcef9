"""The motion base as hardware (docs/motion-base.md#achieved): six second-order actuators read off
the program's lead constants, driven by MOTOUT's words through a zero-order hold, their limits, the
achieved pose by forward kinematics and the cab's specific force and rates."""
import math

import numpy as np
import pytest
from scipy import signal

from kss747 import achieved as ach
from kss747 import base, catalog, harness, motout
from kss747 import platform as pf
from kss747 import variables as V

ACT = base.actuator()
G = pf.default_geometry()


def test_the_base_is_read_off_the_lead_constants():
    """Section 12: x_c = x_m + B x_m' + A x_m'' cancels 1 / (1 + B s + A s^2); Table 2's
    KP19 = KR19 = 0.28 s and KP20 = 0.044 s^2 give omega = 1/sqrt(A), zeta = B omega / 2."""
    assert base.lead_constants() == (0.044, 0.28)
    assert ACT.omega == pytest.approx(4.7673, abs=1e-4) == 1 / math.sqrt(0.044)
    assert ACT.zeta == pytest.approx(0.6674, abs=1e-4) == 0.28 / (2 * math.sqrt(0.044))
    assert (ACT.speed_max, ACT.leg_min, ACT.leg_max) == (G.leg_speed_max, G.leg_min, G.leg_max)


def test_the_leg_acceleration_limit_is_table_1s_heave_acceleration_at_neutral():
    """0.75 g in heave needs the most leg acceleration at neutral (as 0.91 m/s the most speed)."""
    heave = np.max(np.abs(pf.jacobian(np.zeros(6), G)[:, 2]))
    assert ACT.acceleration_max == pytest.approx(0.75 * 9.81 * heave) == pytest.approx(6.335,
                                                                                      abs=1e-3)


def test_a_small_step_is_the_second_order_lag_exactly():
    """A 1 cm step (no limit reached): the frame-end samples of the analytic step response of
    1 / (1 + B s + A s^2), to 1e-9 m; its overshoot exp(-pi zeta / sqrt(1 - zeta^2)) = 6.1 %."""
    commands = np.full((100, 6), G.neutral_lengths[0])
    commands[1:] += 0.01
    r = base.respond(commands, ACT)
    t = np.arange(99) * 0.05
    _, step = signal.step(signal.TransferFunction([1.0], [0.044, 0.28, 1.0]), T=t)
    np.testing.assert_allclose(r.legs[1:, 0] - commands[0, 0], 0.01 * step, atol=1e-9)
    assert not r.flags.any()
    overshoot = math.exp(-math.pi * ACT.zeta / math.sqrt(1 - ACT.zeta**2))
    assert (r.legs[:, 0].max() - commands[-1, 0]) / 0.01 == pytest.approx(overshoot, abs=0.01)


def test_the_limits_act_and_say_so():
    """A 0.6 m step: the acceleration and then the speed limit; a command past the stroke: the
    end stop, where the leg rests."""
    commands = np.full((60, 6), G.neutral_lengths[0])
    commands[1:, 0] += 0.6
    commands[1:, 1] = G.leg_max + 0.3
    r = base.respond(commands, ACT)
    rates = np.diff(r.legs[:, 0]) / 0.05
    assert np.abs(r.rates).max() <= ACT.speed_max * (1 + 1e-12)
    assert rates.max() == pytest.approx(ACT.speed_max, rel=1e-6)
    assert r.flags[2, 0] & base.ACCELERATION and (r.flags[:, 0] & base.VELOCITY).any()
    assert not r.flags[:2].any()                        # the hold: frame 1's word acts after it
    assert r.legs[:, 1].max() == G.leg_max and r.flags[-1, 1] & base.END_STOP
    assert r.rates[-1, 1] == 0.0
    assert not r.flags[:, 2:].any()


def test_the_soft_stop_margin_covers_the_lags_worst_overshoot():
    """No command MOTOUT's speed limit allows overshoots a bound it holds by more than 23.6 mm
    (the linear programme); MOTOUT's soft stops lie 30 mm inside the stroke ends. A ramp at the
    leg speed that stops at a bound overshoots it by less."""
    worst = base.worst_overshoot(ACT)
    assert worst == pytest.approx(0.0236, abs=2e-4) and worst < motout.MARGIN
    ramp = G.neutral_lengths[0] + np.minimum(np.arange(120) * ACT.speed_max * 0.05, 0.5)
    r = base.respond(np.repeat(ramp[:, None], 6, axis=1), ACT)
    assert 0.01 < r.legs[:, 0].max() - ramp[-1] <= worst


def test_the_achieved_pose_is_the_forward_kinematics_of_the_legs():
    f = harness.fly("aileron-step", 20.0)
    a = f.achieved
    np.testing.assert_allclose(pf.leg_lengths(a.poses), a.legs, atol=1e-9)
    fk = pf.forward(a.legs[:50])
    np.testing.assert_allclose(fk.poses, a.poses[:50], atol=1e-9)
    central = (a.poses[2:, :3] - a.poses[:-2, :3]) / 0.1           # the twist's v, roughly
    assert np.abs(central - a.velocity[1:-1]).max() < 0.01
    np.testing.assert_allclose(np.einsum("nij,nj->ni", pf.jacobian(a.poses)[:, :, :3],
                                         a.velocity)[:1], a.leg_rates[:1], atol=1e-12)


def test_a_flight_carries_the_actuator_legs_and_the_achieved_motion():
    f = harness.fly("rest", 2.0)
    k = motout.image_constants(harness.build_image())
    words = np.stack([V.signed_words(f.words[n]) for n in motout.LEGS], axis=1)
    np.testing.assert_array_equal(f.actuator_legs, k.lengths_m(words))
    a = f.achieved
    assert np.abs(a.poses).max() < 1e-4 and np.abs(a.rates).max() < 1e-4
    np.testing.assert_allclose(a.specific_force, np.tile([0, 0, -V.G], (f.frames, 1)),
                               atol=5e-3)      # the rest words lie 1-2 steps off the neutral
    assert set(a.limits) == set(ach.LIMITS) and a.limited_frames() == {}


def test_the_cab_feels_the_surge_onset():
    """surge-step: the achieved x specific force follows the commanded cab's (harness's)
    within 0.3 m/s^2 once the onset is past (the lag and the hold shift it a frame)."""
    f = harness.fly("surge-step", 20.0)
    achieved = f.achieved.specific_force[:, 0]
    commanded = f.cab_specific_force[:, 0]
    assert achieved.max() > 1.0
    assert np.abs(achieved[80:] - commanded[80:]).max() < 0.3


COMMANDS_OUTSIDE = ("touchdown", "liftoff", "return-to-ground")
"""The named scenarios whose commanded legs (float transform) leave the stroke."""


@pytest.mark.parametrize("name", catalog.scenario_names())
def test_no_achieved_leg_leaves_its_stroke(name):
    """docs/motion-base.md#achieved: in every named scenario, flown or kinematic, every achieved leg
    stays within the stroke without touching an end stop, also where the float transform of
    the commands leaves it (touchdown above the stroke, liftoff and return-to-ground below)."""
    f = harness.fly(name, 60.0)
    legs = f.achieved.legs
    assert legs.min() > G.leg_min and legs.max() < G.leg_max
    assert not f.achieved.limits["end stop"].any()
    outside = f.legs.min() < G.leg_min or f.legs.max() > G.leg_max
    assert outside == (name in COMMANDS_OUTSIDE)


@pytest.mark.parametrize("call", [
    lambda: base.respond(None, ACT), lambda: base.respond(np.zeros((3, 5)), ACT),
    lambda: base.respond(np.full((2, 6), np.nan), ACT), lambda: base.respond(np.ones((2, 6)), 1),
    lambda: base.respond(np.ones((2, 6)), ACT, start=[1, 2]),
    lambda: base.respond(np.ones((2, 6)), ACT, substeps=0),
    lambda: ach.achieved(np.ones((2, 6)) * 2.6, geometry="x"),
    lambda: motout.run_block(np.zeros((2, 5), np.uint16), harness.build_image()),
    lambda: motout.run_block(np.zeros((2, 6), np.uint16), None),
    lambda: motout.run_block([[-1] * 6], harness.build_image()),
    lambda: motout.constants("x"), lambda: motout.block_words([[np.inf] * 6]),
])
def test_bad_arguments_are_kss747_argument_errors(call):
    from kss747.errors import Kss747ArgumentError, Kss747ArgumentTypeError
    with pytest.raises((Kss747ArgumentError, Kss747ArgumentTypeError)):
        call()
