"""Sign, axis, unit and scale conventions of the whole flight chain: scenario -> MAINMN1/MAINMN2
on the emulated Sigma 2 -> motion output block -> actuator legs, and the cab's specific force.

Axes (report, "Systems of axes"): body axes x forward, y right (starboard), z down; the
simulator's O_e frame the same, centred on the motion-system centroid. Angles: nose up
theta > 0, right wing down phi > 0, nose right psi > 0 (R = Rz(psi) Ry(theta) Rx(phi), eqs.
7.1-7.3). Specific force = non-gravitational force per unit mass (section 1): at rest it is
(0, 0, -g), and a pitch-up tilt gives +g sin(theta) along x (eqs. 4.4, 9.1), a right-wing-down
tilt -g sin(phi) along y (eq. 9.7). Every flight here is the 1975 code itself on the fast path;
each test names the section, equation or listing line whose sign it holds.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from kss747 import channels, flight_plots, harness
from kss747 import kinematic_scenarios as KS
from kss747 import kinematics as KM
from kss747 import platform as pf
from kss747 import scenarios as S
from kss747.aircraft import fly as fly_aircraft
from kss747.frame import FRAME_S

G = 9.81                 # the report's g (Appendix A, KXU1)
G0 = 9.80665             # JSBSim's weight is mass x standard gravity
DEG = math.pi / 180
# Appendix A scale of each word of the motion output block (x_c, y_c: S_x = S_y; z_c: S_z)
BLOCK_SCALES = {"MXC": 11.3952, "MYC": 11.3952, "MZ": 49.854, "MZC": 49.854,
                "MYAWC": 1.0, "MPITCHC": 1.0, "MROLLC": 1.0}
# Part 2 lines 631-647: MOTION-6 .. MOTION-1 = MXC MYC MZC(+BUMPS) MYAWC MPITCHC MROLLC,
# the order of a platform pose [x, y, z, psi, theta, phi]
POSE_ORDER = ("MXC", "MYC", "MZ", "MYAWC", "MPITCHC", "MROLLC")


def frame(t: float) -> int:
    return int(round(t / FRAME_S))


def decoded(flight, symbol: str) -> np.ndarray:
    """A recorded word as SI, decoded here (signed B0 fraction x Appendix A scale)."""
    return flight.words[symbol].astype(np.int16) / 32768.0 * BLOCK_SCALES[symbol]


def first_move(x: np.ndarray, after: int, eps: float = 0.0) -> int:
    """Index of the first frame at or after ``after`` where |x| > eps."""
    return after + int(np.flatnonzero(np.abs(x[after:]) > eps)[0])


def scenario(name: str, history) -> S.Scenario:
    return S.Scenario(name, name, lambda seconds: S.first_frames(history, seconds))


# ------------------------------------------------------------------ extra kinematic motions

def lateral_step(seconds: float) -> S.History:
    """Wings level at 100 m/s, from 2 s a sustained 1 m/s^2 acceleration to the right (the
    aircraft sideslips): a positive lateral specific force A_y = +1 m/s^2 (eq. 5.3)."""
    t = KM.fine_times(seconds)
    z = np.zeros((3, len(t)))
    a = 1.0 * KM.after(t, 2.0)
    vel = np.stack([np.full(len(t), 100.0), KM.integral(a, t), 0 * t])
    acc = np.stack([0 * t, a, 0 * t])
    return KM.derive(KM.Motion(t, z, z.copy(), z.copy(), vel, acc, np.zeros(len(t), bool)))


def yaw_step(seconds: float) -> S.History:
    """Wings level at 100 m/s north; from 2 s the nose yaws right (first order to 2 deg/s,
    tau 0.3 s) while the path stays straight: a pure positive yaw acceleration r' > 0."""
    t = KM.fine_times(seconds)
    euler, euler_d, euler_dd = (np.zeros((3, len(t))) for _ in range(3))
    euler[2], euler_d[2], euler_dd[2] = (2 * DEG * x for x in KM.lag_integral(t, 2.0, 0.3))
    vel = np.stack([np.full(len(t), 100.0), 0 * t, 0 * t])
    return KM.derive(KM.Motion(t, euler, euler_d, euler_dd, vel, np.zeros_like(vel),
                             np.zeros(len(t), bool)))


