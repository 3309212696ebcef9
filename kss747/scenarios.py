"""The scenario interface: input histories in SI at 20 Hz, as the 1975 programs read them.

A ``Scenario`` is a name, a description and a function of the duration (s) that returns a
``History``: the program's input variables in SI (keys are the program's own symbols, units as
in ``kss747.variables``), the discrete inputs (bool per frame), and the aircraft's own histories
for the figures and the cue comparison; ``check_history`` checks one whole. Kinematic scenarios
(exact tests) live here; flown ones (JSBSim's Boeing 747) in ``kss747.aircraft``, a user's
files in ``kss747.scenario_files``; ``kss747.catalog`` names them all.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from typing import Callable, Mapping

import numpy as np

from kss747 import checks, notebook
from kss747.errors import Kss747ArgumentError, Kss747Error
from kss747.frame import FRAME_S
from kss747.platform import rotation_matrices
from kss747.variables import G

INPUT_SYMBOLS = (
    "MFXWB", "MFYWB", "MFZWB",            # F/W: wind axes in the air, body axes on ground; g
    "UWD", "VWD", "WWD",                  # c.g. accelerations, wind axes; m/s^2
    "UBD", "VBDM", "WBD",                 # c.g. accelerations, body axes; m/s^2
    #                                       (u'-rv, v'+ru-pw, w'-qu+pv, Appendix A)
    "VCSAB", "VSNAB", "VCSB", "VSNB",     # cos/sin alpha_b, cos/sin beta; 1
    "VCSPB", "VSNPB", "VSNRB",            # cos/sin theta, sin phi; 1
    "VPR", "VHR", "VRR",                  # q, r, p; rad/s
    "VPRD", "VHRD", "VRRD",               # q', r', p'; rad/s^2
    "BUMPS",                              # runway-bumps heave increment; m (scale of MZC)
)
"""The analogue inputs of a scenario, by symbol (``History.si`` keys). MAINMN1 reads all but
UWD..WBD from memory; it computes UWD..WBD itself from the F/W words (LOOP1 and the wind-to-body
transformation, Part 1 lines 41-136), so the harness writes only ``kss747.variables.INPUTS`` and a
History carries UWD..WBD as the values the program should reproduce."""

DISCRETES = ("on_ground", "ground_speed_zero", "freeze", "return_to_ground")
"""The discrete inputs (``History.discretes`` keys, bool per frame): on-ground flag (VBOG < 0),
ground speed zero (VVXBP = 0), flight/total freeze (ACTFLG04 & 0880), return to ground
(DISOP075 bit 12 = 0)."""

AIRCRAFT_KEYS = (
    "phi", "theta", "psi",                # Euler angles, rad
    "p", "q", "r",                        # body rates, rad/s
    "pdot", "qdot", "rdot",               # body angular accelerations, rad/s^2
    "fx_pilot", "fy_pilot", "fz_pilot",   # specific force at the pilot's eye, body axes, m/s^2
    "fx_station", "fy_station", "fz_station",   # ... at the program's station (CENTROID_X)
)
"""The aircraft's own histories every scenario provides (``History.aircraft``), SI units.
fx_station..: the rigid-body specific force ``CENTROID_X`` ahead of the c.g. on the body x axis,
the point the program simulates (``kss747.aircraft.station``); everything that compares the
aircraft with the simulator uses it. fx_pilot..: at the pilot's eye, JSBSim's eyepoint in a
flown scenario; the station itself in a kinematic one."""


@notebook.summarised(notebook.history_summary)
@dataclass(frozen=True)
class History:
    """One scenario's inputs, one row per 50 ms frame (``t[k] = k * FRAME_S``)."""

    t: np.ndarray                                   # s
    si: Mapping[str, np.ndarray]                    # INPUT_SYMBOLS -> float64 per frame, SI
    discretes: Mapping[str, np.ndarray]             # DISCRETES -> bool per frame
    aircraft: Mapping[str, np.ndarray] = field(default_factory=dict)  # AIRCRAFT_KEYS (+ more)
    meta: Mapping[str, object] = field(default_factory=dict)          # model, trim, seed, ...
    rows: tuple[int, ...] = ()                      # a CSV file's line of each frame's row

    @property
    def frames(self) -> int:
        return len(self.t)

    def source(self, frame: int) -> str | None:
        """Where ``frame`` was read from: ``file:line`` (a CSV row), the file (NPZ), or None
        (a history not read from a file)."""
        path = self.meta.get("file")
        if path is None:
            return None
        return f"{path}:{self.rows[frame]}" if self.rows else str(path)


