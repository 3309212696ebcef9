"""How close MOTOUT's actuator words come to the float64 Stewart transform of the same commands
(docs/sources.md#motout-accuracy): the bound derived from the word formats and the arithmetic, and
the measurement.

The reference of a frame is ``motout.reference`` of ``kss747.platform.leg_lengths`` of the
block's words in SI: the exact transform, held to the transform's range, then the same limits.
``transform_bound`` bounds |MLEGR - reference| per frame and leg, in word steps (2**-15 m), as
the sum of what each step of MOTOUT can lose (the comments name the instructions):

- the translations: MXC, MYC times KXY (11.3952 * 2**11 rounded) then SARD 1, MZ times KZ
  (49.854 * 2**9 rounded) then SALD 1: the constants' rounding times the word, plus the floor;
- the angles: LOOKY's argument round(word * K1PI / 2**16), a B0 fraction of pi: half a step of
  pi/32768 rad plus K1PI's rounding times the word; the leg moves by the Jacobian times that;
- the matrix: LOOKY's error against the exact sine and cosine of its argument (``looky_lsb``,
  measured over all 65,536 arguments), carried through the products of R exactly as MOTOUT
  forms them (each product floored to a step: MUL, SALD 1), times |q| of the joint words;
- the joint words' own rounding (|q~ - q|) and the base joints' (2**-26 m);
- the leg vector: the floor of SARD 4 (2**-25 m) and the rounding to the 4 m words (2**-14 m);
- the squares' SARD 1 (2**-25 m**2 each) and the square root: what NEWTON_STEPS exact Newton
  steps leave (``motout.newton_error``) plus the last DIV's truncation (one step) and the floors
  of DL**2 and of 2 L;
- the second-order term |delta d|**2 / (2 L) of all displacement errors together.

A limited word follows the reference's through the cushions (slope 1/2, floored: half a step
more) and the speed limit (which carries an earlier frame's error): ``limited_bound`` is the
running maximum of the transform bound, plus half a step.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kss747 import checks, compare, motout
from kss747 import platform as pf
from kss747 import variables as V
from kss747.errors import Kss747ArgumentError

LSB = motout.LEG_LSB
F = 2.0**-15
"""A B0 fraction's step."""


def _product(x, ex, y, ey):
    """The error bound (B0 steps) of fl(x * y), MUL then SALD 1 (floored), for exact fractions
    x, y known to within ex, ey steps."""
    return np.abs(x) * ey + np.abs(y) * ex + ex * ey * F + 1.0


def matrix_bounds(angles: np.ndarray, looky_lsb: float) -> np.ndarray:
    """(N, 3, 3) B0 steps: how far MOTOUT's R entries may lie from R of its own (quantized)
    angles [psi, theta, phi] (N, 3) rad, each sine and cosine within ``looky_lsb``."""
    s, c, e = np.sin(angles), np.cos(angles), looky_lsb
    sp, st, sf = s.T
    cp, ct, cf = c.T
    t1, t2 = cp * st, sp * st
    e1, e2 = _product(cp, e, st, e), _product(sp, e, st, e)
    out = np.empty((len(angles), 3, 3))
    out[:, 0, 0] = _product(cp, e, ct, e)
    out[:, 1, 0] = _product(sp, e, ct, e)
    out[:, 2, 0] = e
    out[:, 2, 1] = _product(ct, e, sf, e)
    out[:, 2, 2] = _product(ct, e, cf, e)
    out[:, 0, 1] = _product(t1, e1, sf, e) + _product(sp, e, cf, e)
    out[:, 0, 2] = _product(t1, e1, cf, e) + _product(sp, e, sf, e)
    out[:, 1, 1] = _product(t2, e2, sf, e) + _product(cp, e, cf, e)
    out[:, 1, 2] = _product(t2, e2, cf, e) + _product(cp, e, sf, e)
    return out


def block_poses(block) -> np.ndarray:
    """(F, 6) SI poses of motion output block words uint16[F, 6]."""
    lsb = np.array([V.variable(s).lsb for s in V.MOTION_BLOCK])
    return V.signed_words(block) * lsb


def transform_bound(block, k: motout.Constants, looky_lsb: float,
                    geometry: pf.Geometry | None = None) -> np.ndarray:
    """(F, 6) word steps: the bound of |MLEGR - reference| for each frame of ``block``
    (uint16[F, 6]) and leg (see the module docstring)."""
    g = geometry or pf.default_geometry()
    w = V.signed_words(block).astype(np.float64)
    poses = block_poses(block)
    xy = abs(k.k_xy / 2 - V.S_X * 2**10)
    translation = np.stack([np.abs(w[:, 0]) * xy + 0.5, np.abs(w[:, 1]) * xy + 0.5,
                            np.abs(w[:, 2]) * abs(2 * k.k_z - V.S_Z * 2**10)], 1) * 2.0**-25
    angle_error = (0.5 + np.abs(w[:, 3:]) * abs(k.k_1pi * np.pi / 2**16 - 1) / np.pi) * np.pi * F
    quantized = np.floor(w[:, 3:] * k.k_1pi / 2**16 + 0.5) * np.pi * F
    joints = k.joints * V.S_JOINT * F                              # q~ (6, 3) m
    joint_error = np.linalg.norm(joints - g.platform_joints, axis=1)
    matrix = matrix_bounds(quantized, looky_lsb) * F               # (N, 3, 3)
    per_component = (np.einsum("ncj,ij->nic", matrix, np.abs(joints))
                     + translation[:, None, :] + 2.0**-25 + 2.0**-14)   # (N, 6, 3) m
    legs = pf.leg_vectors(poses, g)
    length = np.linalg.norm(legs, axis=2)
    unit = legs / length[..., None]
    jac = pf.jacobian(poses, g)[:, :, 3:]                          # (N, 6, 3) m/rad
    rotation = np.einsum("nia,na->ni", np.abs(jac), angle_error)
    base = np.sqrt(3) * 2.0**-26
    first = np.einsum("nic,nic->ni", np.abs(unit), per_component) + rotation + joint_error + base
    displaced = (np.linalg.norm(per_component, axis=2) + joint_error + base
                 + np.linalg.norm(joints, axis=1) * angle_error.sum(axis=1)[:, None])
    low, high = (np.sqrt(v / motout.S_HIGH_WORD_PER_M2) for v in (k.s_low, k.s_high))
    held = np.clip(length, low, high)
    root = root_bound(held, k.legzero_m) + 3 * 2.0**-25 / (2 * held)
    return (first + displaced**2 / (2 * held) + root) / LSB