def bumpy_rest(seconds: float) -> S.History:
    """At rest on the ground with a 2 Hz, 5 cm runway-bumps heave increment (BUMPS, m)."""
    h = KS.rest(seconds)
    return S.History(h.t, {**h.si, "BUMPS": 0.05 * np.sin(2 * np.pi * 2.0 * h.t)},
                     h.discretes, h.aircraft, h.meta)


@pytest.fixture(scope="module")
def flights():
    """The kinematic flights the sign tests read (fast path)."""
    out = {name: harness.fly(name, seconds) for name, seconds in
           (("surge-step", 20.0), ("heave-step", 10.0), ("aileron-step", 10.0))}
    out["lateral-step"] = harness.fly(scenario("lateral-step", lateral_step(20.0)), 20.0)
    out["yaw-step"] = harness.fly(scenario("yaw-step", yaw_step(6.0)), 6.0)
    return out


# ------------------------------------------------------------------ 1. the commands' signs

def test_surge_step_onset_surges_forward_then_tilts_nose_up(flights):
    """Sections 6.1 and 9.1: a forward ground acceleration u' = 2 m/s^2 (A_x > 0, eq. 5.2) is
    cued first by forward surge (x_c > 0, x forward, eq. 12.1) and then held by a nose-UP tilt
    whose gravity component +g sin(theta) (eqs. 4.4, 9.1) has the sign and size of u'."""
    f = flights["surge-step"]
    onset = frame(2.0)
    mxc, pitch = decoded(f, "MXC"), decoded(f, "MPITCHC")
    assert f.inputs_si["MFXWB"][onset] == pytest.approx(2.0 / G, rel=1e-12)  # F_x/W > 0
    k = first_move(mxc, onset)
    assert k == onset + 1 and mxc[k] > 0.1                # the first frame after the step
    assert f.t[np.argmax(mxc)] < f.t[np.argmin(mxc)]      # forward first, then the return
    assert mxc.max() > 0.4 and first_move(pitch, onset) == onset + 1
    assert pitch[onset + 1] > 0 and pitch.min() >= 0      # never nose down
    late = slice(frame(8.0), frame(20.0))
    tilt_force = G * np.sin(f.si["MPITCHSM"][late])       # + g sin(theta_m), eq. 9.1
    assert np.all((tilt_force > 0.88 * 2.0) & (tilt_force < 1.02 * 2.0))


def test_heave_step_moves_the_platform_up_first(flights):
    """Section 6.3, eq. 6.11: an upward c.g. acceleration (w' < 0, z down) drives the heave
    filter with WBCD < 0, so z_c goes negative, i.e. UP, in its first frame, and the program
    reads it in the right word: WBD = g F_z/W = -1 m/s^2 (eq. 4.3, F the total force)."""
    f = flights["heave-step"]
    onset = frame(2.0)
    assert f.inputs_si["MFZWB"][onset - 1] == 0.0         # level flight: total force 0
    assert f.si["WBD"][onset] == pytest.approx(-1.0, abs=0.01)
    mzc = decoded(f, "MZC")
    assert first_move(mzc, 0) == onset and mzc[onset] < -0.05
    assert mzc.min() < -0.2 and f.t[np.argmin(mzc)] < f.t[np.argmax(mzc)]
    assert f.si["BZDD"][onset] < 0 and f.si["MZMDD"][onset] < 0