@dataclass(frozen=True)
class Scenario:
    """A named input history generator: ``history(seconds)`` -> ``History`` at 20 Hz. One
    with ``parameters`` (``kss747.scenario_params.Parameter``) holds their ``values`` (name,
    value pairs) and is made with others by ``configure(**values)``."""

    name: str
    description: str
    history: Callable[[float], History]
    kind: str = "kinematic"                         # "kinematic" | "flown" | "file"
    seconds: float | None = None                    # a file's whole length (its default run)
    parameters: tuple = ()
    values: tuple[tuple[str, object], ...] = ()
    configure: Callable[..., Scenario] | None = None


def frame_times(seconds: float) -> np.ndarray:
    """``t`` of a run of ``seconds``: ``round(seconds / FRAME_S)`` frames from 0 s."""
    return np.arange(int(round(seconds / FRAME_S))) * FRAME_S


TIME_TOLERANCE_S = 1e-6
"""s: how far a history's (or a scenario file's) ``t`` may lie from the frame times."""


def _vector(values, what: str, discrete: bool) -> np.ndarray:
    """``values`` as bool[n] (``checks.flags``) or float64[n] (``checks.reals``); an array
    that is one already is taken as it is (a flight-hour's history is not copied)."""
    kind = bool if discrete else np.float64
    if isinstance(values, np.ndarray) and values.dtype == kind and values.ndim == 1:
        return values
    return checks.flags(values, what) if discrete else checks.reals(values, what, 1)


def _per_frame(table, what: str, names, frames: int, discrete: bool, exact: bool) -> dict:
    """``table`` (a mapping of str) with every one of ``names`` (and, if ``exact``, nothing
    else), each one value per frame: bools (``checks.flags``) or numbers (float64)."""
    table = checks.mapping(table, what, "of name -> one value per frame")
    missing = [name for name in names if name not in table]
    if missing:
        raise Kss747ArgumentError(f"{what} has no {missing[0]}")
    out = {}
    for name, values in table.items():
        checks.text(name, f"{what}: a key")
        if exact and name not in names:
            raise Kss747ArgumentError(f"{what} has an unknown key {name!r} (keys: "
                                      f"{', '.join(names)})")
        out[name] = _vector(values, f"{what}[{name!r}]", discrete)
        if len(out[name]) != frames:
            raise Kss747ArgumentError(f"{what}[{name!r}] holds {len(out[name])} values, not "
                                      f"{frames} (one per frame of t)")
    return {name: out[name] for name in (names if exact else out)}


def check_history(history, frames: int | None = None, what: str = "the history") -> History:
    """``history`` checked whole before anything reads it (``kss747.checks``: a
    ``Kss747ArgumentTypeError`` for a wrong type, a ``Kss747ArgumentError`` for a wrong value,
    naming the part): a ``History`` with ``t`` the times of its frames (``t[k] = k * FRAME_S``
    to ``TIME_TOLERANCE_S``, at least one frame; ``frames`` of them if given); ``si`` every
    ``INPUT_SYMBOLS`` and ``discretes`` every ``DISCRETES``, nothing else; ``aircraft`` any
    names; each one number (a discrete: a bool or 0/1) per frame; ``meta`` a dict with str
    keys; ``rows`` empty or one line number per frame. Returns it with float64 and bool
    arrays, ``si`` and ``discretes`` in the order of their symbols."""
    checks.instance(history, History, what)
    t = _vector(history.t, f"{what}: t", False)
    if frames is not None and len(t) != frames:
        raise Kss747ArgumentError(f"{what} has {len(t)} frame{'s' * (len(t) != 1)}, "
                                  f"{frames} asked for")
    off = ~(np.abs(t - np.arange(len(t)) * FRAME_S) <= TIME_TOLERANCE_S)     # (NaN is off)
    if not len(t) or off.any():
        k = int(np.argmax(off)) if len(t) else 0
        raise Kss747ArgumentError(f"{what}: t must be the frame times 0, {FRAME_S}, "
                                  f"{2 * FRAME_S} ... s: " + (f"t[{k}] is {float(t[k])!r}"
                                                               if len(t) else "it is empty"))
    n = len(t)
    meta = checks.mapping(history.meta, f"{what}: meta", "of str -> value")
    for key in meta:
        checks.text(key, f"{what}: a key of meta")
    rows = checks.integers(history.rows, f"{what}: rows", 1)
    if len(rows) not in (0, n):
        raise Kss747ArgumentError(f"{what}: rows hold {len(rows)} line numbers, not {n}")
    return History(t, _per_frame(history.si, f"{what}: si", INPUT_SYMBOLS, n, False, True),
                   _per_frame(history.discretes, f"{what}: discretes", DISCRETES, n, True, True),
                   _per_frame(history.aircraft, f"{what}: aircraft", (), n, False, False),
                   meta, tuple(rows.tolist()))


