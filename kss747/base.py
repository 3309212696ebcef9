"""The motion base as hardware (docs/motion-base.md#achieved): six second-order actuators driven by
MOTOUT's actuator words, their limits, and the pose they reach (forward kinematics).

Section 12: "the hardware had dominant second-order phase lag characteristics" (Ref. 5), and
the lead terms x_c = x_m + B x_m' + A x_m'' (12.1) were designed to cancel it: the base the
program was tuned for is the lag 1 / (1 + B s + A s^2), i.e. per actuator

    A l'' + B l' + l = u,    omega = 1 / sqrt(A),    zeta = B omega / 2 = B / (2 sqrt(A)),

with Table 2's lead constants KP19 = KR19 = B = 0.28 s and KP20 = A = 0.044 s^2 (KR20 = 0.088 at
its scale, the same 0.044 s^2): omega = 4.767 rad/s (0.76 Hz), zeta = 0.667 (``actuator``).

Each leg is driven by its actuator word through a zero-order hold: the word MOTOUT stores in
frame k commands the leg from t_k to t_(k+1), so the state at frame end k has seen the words up
to frame k - 1. The response is integrated on ``SUBSTEPS`` steps a frame (5 ms), each the exact
solution of the lag while no limit is reached (``transition``), with the limits of the hardware:

- the leg speed ``leg_speed_max`` of the geometry (the smallest at which Table 1's velocities
  are reachable at neutral: 0.78 m/s, heave-bound),
- the leg acceleration ``acceleration_limit`` (likewise from Table 1's accelerations: 6.34 m/s^2,
  heave-bound: 0.75 g),
- the end stops leg_min / leg_max (a leg that reaches one stops there: its rate is zeroed).

``respond`` does this for a flight; ``kss747.achieved`` turns the legs into the pose, the cab's
specific force and rates.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass
from importlib import resources

import numpy as np
from numba import njit
from scipy.linalg import expm
from scipy.optimize import linprog

from kss747 import checks
from kss747 import platform as pf
from kss747.frame import FRAME_S

SUBSTEPS = 10
"""Integration steps per 50 ms frame (5 ms): each exact while no limit is reached (``respond``)."""
LEAD_CONSTANTS = ("KP19", "KR19", "KP20")
"""Table 2's lead constants the base is read from: B (pitch, roll) and A."""
VELOCITY, ACCELERATION, END_STOP = 1, 2, 4
"""``respond``'s flags: the bits of the limits that acted on a leg within a frame."""


def lead_constants() -> tuple[float, float]:
    """(A s^2, B s): Table 2's KP20 and KP19 = KR19 (kss747/data/table2.json, SI column)."""
    text = resources.files("kss747").joinpath("data/table2.json").read_text(encoding="utf-8")
    table = json.loads(text)["parameters"]
    kp19, kr19, kp20 = (float(table[n][0].replace(",", ".")) for n in LEAD_CONSTANTS)
    if kp19 != kr19:
        raise ValueError(f"Table 2: KP19 = {kp19} but KR19 = {kr19}")
    return kp20, kp19


@dataclass(frozen=True)
class Actuator:
    """One servo actuator: the lag A l'' + B l' + l = u and its limits (SI)."""

    a: float                # s^2
    b: float                # s
    speed_max: float        # m/s
    acceleration_max: float  # m/s^2
    leg_min: float          # m, end stops
    leg_max: float

    @property
    def omega(self) -> float:
        """rad/s: the undamped natural frequency 1 / sqrt(A)."""
        return 1.0 / math.sqrt(self.a)

    @property
    def zeta(self) -> float:
        """The damping ratio B omega / 2."""
        return self.b * self.omega / 2.0


def acceleration_limit(geometry: pf.Geometry | None = None,
                       limits: pf.AxisLimits | None = None) -> float:
    """m/s^2: the smallest leg acceleration at which every Table 1 single-DOF acceleration is
    reachable at neutral (the leg speed limit of the geometry is found the same way)."""
    g = geometry or pf.default_geometry()
    t = limits or pf.load_table1()
    return float(np.max(np.abs(pf.jacobian(np.zeros(6), g)) * t.acceleration))


def actuator(geometry: pf.Geometry | None = None) -> Actuator:
    """The KSS B-747 base's actuator: Table 2's lead constants, the geometry's stroke and leg
    speed, the acceleration limit from Table 1."""
    g = geometry or pf.default_geometry()
    a, b = lead_constants()
    return Actuator(a, b, g.leg_speed_max, acceleration_limit(g), g.leg_min, g.leg_max)


@dataclass(frozen=True, eq=False)
class Response:
    """The legs at each frame end: ``legs``, ``rates`` (F, 6) m, m/s; ``flags`` int8 (F, 6),
    the limits that acted in the frame before (VELOCITY | ACCELERATION | END_STOP)."""

    legs: np.ndarray
    rates: np.ndarray
    flags: np.ndarray