def test_aileron_step_rolls_right_wing_down_and_yaws_right(flights):
    """Section 9.2 (and Fig. 1): a right roll (p' > 0, phi > 0) gives phi_c > 0 from the
    onset; the sway compensation y''_b,2 = +g phi_hp (section 6.2, KY1 > 0) moves the cab
    right; the coordinated turn's yaw acceleration r' > 0 gives psi_c > 0 (section 9.3)."""
    f = flights["aileron-step"]
    onset = frame(1.0)
    assert f.inputs_si["VRRD"][onset] > 0 and f.inputs_si["VSNRB"][onset + 1] > 0
    roll = decoded(f, "MROLLC")
    assert first_move(roll, 0) == onset and roll[onset] > 0
    assert np.all(roll[onset:frame(6.0)] > 0) and roll.max() > 5 * DEG
    myc, yaw = decoded(f, "MYC"), decoded(f, "MYAWC")
    assert myc[first_move(myc, onset)] > 0 and myc[frame(5.0)] > 0.3
    assert yaw[first_move(yaw, onset)] > 0 and yaw[frame(5.0)] > 0


def test_positive_lateral_specific_force_tilts_the_cab_left(flights):
    """Section 9.2, eq. 9.7-9.8: "for the simulation of a positive lateral specific force
    phi_lp is negative": a sustained A_y = +1 m/s^2 gives first a sway to the right (section
    6.2, the onset) and then a left-wing-down tilt whose -g sin(phi) is +A_y."""
    f = flights["lateral-step"]
    onset = frame(2.0)
    myc = decoded(f, "MYC")
    assert first_move(myc, onset) == onset and myc[onset] > 0.05
    assert f.si["BROLLM"][frame(10.0)] == pytest.approx(-1.0 / G, rel=0.05)   # eq. 9.8
    roll = decoded(f, "MROLLC")
    assert roll[first_move(roll, onset)] < 0 and roll.max() <= 0
    late = slice(frame(10.0), frame(20.0))
    tilt_force = -G * np.sin(f.si["MROLLSM"][late])       # eq. 9.7
    assert np.all((tilt_force > 0.8) & (tilt_force < 1.05))


def test_yaw_acceleration_yaws_the_cab_nose_right(flights):
    """Section 9.3, eq. 9.12: r' > 0 (nose right, psi > 0) gives r'_hp > 0 (MYAWDD) and a
    yaw command psi_c > 0 from the onset frame."""
    f = flights["yaw-step"]
    onset = frame(2.0)
    assert f.inputs_si["VHRD"][onset] > 0.1
    assert f.si["MYAWDD"][onset] > 0
    yaw = decoded(f, "MYAWC")
    assert first_move(yaw, 0) == onset and yaw[onset] > 0 and yaw[frame(2.5)] > 0.5 * DEG


# ------------------------------------------------------------------ 2. the legs

def leg_groups(geometry) -> dict[str, np.ndarray]:
    """Leg indices by where their platform joint sits in O_e (x forward, y right)."""
    x, y = geometry.platform_joints[:, 0], geometry.platform_joints[:, 1]
    return {"front": np.flatnonzero(x > 1.0), "rear": np.flatnonzero(x < -1.0),
            "right": np.flatnonzero(y > 0.2), "left": np.flatnonzero(y < -0.2)}


def test_fitted_base_legs_follow_the_pose_convention():
    """Eqs. 7.1-7.3 and z down: nose up (theta > 0) raises the front joints, so the front legs
    extend and the rear ones shorten; up (z < 0) extends every leg; right wing down (phi > 0)
    lowers the right joints, shortening the right legs; the pose order is [x y z psi theta phi]."""
    g = pf.default_geometry()
    legs = leg_groups(g)
    assert len(legs["front"]) == len(legs["rear"]) == 2 and len(legs["right"]) == 3
    neutral = g.neutral_lengths
    pitch_up = pf.leg_lengths([0, 0, 0, 0, 5 * DEG, 0], g) - neutral
    assert np.all(pitch_up[legs["front"]] > 0.05) and np.all(pitch_up[legs["rear"]] < -0.05)
    up = pf.leg_lengths([0, 0, -0.1, 0, 0, 0], g) - neutral
    assert np.all(up > 0.08)
    roll_right = pf.leg_lengths([0, 0, 0, 0, 0, 5 * DEG], g) - neutral
    assert np.all(roll_right[legs["right"]] < 0) and np.all(roll_right[legs["left"]] > 0)
    fwd = pf.leg_vectors([0.1, 0, 0, 0, 0, 0], g) - pf.leg_vectors(np.zeros(6), g)
    np.testing.assert_allclose(fwd[0], np.tile([0.1, 0, 0], (6, 1)), atol=1e-15)