def root_bound(length, legzero: float, steps: int = motout.NEWTON_STEPS):
    """m: how far above ``length`` MOTOUT's square root of length**2 may end: the tangent at
    LEGZERO, then Newton steps (e -> e**2 / (2 (L + e))), each quotient truncated toward zero
    (one word step more, the iterate stays above the root), 2 L floored to 2**-12 m (a relative
    step error of 1 / (2 L * 2**12)) and DL**2 floored to 2**-27 m**2 (2**-27 / (2 L))."""
    length = np.asarray(length, dtype=np.float64)
    e = (length - legzero)**2 / (2 * legzero) + LSB
    for _ in range(steps - 1):
        step = e / (1 + 1 / (2 * length * 2**12))           # the largest |step| the 2 L allows
        e = e * e / (2 * (length + e)) + (e - step) + 2.0**-27 / (2 * length) + LSB
    return e


def limited_bound(transform: np.ndarray) -> np.ndarray:
    """(F, 6) word steps: the bound of |MLEG - limited reference|: the running maximum of
    ``transform`` over the frames (the speed limit carries earlier errors) plus half a step
    (the cushion's SARS 1)."""
    return np.maximum.accumulate(transform, axis=0) + 0.5


@dataclass(frozen=True)
class Accuracy:
    """One flight's actuator words against the float64 reference, in word steps (2**-15 m).

    transformed, limited: (F, 6) |MLEGR - reference|, |MLEG - limited reference|;
    transform_bound, limited_bound: (F, 6) their derived bounds; limited_frames: bool (F, 6),
    where the limits changed the reference."""

    transformed: np.ndarray
    limited: np.ndarray
    transform_bound: np.ndarray
    limited_bound: np.ndarray
    limited_frames: np.ndarray

    @property
    def within(self) -> bool:
        return bool((self.transformed <= self.transform_bound).all()
                    and (self.limited <= self.limited_bound).all())

    def summary(self) -> dict:
        """Maxima in steps and mm: measured and bound, transformed and limited."""
        def both(x):
            return {"steps": float(x.max()), "mm": float(x.max() * LSB * 1e3)}
        return {"transformed": both(self.transformed),
                "transform_bound": both(self.transform_bound),
                "limited": both(self.limited), "limited_bound": both(self.limited_bound),
                "limited_frames": int(self.limited_frames.any(axis=1).sum())}


def measure(block, out, raw, geometry: pf.Geometry | None = None,
            looky_lsb: float | None = None) -> Accuracy:
    """``Accuracy`` of actuator words ``out`` (MLEG) and ``raw`` (MLEGR), signed (F, 6), that
    MOTOUT gave for ``block`` uint16[F, 6], against the transform of ``geometry`` (default the
    packaged base) with the constants it gives (``motout.constants``: a wrong word in the image
    is an error, not a wider bound); ``looky_lsb`` defaults to ``compare.looky_error_lsb()``
    (LOOKY swept on the machine)."""
    geometry = checks.optional(geometry, checks.instance, pf.Geometry, "geometry") or \
        pf.default_geometry()
    block = checks.word_array(block, "block")
    out, raw = (checks.finite_frames(x, what) for x, what in ((out, "out"), (raw, "raw")))
    if block.shape != out.shape or out.shape != raw.shape:
        raise Kss747ArgumentError(f"block, out and raw must be [frames, 6] alike, not "
                                  f"{block.shape}, {out.shape}, {raw.shape}")
    k = motout.constants(geometry)
    lam = compare.looky_error_lsb() if looky_lsb is None else looky_lsb
    ref_raw, ref_out = motout.reference(pf.leg_lengths(block_poses(block), geometry), k)
    bound = transform_bound(block, k, lam, geometry)
    return Accuracy(np.abs(raw - ref_raw), np.abs(out - ref_out), bound, limited_bound(bound),
                    np.abs(ref_out - ref_raw) > 0.5)


def stroke_bound(looky_lsb: float, samples: int = 200_000, seed: int = 1) -> tuple[float, int]:
    """(word steps, poses): the largest ``transform_bound`` over random poses inside the stroke
    (uniform within Table 1's single-DOF ranges, kept where every leg is within the stroke)."""
    g, table = pf.default_geometry(), pf.load_table1()
    p = np.random.default_rng(seed).uniform(table.position_min, table.position_max,
                                            size=(samples, 6))
    lengths = pf.leg_lengths(p, g)
    p = p[((lengths >= g.leg_min) & (lengths <= g.leg_max)).all(axis=1)]
    bound = transform_bound(motout.block_words(p), motout.constants(g), looky_lsb, g)
    return float(bound.max()), len(p)
