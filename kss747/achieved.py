"""What the pilot gets (docs/motion-base.md#achieved): the base's achieved legs (``kss747.base``)
driven by MOTOUT's actuator words, their pose by forward kinematics, and from it the cab's specific
force and angular rates.

At each frame end k: the pose by Newton-Raphson on the achieved lengths (each frame from the one
before, as ``kss747.platform.forward``), and the platform's twist (v, omega in O_e) from the leg
rates: l'_i = u_i . (v + omega x r_i), r_i = R q_i, u_i the unit leg vector. The cab's specific
force is R^T (a - g) with a = (v_k - v_(k-1)) / 50 ms, the centroid's mean acceleration over the
frame (v_(-1) = 0: at rest before frame 0), g = (0, 0, 9.81) (z down: at rest (0, 0, -g), as
``harness.cab_specific_force``); the cab's rates are R^T omega (p, q, r, cab axes).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np
from numba import njit

from kss747 import base, checks, motout
from kss747 import platform as pf
from kss747 import variables as V
from kss747.errors import ConvergenceError
from kss747.frame import FRAME_S

TOL = 1e-10
"""m: a frame's pose is converged when every leg length matches to this."""
MAX_ITER = 30
"""Newton steps per frame at most."""
LIMITS = ("soft stop", "leg speed", "velocity", "acceleration", "end stop")
"""The limits ``Achieved.limits`` flags: MOTOUT's (a cushion zone or soft stop, its leg speed
limit) and the base's (``kss747.base``: its leg speed and acceleration, the end stops)."""


@dataclass(frozen=True, eq=False)
class Achieved:
    """The motion the base makes, at each frame end (SI).

    legs, leg_rates   (F, 6) m, m/s: the actuators (``base.respond``)
    poses             (F, 6) [x, y, z, psi, theta, phi]: their forward kinematics
    velocity, angular_velocity  (F, 3) m/s, rad/s: the platform's twist in O_e
    specific_force    (F, 3) m/s^2, cab axes: R^T (a - g), a the frame's mean acceleration
    rates             (F, 3) rad/s, cab axes: p, q, r
    limits            {name (``LIMITS``): bool (F, 6)}: legs where that limit acted in the frame
    """

    legs: np.ndarray
    leg_rates: np.ndarray
    poses: np.ndarray
    velocity: np.ndarray
    angular_velocity: np.ndarray
    specific_force: np.ndarray
    rates: np.ndarray
    limits: Mapping[str, np.ndarray]

    def columns(self) -> dict[str, tuple[str, np.ndarray]]:
        """The saved columns (``harness.columns``), name -> (unit, float64[F]):
        ``achieved_leg1``..6 (m), the pose ``achieved_x``..``achieved_phi`` (m, rad), the cab's
        specific force ``achieved_fx``.. (m/s^2) and rates ``achieved_p``, ``_q``, ``_r``."""
        out = {f"achieved_leg{i + 1}": ("m", self.legs[:, i]) for i in range(6)}
        out |= {f"achieved_{axis}": ("rad" if i >= 3 else "m", self.poses[:, i])
                for i, axis in enumerate(pf.AXES)}
        out |= {f"achieved_f{axis}": ("m/s^2", self.specific_force[:, i])
                for i, axis in enumerate("xyz")}
        return out | {f"achieved_{axis}": ("rad/s", self.rates[:, i])
                      for i, axis in enumerate("pqr")}

    def limited_frames(self) -> dict[str, np.ndarray]:
        """{limit: frame numbers where it acted on some leg}, for the limits that acted."""
        return {n: np.flatnonzero(m.any(axis=1)) for n, m in self.limits.items() if m.any()}


def motout_limits(out, raw, k: motout.Constants) -> dict[str, np.ndarray]:
    """Where MOTOUT's limits acted, from its words (signed (F, 6)): a transformed length past a
    knee (the cushion zone or the soft stop), a word that moved DMAX (the leg speed)."""
    last = np.vstack([k.neutral[None], out[:-1]])
    return {"soft stop": (raw > k.knee_high) | (raw < k.knee_low),
            "leg speed": np.abs(out - last) == k.step}


