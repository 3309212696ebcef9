"""Inverse kinematics (leg vectors and lengths), the Jacobian, and forward kinematics by
Newton-Raphson. Poses [x, y, z (m), psi, theta, phi (rad)]; lengths in m."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from kss747 import checks
from kss747.errors import ConvergenceError, PoseShapeError

from .datafile import geometry_or_default
from .geometry import Geometry
from .poses import as_frames, leg_vectors_of, legs_and_jacobian, rotation_matrices

MAX_ITER = 1000
"""The most Newton steps per frame ``forward`` may be asked for (it converges in a few)."""


def leg_vectors(poses: Any, geometry: Geometry | None = None) -> np.ndarray:
    """(N, 6, 3) m, the vectors base joint -> platform joint in O_e for (N, 6) poses."""
    p, _ = as_frames(poses, "poses")
    g = geometry_or_default(geometry)
    r = rotation_matrices(p[:, 3], p[:, 4], p[:, 5])
    return leg_vectors_of(p, r, g.platform_joints, g.base_joints_earth)


def leg_lengths(poses: Any, geometry: Geometry | None = None) -> np.ndarray:
    """Inverse kinematics: (N, 6) poses [x, y, z (m), psi, theta, phi (rad)] -> (N, 6) leg lengths
    (m). A single (6,) pose gives a (6,) result. ``geometry`` defaults to the KSS B-747 base."""
    _, single = as_frames(poses, "poses")
    lengths = np.linalg.norm(leg_vectors(poses, geometry), axis=2)
    return lengths[0] if single else lengths


def jacobian(poses: Any, geometry: Geometry | None = None) -> np.ndarray:
    """d(leg length i)/d(pose j): (N, 6, 6) for (N, 6) poses, (6, 6) for one pose.
    Columns in m/m for x, y, z and m/rad for psi, theta, phi."""
    g = geometry_or_default(geometry)
    p, single = as_frames(poses, "poses")
    jac = legs_and_jacobian(p, g.platform_joints, g.base_joints_earth)[2]
    return jac[0] if single else jac


@dataclass(frozen=True, eq=False)
class ForwardResult:
    """Forward kinematics of N frames.

    poses       (N, 6) [m, rad] (or (6,) for a single frame)
    iterations  (N,) Newton steps taken
    residual    (N,) m, max |leg_lengths(pose) - lengths| at the end
    converged   (N,) bool, residual <= tol
    """

    poses: np.ndarray
    iterations: np.ndarray
    residual: np.ndarray
    converged: np.ndarray

    @property
    def all_converged(self) -> bool:
        """Every frame converged."""
        return bool(np.all(self.converged))


def forward(lengths: Any, guess: Any = None, geometry: Geometry | None = None, *,
            tol: float = 1e-12, max_iter: int = 30, strict: bool = True) -> ForwardResult:
    """Forward kinematics by Newton-Raphson: (N, 6) leg lengths (m) -> poses [m, rad].

    Frame 0 starts from ``guess`` (a (6,) pose; default neutral), every later frame from the
    previous frame's solution, so a time history stays on its own branch. A frame converges when
    every leg length is matched to ``tol`` m. With ``strict`` (default) any unconverged frame
    raises ConvergenceError (carrying the result); otherwise inspect ``result.converged``.
    """
    g = geometry_or_default(geometry)
    checks.flag(strict, "strict")
    checks.integer(max_iter, "max_iter", 1, MAX_ITER)
    if not checks.real(tol, "tol", "a number of metres") > 0:     # NaN too
        raise PoseShapeError(f"tol: must be a positive number of metres, got {tol!r}")
    target, single = as_frames(lengths, "lengths")
    if np.any(target <= 0.0):
        raise PoseShapeError("lengths: leg lengths must be positive")
    if guess is None:
        x = np.zeros(6)
    else:
        x, one = as_frames(guess, "guess")
        if not one:
            raise PoseShapeError(f"guess: expected one pose of shape (6,), got {np.shape(guess)}")
        x = x[0].copy()
    n = target.shape[0]
    out = np.empty((n, 6))
    iters = np.zeros(n, dtype=int)
    resid = np.empty(n)
    ok = np.zeros(n, dtype=bool)
    for f in range(n):
        start = x.copy()
        for it in range(max_iter + 1):
            _, ell, jac = legs_and_jacobian(x[None, :], g.platform_joints, g.base_joints_earth)
            err = ell[0] - target[f]
            resid[f] = np.max(np.abs(err))
            if resid[f] <= tol:
                ok[f] = True
                break
            if it == max_iter:
                break
            try:
                step = np.linalg.solve(jac[0], err)
            except np.linalg.LinAlgError:
                break
            x = x - step
            iters[f] = it + 1
            if not np.all(np.isfinite(x)):
                break
        out[f] = x
        if not ok[f]:
            x = start  # do not seed the next frame from a failed solve
    result = ForwardResult(out[0] if single else out, iters, resid, ok)
    if strict and not result.all_converged:
        bad = np.flatnonzero(~ok)
        raise ConvergenceError(
            f"forward kinematics did not converge in {bad.size} of {n} frame(s) (first: frame "
            f"{bad[0]}, residual {resid[bad[0]]:.3g} m after {iters[bad[0]]} iterations, "
            f"tol {tol:g} m)", bad, result)
    return result