# ------------------------------------------------------------------------------------------------
# errors
# ------------------------------------------------------------------------------------------------

class ScenarioError(Kss747Error):
    """An unknown scenario, a bad scenario file, or a duration a scenario cannot give."""


MAX_SECONDS = 3600.0
"""The longest run (s): 72,000 frames, at most about 0.25 GB while a kinematic history is
derived."""


FRAME_TOLERANCE_S = 1e-9
"""s: how far a duration may lie from a whole number of frames (binary rounding of decimals
such as 0.15 = 3 frames); 0.07 s (1.4 frames) is refused, not flown as one frame."""


def check_seconds(seconds: float) -> float:
    """A run's duration in s: a number (``Kss747ArgumentTypeError`` else: not a bool or a
    str), finite, at least one frame, at most ``MAX_SECONDS``, a whole number of ``FRAME_S``
    frames (to ``FRAME_TOLERANCE_S``); else ``ScenarioError`` (naming the nearest durations)."""
    s = checks.real(seconds, "seconds", "a number of seconds")
    if not (math.isfinite(s) and FRAME_S - FRAME_TOLERANCE_S <= s <= MAX_SECONDS):
        raise ScenarioError(f"seconds: must be finite, at least one frame ({FRAME_S} s) and at "
                            f"most {MAX_SECONDS:g} s, got {s!r}")
    frames = s / FRAME_S
    if abs(round(frames) * FRAME_S - s) > FRAME_TOLERANCE_S:
        near = sorted({max(1, math.floor(frames)), math.ceil(frames)})
        raise ScenarioError(f"seconds: {s!r} is not a whole number of {FRAME_S * 1000:g} ms "
                            f"frames ({frames:.6g} frames); nearest: "
                            + " or ".join(f"{n * FRAME_S:g} s" for n in near))
    return s


# ------------------------------------------------------------------------------------------------
# kinematics: one body motion -> every input, by the program's definitions (Appendix A)
# ------------------------------------------------------------------------------------------------

OVERSAMPLE = 10
"""Fine steps per frame on which a kinematic motion is prescribed: psi and speeds are
integrated there by the trapezoidal rule; every other quantity is analytic, a function of one
instant, so the scenarios compute it at the frames only (``at_frames``, ``derive_frames``)."""
CENTROID_X = 25.9
"""m, the motion-system centroid ahead of the c.g. (Appendix A: KUBC = 25.9 / 10); the
``fx_pilot``.. histories are the specific force at that point."""
STANDSTILL = 0.01
"""m/s: slower than this the ground speed is zero and alpha, beta are 0 (undefined)."""


@dataclass(frozen=True)
class Motion:
    """A prescribed rigid-body motion on the grid ``t`` (s): the fine grid (``derive``) or its
    frames (``derive_frames``); arrays (3, n):
    ``euler`` (phi, theta, psi) rad and its first and second time derivatives; ``vel`` and
    ``acc``: c.g. velocity (m/s) and acceleration (m/s^2) in earth axes (x north, y east,
    z down); ``on_ground`` bool[n]."""

    t: np.ndarray
    euler: np.ndarray
    euler_d: np.ndarray
    euler_dd: np.ndarray
    vel: np.ndarray
    acc: np.ndarray
    on_ground: np.ndarray


def fine_times(seconds: float) -> np.ndarray:
    """The fine grid of a run of ``seconds`` (``check_seconds``): ``OVERSAMPLE`` steps per
    frame, frame k at index k*OVERSAMPLE."""
    n = len(frame_times(check_seconds(seconds))) * OVERSAMPLE
    return np.arange(n) * (FRAME_S / OVERSAMPLE)


