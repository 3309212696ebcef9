"""Kinematics: one body motion -> every program input, by the program's definitions
(Appendix A). A ``Motion`` is prescribed on a fine grid (``OVERSAMPLE`` steps per frame);
``derive`` samples it at the frames and forms the ``History``."""
from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Mapping

import numpy as np

from kss747.frame import FRAME_S
from kss747.platform import rotation_matrices
from kss747.scenarios import INPUT_SYMBOLS, History, check_seconds, frame_times
from kss747.variables import G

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


def body_rates(euler, euler_d) -> np.ndarray:
    """(3, n) rad/s: the body rates p, q, r of yaw-pitch-roll Euler angles ``euler`` (phi,
    theta, psi; rad) with the rates ``euler_d`` (rad/s), both (3, n):
    p = phi' - psi' sin(theta), q = theta' cos(phi) + psi' cos(theta) sin(phi),
    r = psi' cos(theta) cos(phi) - theta' sin(phi). The one statement of it: the kinematic
    scenarios' inputs (analytic Euler rates) and the commanded cab's rates (``cues.cab``: Euler
    rates by differences) both use it."""
    phi, theta, _ = euler
    dphi, dtheta, dpsi = euler_d
    sf, cf, st, ct = np.sin(phi), np.cos(phi), np.sin(theta), np.cos(theta)
    p = dphi - dpsi * st
    q = dtheta * cf + dpsi * ct * sf
    r = -dtheta * sf + dpsi * ct * cf
    return np.stack([p, q, r])


def body_accelerations(euler, euler_d, euler_dd) -> np.ndarray:
    """(3, n) rad/s^2: p', q', r', the time derivatives of ``body_rates``, given the Euler
    angles (rad), their rates (rad/s) and their accelerations ``euler_dd`` (rad/s^2)."""
    phi, theta, _ = euler
    dphi, dtheta, dpsi = euler_d
    ddphi, ddtheta, ddpsi = euler_dd
    sf, cf, st, ct = np.sin(phi), np.cos(phi), np.sin(theta), np.cos(theta)
    pd = ddphi - ddpsi * st - dpsi * dtheta * ct
    qd = (ddtheta * cf - dtheta * dphi * sf + ddpsi * ct * sf - dpsi * dtheta * st * sf
          + dpsi * dphi * ct * cf)
    rd = (-ddtheta * sf - dtheta * dphi * cf + ddpsi * ct * cf - dpsi * dtheta * st * cf
          - dpsi * dphi * ct * sf)
    return np.stack([pd, qd, rd])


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
    rates = body_rates(motion.euler, motion.euler_d)
    rates_d = body_accelerations(motion.euler, motion.euler_d, motion.euler_dd)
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