def test_the_flight_legs_are_the_motion_output_block_in_pose_order():
    """Part 2 lines 631-647: the motion output program reads MOTION-6 .. MOTION-1 = MXC MYC
    MZ MYAWC MPITCHC MROLLC, MZ = MZC + BUMPS (the runway bumps enter the heave word only).
    The harness's legs are the Stewart transform of exactly that block, decoded here with the
    Appendix A scales, in the platform's pose order; bumps move the legs."""
    f = harness.fly(scenario("bumpy-rest", bumpy_rest(2.0)), 2.0)
    bumps = f.input_words[1][:, list(f.input_words[0]).index(harness.build_image()
                                                                 .symbols["BUMPS"])]
    assert np.array_equal(f.words["MZ"], (f.words["MZC"].astype(int) + bumps) & 0xFFFF)
    assert np.abs(decoded(f, "MZ")).max() > 0.04 and not f.words["MZC"].any()
    poses = np.stack([decoded(f, s) for s in POSE_ORDER], axis=1)
    np.testing.assert_allclose(f.poses, poses, rtol=0, atol=1e-12)
    np.testing.assert_allclose(f.legs, pf.leg_lengths(poses, f.geometry), rtol=0, atol=1e-12)
    down = np.argmax(decoded(f, "MZ"))                    # bumps down (z > 0): legs shorten
    assert np.all(f.legs[down] < f.geometry.neutral_lengths - 0.03)


def test_the_flight_legs_tilt_nose_up_in_the_surge(flights):
    """Section 9.1 through the legs: the sustained nose-up tilt of the surge step extends the
    front legs and shortens the rear ones in ``Flight.legs``; a pose-order or sign slip between
    the commands and the platform (e.g. theta and phi swapped, or z up) would not."""
    f = flights["surge-step"]
    g = f.geometry
    legs = leg_groups(g)
    k = frame(12.0)
    d = f.legs[k] - g.neutral_lengths
    assert decoded(f, "MPITCHC")[k] > 10 * DEG
    assert np.all(d[legs["front"]] > 0.2) and np.all(d[legs["rear"]] < -0.1)
    q = g.platform_joints
    mirror = [int(np.argmin(np.abs(q - q[i] * [1, -1, 1]).sum(axis=1))) for i in range(6)]
    np.testing.assert_allclose(d, d[mirror], atol=1e-12)   # no roll: left = right


# ------------------------------------------------------------------ 3. the cab's specific force

def test_cab_specific_force_convention_is_eq_4_4():
    """``cab_specific_force`` = R^T (a - g) with g = (0, 0, +9.81) in O_e (z down): at rest
    (0, 0, -g); nose up theta gives +g sin(theta) along x (eq. 4.4 / 9.1); right wing down phi
    gives -g sin(phi) along y (eq. 4.4 / 9.7); a forward acceleration gives +a along x; yaw
    alone changes nothing."""
    th, ph, ps = 0.1, 0.2, 0.3
    zero = np.zeros(5)
    si = {"MXMDD": np.array([0, 0, 0, 1.5, 0]), "MYMDD": zero, "MZMDD": zero,
          "MYAWSM": np.array([0, 0, 0, 0, ps]), "MPITCHSM": np.array([0, th, 0, 0, 0]),
          "MROLLSM": np.array([0, 0, ph, 0, 0])}
    cab = harness.cab_specific_force(si)
    expected = [[0, 0, -G], [G * math.sin(th), 0, -G * math.cos(th)],
                [0, -G * math.sin(ph), -G * math.cos(ph)], [1.5, 0, -G], [0, 0, -G]]
    np.testing.assert_allclose(cab, expected, atol=1e-12)