def respond(commands, act: Actuator, start=None, substeps: int = SUBSTEPS) -> Response:
    """The base's legs driven by ``commands`` (F, 6) m through a zero-order hold, from rest at
    ``start`` (6,) m (default: the first command): the state at frame end k has seen commands
    0 .. k-1."""
    checks.instance(act, Actuator, "act")
    checks.integer(substeps, "substeps", 1, 10_000)
    u = np.ascontiguousarray(checks.finite_frames(commands, "commands"))
    l0 = u[0].copy() if start is None else checks.finite_frames([checks.reals(start, "start",
                                                                              1)], "start")[0]
    phi, gamma = transition(act, FRAME_S / substeps)
    legs, rates, flags = _respond(u, l0, phi, gamma, act.a, act.b, act.speed_max,
                                  act.acceleration_max, act.leg_min, act.leg_max,
                                  FRAME_S / substeps, substeps)
    return Response(legs, rates, flags)


def transition(act: Actuator, h: float) -> tuple[np.ndarray, np.ndarray]:
    """The exact step of the unlimited actuator over ``h`` s with the command held: (Phi (2, 2),
    Gamma (2,)), [l, l'] -> Phi [l, l'] + Gamma u."""
    m = np.zeros((3, 3))
    m[:2, :2] = [[0.0, 1.0], [-1 / act.a, -act.b / act.a]]
    m[1, 2] = 1 / act.a
    e = expm(m * h)
    return e[:2, :2], e[:2, 2].copy()


@njit(cache=True)
def _respond(u, l0, phi, gamma, a, b, vmax, amax, lmin, lmax, h, n):
    """Each substep exact (``transition``) while no limit is reached at its ends; a substep that
    would pass one is taken at the acceleration of its start, clipped, then the rate, clipped,
    and the length (trapezoidal), stopped at an end stop."""
    frames, legs = u.shape
    out_l = np.empty((frames, legs))
    out_v = np.empty((frames, legs))
    flags = np.zeros((frames, legs), dtype=np.int8)
    for i in range(legs):
        pos, vel = l0[i], 0.0
        for f in range(frames):
            out_l[f, i], out_v[f, i] = pos, vel
            if f + 1 == frames:
                break
            cmd, flag = u[f, i], 0
            for _ in range(n):
                acc = (cmd - pos - b * vel) / a
                p1 = phi[0, 0] * pos + phi[0, 1] * vel + gamma[0] * cmd
                v1 = phi[1, 0] * pos + phi[1, 1] * vel + gamma[1] * cmd
                a1 = (cmd - p1 - b * v1) / a
                if (abs(acc) <= amax and abs(a1) <= amax and abs(v1) <= vmax
                        and lmin <= p1 <= lmax):
                    pos, vel = p1, v1
                    continue
                if abs(acc) > amax:
                    acc, flag = max(-amax, min(amax, acc)), flag | 2
                v1 = vel + acc * h
                if abs(v1) > vmax:
                    v1, flag = max(-vmax, min(vmax, v1)), flag | 1
                pos, vel = pos + 0.5 * (vel + v1) * h, v1
                if pos > lmax or pos < lmin:
                    pos, vel, flag = max(lmin, min(lmax, pos)), 0.0, flag | 4
            flags[f + 1, i] = flag
    return out_l, out_v, flags


def worst_overshoot(act: Actuator, frames: int = 80) -> float:
    """m: the largest excursion of the (unlimited) actuator beyond a bound its command never
    passes, over every command that moves at most ``speed_max`` a frame (the zero-order-held
    words MOTOUT's speed limit allows) and holds within the bound: a linear programme (scipy's
    ``linprog``) over ``frames`` frames from rest, the excursion taken at ten instants of the
    last frame."""
    ac = np.array([[0.0, 1.0], [-1 / act.a, -act.b / act.a]])
    bc = np.array([0.0, 1 / act.a])
    def step(t):
        m = expm(np.block([[ac, bc[:, None]], [np.zeros((1, 3))]]) * t)
        return m[:2, :2], m[:2, 2]
    ad, bd = step(FRAME_S)
    rows = np.zeros((2 * frames, frames))         # |u_k - u_(k-1)| <= step, u_(-1) = 0
    for k in range(frames):
        rows[2 * k, k], rows[2 * k + 1, k] = 1, -1
        if k:
            rows[2 * k, k - 1], rows[2 * k + 1, k - 1] = -1, 1
    limits = np.full(len(rows), act.speed_max * FRAME_S)
    span = 2 * (act.leg_max - act.leg_min)
    worst = 0.0
    for part in np.linspace(0.1, 1.0, 10):
        a_s, b_s = step(FRAME_S * part)
        gain, power = np.zeros(frames), np.eye(2)
        for k in range(frames - 2, -1, -1):
            gain[k] = (a_s @ power @ bd)[0]
            power = power @ ad
        gain[-1] = b_s[0]
        result = linprog(-gain, A_ub=rows, b_ub=limits, bounds=[(-span, 0.0)] * frames)
        worst = max(worst, -result.fun)
    return worst