def achieved(commands, geometry: pf.Geometry | None = None, start=None,
             command_limits: Mapping[str, np.ndarray] | None = None,
             act: base.Actuator | None = None) -> Achieved:
    """``Achieved`` of actuator commands (F, 6) m from rest at ``start`` (default the first
    command), the actuator ``act`` (default ``base.actuator(geometry)``); ``command_limits``
    adds MOTOUT's flags (``motout_limits``). ``ConvergenceError`` names the frames whose pose
    is not found."""
    g = checks.optional(geometry, checks.instance, pf.Geometry, "geometry") or \
        pf.default_geometry()
    response = base.respond(commands, act or base.actuator(g), start)
    poses, twist, force, rates, residual = _forward(
        response.legs, response.rates, g.base_joints_earth, g.platform_joints, TOL, MAX_ITER,
        FRAME_S, V.G)
    bad = np.flatnonzero(~(residual <= TOL))
    if bad.size:
        raise ConvergenceError(f"the achieved pose is not found in {bad.size} frame(s) (first: "
                               f"frame {bad[0]}, residual {residual[bad[0]]:.3g} m)", bad)
    flags = response.flags
    limits = {n: np.zeros(flags.shape, bool) for n in LIMITS} | dict(command_limits or {})
    limits |= {"velocity": (flags & base.VELOCITY) > 0,
               "acceleration": (flags & base.ACCELERATION) > 0,
               "end stop": (flags & base.END_STOP) > 0}
    return Achieved(response.legs, response.rates, poses, twist[:, :3], twist[:, 3:], force,
                    rates, limits)


def of_words(words: Mapping[str, np.ndarray], image,
             geometry: pf.Geometry | None = None) -> tuple[np.ndarray, Achieved]:
    """(actuator legs (F, 6) m, ``Achieved``) of a flight's recorded words (MLEG1..6, MLEGR1..6)
    on ``image``: the base starts at rest at the lengths MOTOUT's words command before frame 0
    (the neutral pose)."""
    k = motout.image_constants(image)
    out = np.stack([V.signed_words(words[n]) for n in motout.LEGS], axis=1)
    raw = np.stack([V.signed_words(words[n]) for n in motout.RAW_LEGS], axis=1)
    legs = k.lengths_m(out)
    return legs, achieved(legs, geometry, k.lengths_m(k.neutral), motout_limits(out, raw, k))


@njit(cache=True)
def _rotation(x, r, dr, derivatives):
    """R = Rz(psi) Ry(theta) Rx(phi) of pose x, into r, and if ``derivatives`` dR / d(psi,
    theta, phi) into dr."""
    cp, sp = np.cos(x[3]), np.sin(x[3])
    ct, st = np.cos(x[4]), np.sin(x[4])
    cf, sf = np.cos(x[5]), np.sin(x[5])
    r[0, 0], r[0, 1], r[0, 2] = cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf
    r[1, 0], r[1, 1], r[1, 2] = sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf
    r[2, 0], r[2, 1], r[2, 2] = -st, ct * sf, ct * cf
    if not derivatives:
        return
    for j in range(3):
        dr[0, 0, j], dr[0, 1, j], dr[0, 2, j] = -r[1, j], r[0, j], 0.0
    dr[1, 0, 0], dr[1, 0, 1], dr[1, 0, 2] = -cp * st, cp * ct * sf, cp * ct * cf
    dr[1, 1, 0], dr[1, 1, 1], dr[1, 1, 2] = -sp * st, sp * ct * sf, sp * ct * cf
    dr[1, 2, 0], dr[1, 2, 1], dr[1, 2, 2] = -ct, -st * sf, -st * cf
    for i in range(3):
        dr[2, i, 0], dr[2, i, 1], dr[2, i, 2] = 0.0, r[i, 2], -r[i, 1]


@njit(cache=True)
def _solve(m, y, x):
    """x with m x = y for a 6 x 6 m (Gauss, partial pivoting; m and y are overwritten)."""
    n = len(y)
    for c in range(n):
        p = c
        for i in range(c + 1, n):
            if abs(m[i, c]) > abs(m[p, c]):
                p = i
        for j in range(n):
            m[c, j], m[p, j] = m[p, j], m[c, j]
        y[c], y[p] = y[p], y[c]
        for i in range(c + 1, n):
            f = m[i, c] / m[c, c]
            for j in range(c, n):
                m[i, j] -= f * m[c, j]
            y[i] -= f * y[c]
    for i in range(n - 1, -1, -1):
        s = y[i]
        for j in range(i + 1, n):
            s -= m[i, j] * x[j]
        x[i] = s / m[i, i]