def test_sustained_surge_cab_and_aircraft_specific_force_agree(flights):
    """Section 2 / 6.1 / 9.1, the point of tilt coordination: in the sustained surge step the
    cab's specific force (``Flight.cab_specific_force``) converges to the aircraft's at the
    pilot station in sign and size on every axis: x +2 m/s^2 (onset by surge, then tilt), y 0,
    z -g (the tilt costs g (1 - cos theta))."""
    f = flights["surge-step"]
    cab, a = f.cab_specific_force, f.history.aircraft
    onset = frame(2.0)
    assert a["fx_station"][onset] == pytest.approx(2.0) and cab[onset + 1, 0] > 1.9
    late = slice(frame(8.0), frame(20.0))
    ratio = cab[late, 0] / a["fx_station"][late]
    assert np.all((ratio > 0.88) & (ratio < 1.02))
    assert not cab[:, 1].any() and not a["fy_station"].any()
    np.testing.assert_allclose(cab[late, 2], a["fz_station"][late], rtol=0.025)
    assert np.all(cab[:, 2] < -9.5)


def test_sustained_lateral_cab_and_aircraft_specific_force_agree(flights):
    """Eq. 9.7 through the cab: the left tilt gives the cab the aircraft's +1 m/s^2 lateral
    specific force (same sign, 20 % of its size at most off from 10 s on)."""
    f = flights["lateral-step"]
    cab, a = f.cab_specific_force, f.history.aircraft
    late = slice(frame(10.0), frame(20.0))
    assert np.all(a["fy_station"][late] == pytest.approx(1.0))
    assert np.all((cab[late, 1] > 0.8) & (cab[late, 1] < 1.05))


def test_figure_panels_plot_matching_axes_and_signs(flights):
    """``plot_flight``: each specific-force panel draws the aircraft's pilot-station force and
    ``Flight.cab_specific_force`` and the achieved cab's of the SAME axis, in m/s^2; each
    attitude panel the aircraft's angle, the simulator's command and the achieved angle of the
    same axis, in degrees."""
    f = flights["aileron-step"]
    fig = flight_plots.plot_flight(None, f)
    panels = {ax.get_title(): {ln.get_label(): ln.get_ydata() for ln in ax.get_lines()}
              for ax in fig.axes}
    cab, a = f.cab_specific_force, f.history.aircraft
    for col, axis in enumerate("xyz"):
        lines = panels[f"specific force {axis} (body axes)"]
        np.testing.assert_array_equal(lines[channels.label(f"f{axis}_station")],
                                      a[f"f{axis}_station"])
        np.testing.assert_array_equal(lines[channels.label(f"cab_f{axis}")], cab[:, col])
        np.testing.assert_array_equal(lines[channels.label(f"achieved_f{axis}")],
                                      f.achieved.specific_force[:, col])
    deg = 180 / math.pi
    for axis, craft, sim in (("roll", "phi", "MROLLC"), ("pitch", "theta", "MPITCHC")):
        lines = panels[f"{axis} attitude"]
        np.testing.assert_allclose(lines[channels.label(craft)], a[craft] * deg)
        np.testing.assert_allclose(lines[channels.label(sim)], decoded(f, sim) * deg)
        pose = {"roll": 5, "pitch": 4}[axis]
        np.testing.assert_allclose(lines[channels.label(f"achieved_{craft}")],
                                   f.achieved.poses[:, pose] * deg)
    assert panels["roll attitude"][channels.label("MROLLC")][frame(3.0)] > 0


# ------------------------------------------------------------------ 4. the flown inputs