def at_frames(fine) -> np.ndarray:
    """The frame samples (index k*OVERSAMPLE, along the last axis) of a fine-grid array, as a
    contiguous copy (so that each numpy kernel runs on them exactly as on the fine grid)."""
    return np.ascontiguousarray(np.asarray(fine)[..., ::OVERSAMPLE])


def integral(rate: np.ndarray, t: np.ndarray, start: float = 0.0) -> np.ndarray:
    """Cumulative trapezoidal integral of ``rate`` over ``t`` from ``start``."""
    steps = np.diff(t) * (rate[1:] + rate[:-1]) / 2
    return start + np.concatenate(([0.0], np.cumsum(steps)))


def after(t: np.ndarray, t0: float) -> np.ndarray:
    """t >= t0 (to a nanosecond: frame times are multiples of 0.05 s in binary floating point)."""
    return t >= t0 - 1e-9


EXP_UNDERFLOW = -1000.0
"""exp(x) of a float64 below this is 0.0 (the exact value is below 1e-434, the least subnormal
is 4.9e-324), so ``lag`` does not compute it: numpy's exp is slow where it underflows."""


def _lag(t: np.ndarray, t0: float, tau: float, n: int):
    """(t >= t0, t - t0, the first ``n`` of ``lag``'s (g, g', g''))."""
    on, since = after(t, t0), t - t0
    x = np.clip(since, 0, None) / -tau                              # (-x)/tau = x/(-tau)
    e = np.where(on, np.exp(x, out=np.zeros_like(x), where=x >= EXP_UNDERFLOW), 1.0)
    parts = (lambda: 1 - e, lambda: e / tau, lambda: -e / tau**2)[:n]
    return on, since, [np.where(on, part(), 0.0) for part in parts]