@njit(cache=True)
def _lengths(x, base_e, plat, r, dr, d, ell):
    """Leg vectors d and lengths ell of pose x (R into r)."""
    _rotation(x, r, dr, False)
    for i in range(6):
        for c in range(3):
            d[i, c] = x[c] + r[c, 0] * plat[i, 0] + r[c, 1] * plat[i, 1] \
                + r[c, 2] * plat[i, 2] - base_e[i, c]
        ell[i] = np.sqrt(d[i, 0] ** 2 + d[i, 1] ** 2 + d[i, 2] ** 2)


@njit(cache=True)
def _jacobian(x, plat, r, dr, d, ell, jac):
    """The pose Jacobian d(ell)/d(pose) (6, 6) at x from ``_lengths``' d and ell, into jac."""
    _rotation(x, r, dr, True)
    for i in range(6):
        for c in range(3):
            jac[i, c] = d[i, c] / ell[i]
        for a in range(3):
            s = 0.0
            for c in range(3):
                s += jac[i, c] * (dr[a, c, 0] * plat[i, 0] + dr[a, c, 1] * plat[i, 1]
                                  + dr[a, c, 2] * plat[i, 2])
            jac[i, 3 + a] = s


@njit(cache=True)
def _forward(legs, rates, base_e, plat, tol, max_iter, dt, gravity):
    """Poses (F, 6) of leg lengths by Newton, each frame from the three before extrapolated
    (neutral first); twists (F, 6) [v, omega] from the leg rates; the cab's specific force
    R^T ((v_k - v_(k-1)) / dt - g) and rates R^T omega, (F, 3) each; residuals (F,) m."""
    frames = legs.shape[0]
    poses, twist, residual = np.zeros((frames, 6)), np.zeros((frames, 6)), np.zeros(frames)
    force, body = np.zeros((frames, 3)), np.zeros((frames, 3))
    x, step, err = np.zeros(6), np.zeros(6), np.zeros(6)
    acc, last = np.zeros(3), np.zeros(3)
    r, dr = np.zeros((3, 3)), np.zeros((3, 3, 3))
    d, ell, jac, w = np.zeros((6, 3)), np.zeros(6), np.zeros((6, 6)), np.zeros((6, 6))
    for f in range(frames):
        if f >= 3:                          # the last three frames' poses, extrapolated
            for j in range(6):
                x[j] = 3.0 * (poses[f - 1, j] - poses[f - 2, j]) + poses[f - 3, j]
        for it in range(max_iter + 1):
            _lengths(x, base_e, plat, r, dr, d, ell)
            worst = 0.0
            for i in range(6):
                err[i] = ell[i] - legs[f, i]
                worst = max(worst, abs(err[i]))
            residual[f] = worst
            if worst <= tol or it == max_iter:
                break
            _jacobian(x, plat, r, dr, d, ell, jac)
            _solve(jac, err, step)
            for j in range(6):
                x[j] -= step[j]
        for i in range(6):
            poses[f, i] = x[i]
            q0 = r[0, 0] * plat[i, 0] + r[0, 1] * plat[i, 1] + r[0, 2] * plat[i, 2]
            q1 = r[1, 0] * plat[i, 0] + r[1, 1] * plat[i, 1] + r[1, 2] * plat[i, 2]
            q2 = r[2, 0] * plat[i, 0] + r[2, 1] * plat[i, 1] + r[2, 2] * plat[i, 2]
            u0, u1, u2 = d[i, 0] / ell[i], d[i, 1] / ell[i], d[i, 2] / ell[i]
            w[i, 0], w[i, 1], w[i, 2] = u0, u1, u2
            w[i, 3], w[i, 4], w[i, 5] = q1 * u2 - q2 * u1, q2 * u0 - q0 * u2, q0 * u1 - q1 * u0
            err[i] = rates[f, i]
        _solve(w, err, step)
        for m in range(3):
            acc[m] = (step[m] - last[m]) / dt
            last[m] = step[m]
        acc[2] -= gravity
        for c in range(3):
            force[f, c] = r[0, c] * acc[0] + r[1, c] * acc[1] + r[2, c] * acc[2]
            body[f, c] = r[0, c] * step[3] + r[1, c] * step[4] + r[2, c] * step[5]
        for j in range(6):
            twist[f, j] = step[j]
    return poses, twist, force, body, residual