@pytest.fixture(scope="module")
def flown():
    """JSBSim's 747 (no cache): the takeoff's ground roll and lift-off, the roll, level flight."""
    return {"takeoff": fly_aircraft("takeoff", 60.0, use_cache=False),
            "roll": fly_aircraft("roll", 10.0, use_cache=False)}


def test_flown_inputs_have_the_kinematic_signs(flown, flights):
    """The same physical situation gives the same input signs flown and kinematic: a takeoff's
    ground acceleration MFXWB > 0 (kinematic: surge-step); a right roll VRR > 0, VSNRB > 0,
    VRRD > 0 at the onset (kinematic: aileron-step)."""
    h = flown["takeoff"]
    ground = h.discretes["on_ground"]
    rolling = ground & (h.t >= 5.0)
    assert rolling.sum() > 400 and np.all(h.si["MFXWB"][rolling] > 0.1)
    assert np.all(h.si["UBD"][rolling] > 1.0)
    assert flights["surge-step"].inputs_si["MFXWB"][frame(3.0)] > 0
    r = flown["roll"]
    step = slice(frame(2.5), frame(6.0))                  # aileron +0.3 from 2 s to 6 s
    assert np.all(r.si["VRR"][step] > 2 * DEG) and np.all(r.si["VSNRB"][step] > 0)
    assert r.si["VRRD"][frame(2.1)] > 0 and np.all(r.si["VSNRB"][frame(3.0):] > 0)
    k = flights["aileron-step"]
    assert np.all(k.inputs_si["VRR"][frame(1.5):frame(6.0)] > 0)


def test_flown_forces_are_total_forces_in_the_programs_axes(flown):
    """Eqs. 4.1-4.3: F/W is the TOTAL force (weight included): ~0 at rest on the ground and in
    trimmed level flight (left: the Earth's rotation, 0.034 m/s^2 = 0.0035 g at the equator),
    not -1 g. Section 3: off the ground the force is in wind axes, x_w along the velocity, so
    g F_x/W = V' (the speed's rate); on the ground in body axes, g F_x/W = u' + qw - rv."""
    rest, level = flown["takeoff"], flown["roll"]
    for h, frames in ((rest, slice(0, frame(1.0))), (level, slice(0, frame(2.0)))):
        for sym in ("MFXWB", "MFYWB", "MFZWB"):
            assert np.abs(h.si[sym][frames]).max() < 0.005, sym
    assert level.si["MFZWB"][0] == pytest.approx(0.0035, abs=0.0005)   # downward, centripetal
    a = rest.aircraft
    air = ~rest.discretes["on_ground"]
    v_dot = np.gradient(a["vt"], FRAME_S)
    assert air.sum() > 150
    assert np.abs(rest.si["MFXWB"][air] * G0 - v_dot[air]).max() < 0.02
    body_x = rest.si["UBD"][air]                          # the body-axis force differs here
    assert np.abs(body_x - v_dot[air]).max() > 0.06
    ground = rest.discretes["on_ground"] & (rest.t > 1.0)
    u_dot = a["udot"] + a["q"] * a["w"] - a["r"] * a["v"]
    assert np.abs(rest.si["MFXWB"][ground] * G0 - u_dot[ground]).max() < 0.06
    assert np.all(rest.si["VSNAB"][rest.aircraft["vg"] < 5.0] == 0)   # alpha gated


def test_level_flight_gives_no_heave_transient(flown):
    """Section 6.3: the heave filter reads WBD = g F_z/W = w' - qu + pv (eq. 4.3), zero in
    level flight; were F the gravity-free force, WBD = -g would step the platform by metres at
    t = 0. Trimmed level flight holds |z_c| under 1 cm."""
    f = harness.fly(scenario("roll", flown["roll"]), 2.0)
    assert np.abs(f.si["WBD"]).max() < 0.05
    assert np.abs(decoded(f, "MZC")).max() < 0.01