def lag(t: np.ndarray, t0: float, tau: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A first-order step response from t0: (g, g', g'') with g = 1 - exp(-(t - t0)/tau)."""
    return tuple(_lag(t, t0, tau, 3)[2])


def lag_integral(t: np.ndarray, t0: float, tau: float, derivatives: bool = True):
    """The integral of ``lag`` and its two derivatives: (G, g, g'); without ``derivatives``
    (G,) alone."""
    on, since, (g, *gd) = _lag(t, t0, tau, 2 if derivatives else 1)
    integral_ = np.where(on, since - tau * g, 0.0)
    return (integral_, g, *gd) if derivatives else (integral_,)


def wind_to_body(alpha: np.ndarray, beta: np.ndarray) -> np.ndarray:
    """(n, 3, 3) matrices body = M @ wind, the transformation MAINMN1 programs (Part 1 lines
    64-136, Appendix A section 3): rows (ca cb, -ca sb, -sa), (sb, cb, 0), (sa cb, -sa sb, ca)."""
    ca, sa, cb, sb = np.cos(alpha), np.sin(alpha), np.cos(beta), np.sin(beta)
    zero = np.zeros_like(alpha)
    return np.stack([np.stack([ca * cb, -ca * sb, -sa], -1), np.stack([sb, cb, zero], -1),
                     np.stack([sa * cb, -sa * sb, ca], -1)], -2)


def body_rates(euler, euler_d, euler_dd) -> tuple[np.ndarray, np.ndarray]:
    """Euler angles and their derivatives -> body rates (p, q, r) and their derivatives, (3, n)."""
    phi, theta, _ = euler
    dphi, dtheta, dpsi = euler_d
    ddphi, ddtheta, ddpsi = euler_dd
    sf, cf, st, ct = np.sin(phi), np.cos(phi), np.sin(theta), np.cos(theta)
    p = dphi - dpsi * st
    q = dtheta * cf + dpsi * ct * sf
    r = -dtheta * sf + dpsi * ct * cf
    pd = ddphi - ddpsi * st - dpsi * dtheta * ct
    qd = (ddtheta * cf - dtheta * dphi * sf + ddpsi * ct * sf - dpsi * dtheta * st * sf
          + dpsi * dphi * ct * cf)
    rd = (-ddtheta * sf - dtheta * dphi * cf + ddpsi * ct * cf - dpsi * dtheta * st * cf
          - dpsi * dphi * ct * sf)
    return np.stack([p, q, r]), np.stack([pd, qd, rd])


def derive(motion: Motion, *, freeze=None, return_to_ground=None, bumps=None,
           meta: Mapping[str, object] | None = None) -> History:
    """Every program input of one motion on the fine grid, sampled at the frames (fine index
    k*OVERSAMPLE): ``derive_frames`` of its arrays ``at_frames``."""
    return derive_frames(Motion(*(at_frames(getattr(motion, f.name)) for f in fields(Motion))),
                         freeze=freeze, return_to_ground=return_to_ground, bumps=bumps,
                         meta=meta)


def derive_frames(motion: Motion, *, freeze=None, return_to_ground=None, bumps=None,
                  meta: Mapping[str, object] | None = None) -> History:
    """Every program input of one motion given at the frames (``motion.t``: the frame samples
    of the fine grid, ``at_frames``).

    Body rates and angular accelerations from the Euler angles (exact inverse kinematics).
    The program's accelerations (Appendix A): UBD = u' - r v (= a_x - q w: Appendix A leaves
    out +qw), VBDM = v' + r u - p w = a_y, WBD = w' - q u + p v = a_z, with a = R^T acc the
    c.g. acceleration in body axes. UWD..WWD = M^T (UBD, VBDM, WBD) (``wind_to_body``, alpha =
    atan2(w, u), beta = asin(v / V)) in the air; on the ground UWD..WWD = UBD..WBD (LOOP1 puts
    g F/W in UWD.. in either axes). F/W = (UWD, VWD, WWD) / g: the total force including the
    weight, as the program's definitions read.
    ``fx_pilot``.. and ``fx_station``.. are the specific force (acceleration minus gravity)
    at ``CENTROID_X``.
    ``freeze``, ``return_to_ground``, ``bumps`` (m): per frame, default False / 0.
    """
    rates, rates_d = body_rates(motion.euler, motion.euler_d, motion.euler_dd)
    rot = rotation_matrices(motion.euler[2], motion.euler[1], motion.euler[0])  # body -> earth
    vb = np.einsum("nji,jn->in", rot, motion.vel)
    ab = np.einsum("nji,jn->in", rot, motion.acc)
    p, q, r = rates
    body = np.stack([ab[0] - q * vb[2], ab[1], ab[2]])
    speed = np.linalg.norm(vb, axis=0)
    moving = speed > STANDSTILL
    alpha = np.where(moving, np.arctan2(vb[2], np.where(moving, vb[0], 1.0)), 0.0)
    beta = np.where(moving, np.arcsin(np.clip(vb[1] / np.where(moving, speed, 1.0), -1, 1)), 0.0)
    wind = np.einsum("nji,jn->in", wind_to_body(alpha, beta), body)
    ground = np.asarray(motion.on_ground, dtype=bool)
    wind = np.where(ground, body, wind)            # LOOP1's UWD.. words: g F/W, either axes
    force = wind / G
    gravity_b = np.einsum("nji,j->in", rot, np.array([0.0, 0.0, G]))
    arm = np.array([CENTROID_X, 0.0, 0.0])[:, None]
    pilot = (ab - gravity_b + np.cross(rates_d.T, arm.T).T
             + np.cross(rates.T, np.cross(rates.T, arm.T)).T)
    phi, theta, _ = motion.euler
    si = {"MFXWB": force[0], "MFYWB": force[1], "MFZWB": force[2],
          "UWD": wind[0], "VWD": wind[1], "WWD": wind[2],
          "UBD": body[0], "VBDM": body[1], "WBD": body[2],
          "VCSAB": np.cos(alpha), "VSNAB": np.sin(alpha), "VCSB": np.cos(beta),
          "VSNB": np.sin(beta), "VCSPB": np.cos(theta), "VSNPB": np.sin(theta),
          "VSNRB": np.sin(phi), "VPR": q, "VHR": r, "VRR": p,
          "VPRD": rates_d[1], "VHRD": rates_d[2], "VRRD": rates_d[0]}
    si = {key: si[key].copy() for key in INPUT_SYMBOLS if key != "BUMPS"}  # own arrays
    frames = len(motion.t)
    si["BUMPS"] = np.zeros(frames) if bumps is None else np.asarray(bumps, float)
    ground_speed = np.linalg.norm(motion.vel[:2], axis=0)
    discretes = {
        "on_ground": ground,
        "ground_speed_zero": ground & (ground_speed <= STANDSTILL),
        "freeze": np.zeros(frames, bool) if freeze is None else np.asarray(freeze, bool),
        "return_to_ground": (np.zeros(frames, bool) if return_to_ground is None
                             else np.asarray(return_to_ground, bool)),
    }
    aircraft = {"phi": motion.euler[0], "theta": motion.euler[1], "psi": motion.euler[2],
                "p": p, "q": q, "r": r, "pdot": rates_d[0], "qdot": rates_d[1],
                "rdot": rates_d[2], "fx_pilot": pilot[0], "fy_pilot": pilot[1],
                "fz_pilot": pilot[2], "fx_station": pilot[0], "fy_station": pilot[1],
                "fz_station": pilot[2], "u": vb[0], "v": vb[1], "w": vb[2],
                "alpha": alpha, "beta": beta}
    return History(t=motion.t, si=si, discretes=discretes,
                   aircraft={key: val.copy() for key, val in aircraft.items()},
                   meta=dict(meta or {}))


# ------------------------------------------------------------------------------------------------
# the kinematic scenarios (exact tests)
# ------------------------------------------------------------------------------------------------

DEG = math.pi / 180


def _still(t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    z = np.zeros((3, len(t)))
    return z, z.copy(), z.copy()


def _grids(seconds: float) -> tuple[np.ndarray, np.ndarray]:
    """The fine grid of a run of ``seconds`` (``fine_times``) and its frames (``at_frames``)."""
    t = fine_times(seconds)
    return t, at_frames(t)


def _level_flight(t, tf, speed, theta, bank=None, on_ground=False) -> Motion:
    """Level flight (or ground roll) at constant ``speed`` (m/s) and pitch ``theta``, at the
    frames ``tf`` of the fine grid ``t``; with a bank history ``bank(t)`` = (phi, phi', phi'')
    (``bank(t, False)`` = (phi,)) the heading turns at g tan(phi) / V (coordinated; psi
    integrated on the fine grid)."""
    euler, euler_d, euler_dd = _still(tf)
    euler[1] = theta
    if bank is not None:
        phi = bank(tf)
        euler[0], euler_d[0], euler_dd[0] = phi
        psi_d = G * np.tan(bank(t, False)[0]) / speed
        euler_d[2] = at_frames(psi_d)
        euler_dd[2] = G * phi[1] / (np.cos(phi[0]) ** 2 * speed)
        euler[2] = at_frames(integral(psi_d, t))
    psi_d, cos_psi, sin_psi = euler_d[2], np.cos(euler[2]), np.sin(euler[2])
    vel = np.stack([speed * cos_psi, speed * sin_psi, np.zeros_like(tf)])
    acc = np.stack([-speed * psi_d * sin_psi, speed * psi_d * cos_psi, np.zeros_like(tf)])
    return Motion(tf, euler, euler_d, euler_dd, vel, acc, np.full(len(tf), on_ground))


def _frames_between(seconds: float, start: float, stop: float) -> np.ndarray:
    t = frame_times(seconds)
    return after(t, start) & ~after(t, stop)


def rest(seconds: float) -> History:
    """On the ground, standing still: every analogue input 0 (cosines 1)."""
    tf = _grids(seconds)[1]
    euler, d, dd = _still(tf)
    z = np.zeros((3, len(tf)))
    return derive_frames(Motion(tf, euler, d, dd, z, z.copy(), np.ones(len(tf), bool)),
                         meta={"scenario": "rest"})


SURGE = {"start": 2.0, "acceleration": 2.0}


def surge_step(seconds: float) -> History:
    """On the ground, at rest until 2 s, then a sustained 2 m/s^2 forward ground acceleration
    (u' = 2, level, no rotation: MFXWB = 2/g). The speed is not an input of the program, so the
    step is held for any duration (the ground speed is non-zero from the first frame after 2 s)."""
    t, tf = _grids(seconds)
    euler, d, dd = _still(tf)
    a = SURGE["acceleration"] * after(t, SURGE["start"])
    acc = np.stack([at_frames(a), 0 * tf, 0 * tf])
    vel = np.stack([at_frames(integral(a, t)), 0 * tf, 0 * tf])
    return derive_frames(Motion(tf, euler, d, dd, vel, acc, np.ones(len(tf), bool)),
                         meta={"scenario": "surge-step", **SURGE})


def heave_step(seconds: float) -> History:
    """In the air, level at 100 m/s and 3 deg pitch; from 2 s to 7 s an upward c.g.
    acceleration of 1 m/s^2 (a 5 s step), then a steady 5 m/s climb (alpha follows)."""
    t, tf = _grids(seconds)
    m = _level_flight(t, tf, 100.0, 3 * DEG)
    up = -1.0 * (after(t, 2.0) & ~after(t, 7.0))
    acc = m.acc.copy()
    vel = m.vel.copy()
    acc[2], vel[2] = at_frames(up), at_frames(integral(up, t))
    return derive_frames(Motion(tf, m.euler, m.euler_d, m.euler_dd, vel, acc, m.on_ground),
                         meta={"scenario": "heave-step"})


AILERON = {"speed": 130.0, "theta": 2.5 * DEG, "rate": 5 * DEG, "start": 1.0, "neutral": 6.0,
           "tau": 0.3}
"""The Fig. 1 roll: an aileron step at 1 s gives a roll rate reaching 5 deg/s in about 1 s
(first order, tau 0.3 s); aileron neutral at 6 s; then a steady 25 deg coordinated turn."""


def _aileron_bank(t: np.ndarray, derivatives: bool = True) -> tuple[np.ndarray, ...]:
    """(phi, phi', phi'') of the Fig. 1 roll on the grid ``t``; (phi,) without
    ``derivatives``."""
    a = AILERON
    on = lag_integral(t, a["start"], a["tau"], derivatives)
    off = lag_integral(t, a["neutral"], a["tau"], derivatives)
    return tuple(a["rate"] * (x - y) for x, y in zip(on, off))


def _aileron_motion(t: np.ndarray, tf: np.ndarray) -> Motion:
    """The Fig. 1 motion at the frames ``tf`` of the fine grid ``t``."""
    a = AILERON
    return _level_flight(t, tf, a["speed"], a["theta"], _aileron_bank)


def aileron_step(seconds: float) -> History:
    """Report Fig. 1 as kinematics: level flight at 130 m/s, 2.5 deg pitch; an aileron step at
    1 s rolls the aircraft at a rate that becomes constant (5 deg/s) in about 1 s; aileron
    neutral at 6 s (the rate decays as it rose); the 25 deg bank is then held in a coordinated
    turn (heading rate g tan(phi) / V)."""
    return derive_frames(_aileron_motion(*_grids(seconds)),
                         meta={"scenario": "aileron-step", **AILERON})


LIFTOFF = {"speed": 60.0, "acceleration": 2.0, "rotate": 4.0, "liftoff": 7.0}


def liftoff(seconds: float) -> History:
    """Ground roll from 60 m/s at 2 m/s^2; rotation at 4 s (pitch rate 2.5 deg/s for 3 s,
    first order, tau 0.3 s); lift-off at 7 s (on-ground flag off), an upward acceleration of
    1.5 m/s^2 for 3 s (then a steady climb); the forward acceleration decays with 10 s."""
    t, tf = _grids(seconds)
    c = LIFTOFF
    euler, euler_d, euler_dd = _still(tf)
    on = lag_integral(tf, c["rotate"], 0.3)
    off = lag_integral(tf, c["liftoff"], 0.3)
    rate = 2.5 * DEG
    euler[1], euler_d[1], euler_dd[1] = (rate * (x - y) for x, y in zip(on, off))
    airborne = after(t, c["liftoff"])
    decay = np.exp(-np.clip(t - c["liftoff"], 0, None) / 10.0)
    ax = c["acceleration"] * np.where(airborne, decay, 1.0)
    az = -1.5 * (airborne & ~after(t, c["liftoff"] + 3.0))
    vel = np.stack([at_frames(integral(ax, t, c["speed"])), 0 * tf, at_frames(integral(az, t))])
    acc = np.stack([at_frames(ax), 0 * tf, at_frames(az)])
    return derive_frames(Motion(tf, euler, euler_d, euler_dd, vel, acc, ~at_frames(airborne)),
                         meta={"scenario": "liftoff", **LIFTOFF})


TOUCHDOWN = {"speed": 70.0, "sink": 2.0, "theta": 2 * DEG, "touchdown": 3.0, "arrest": 0.5,
             "brake": 2.5}


def touchdown_step(seconds: float) -> History:
    """Approach at 70 m/s, 2 deg pitch, sinking 2 m/s; touchdown at 3 s (on-ground flag on):
    the sink is arrested in 0.5 s (a 4 m/s^2 upward step), the nose is lowered from 3.5 s
    (1 deg/s for 2 s) and the brakes decelerate the roll at 2.5 m/s^2 from 4 s to standstill
    (28 s later; then the ground speed is zero)."""
    t, tf = _grids(seconds)
    c = TOUCHDOWN
    euler, euler_d, euler_dd = _still(tf)
    on = lag_integral(tf, 3.5, 0.3)
    off = lag_integral(tf, 5.5, 0.3)
    euler[1], euler_d[1], euler_dd[1] = (-1 * DEG * (x - y) for x, y in zip(on, off))
    euler[1] += c["theta"]
    t_td = c["touchdown"]
    az = -c["sink"] / c["arrest"] * (after(t, t_td) & ~after(t, t_td + c["arrest"]))
    stop = 4.0 + c["speed"] / c["brake"]
    ax = -c["brake"] * (after(t, 4.0) & ~after(t, stop))
    vel = np.stack([np.maximum(at_frames(integral(ax, t, c["speed"])), 0.0), 0 * tf,
                    np.maximum(at_frames(integral(az, t, c["sink"])), 0.0)])
    acc = np.stack([at_frames(ax), 0 * tf, at_frames(az)])
    return derive_frames(Motion(tf, euler, euler_d, euler_dd, vel, acc, after(tf, t_td)),
                         meta={"scenario": "touchdown-step", **TOUCHDOWN})


FREEZE = {"start": 3.0, "stop": 5.0}


def freeze(seconds: float) -> History:
    """The aileron-step motion with flight freeze (ACTFLG04 = 0880) from 3 s to 5 s; the
    inputs go on changing during the freeze, so that holding them is the program's doing."""
    return derive_frames(_aileron_motion(*_grids(seconds)),
                         freeze=_frames_between(seconds, FREEZE["start"], FREEZE["stop"]),
                         meta={"scenario": "freeze", **FREEZE})


RETURN = {"press": 8.0, "release": 8.5}


def return_to_ground(seconds: float) -> History:
    """The aileron-step motion until 8 s; then the instructor's return-to-ground button
    (DISOP075 bit 12 = 0) for 10 frames, and the flight program puts the aircraft on the ground
    at rest from 8 s on (every input 0, on ground, ground speed zero)."""
    t, tf = _grids(seconds)
    m = _aileron_motion(t, tf)
    flying = ~after(tf, RETURN["press"])
    keep = [np.where(flying, x, 0.0) for x in (m.euler, m.euler_d, m.euler_dd, m.vel, m.acc)]
    return derive_frames(Motion(tf, *keep, ~flying),
                         return_to_ground=_frames_between(seconds, RETURN["press"],
                                                          RETURN["release"]),
                         meta={"scenario": "return-to-ground", **RETURN})


KINEMATIC: dict[str, Scenario] = {
    s.name: s for s in (
        Scenario("rest", rest.__doc__.split("\n")[0], rest),
        Scenario("surge-step", "ground acceleration step of 2 m/s^2 at 2 s, sustained",
                 surge_step),
        Scenario("heave-step", "in the air, 1 m/s^2 upward acceleration from 2 s to 7 s",
                 heave_step),
        Scenario("aileron-step", "Fig. 1: roll rate constant (5 deg/s) in ~1 s, aileron "
                 "neutral at 6 s, 25 deg coordinated turn", aileron_step),
        Scenario("liftoff", "ground roll, rotation at 4 s, lift-off at 7 s, climb", liftoff),
        Scenario("touchdown-step", "touchdown at 3 s (sink arrested in 0.5 s), braking",
                 touchdown_step),
        Scenario("freeze", "aileron-step with flight freeze from 3 s to 5 s", freeze),
        Scenario("return-to-ground", "aileron-step, return-to-ground button at 8 s for "
                 "10 frames, aircraft at rest on the ground", return_to_ground),
    )}
"""The kinematic scenarios by name (each one ``derive`` of one ``Motion``)."""


def first_frames(history: History, seconds: float) -> History:
    """The first ``seconds`` (``check_seconds``) of a history; ``ScenarioError`` if it is
    shorter."""
    n = len(frame_times(check_seconds(seconds)))
    if n > history.frames:
        raise ScenarioError(f"{history.meta.get('scenario', 'scenario')}: has {history.frames} "
                            f"frames ({history.frames * FRAME_S:g} s), {n} asked for")
    cut = {key: {k: v[:n] for k, v in getattr(history, key).items()}
           for key in ("si", "discretes", "aircraft")}
    return History(t=history.t[:n], meta=history.meta, rows=history.rows[:n], **cut)
