"""The output program MOTOUT (asm/reconstructed/MOTOUT.asm, ours): its constants, its limits in
float64, and the actuator words as lengths.

MOTOUT is the report's Fig. 2 block 13, the "actuator extension transformation" (lost, like
LOOKY and the executive): run by the executive after MAINMN2 every frame, it reads the motion
output block MOTION-6..-1 (MXC MYC MZ MYAWC MPITCHC MROLLC, MZ = MZC + BUMPS), forms the six leg
lengths of the base in fixed point and stores them, limited, as the actuator words MLEG1..6
(``kss747.variables``: extensions from LEGZERO, B0 fractions of 1 m).

Everything MOTOUT knows of the base is the block of DATA words between the CONSTANTS markers of
MOTOUT.asm, written from a ``Geometry`` by ``asm_constants`` (``tools/motout_constants.py``):

- the platform joints q_i (JQX/JQY/JQZ, 2 m scale) and minus the base joints in O_e, -b_i,
  as 32-bit words of 2**-25 m (JB.H/JB.L), with 2**11 added: the rounding of the leg vector to
  the 4 m words DX..DZ that are squared;
- LEGZERO = mid-stroke rounded to 2**-13 m, and C2 = its square (2**-27 m**2);
- the transform's range: S = |d|**2 is held within [SLOH, SHIH] * 2**-9 m**2 (lengths
  LEGZERO -/+ ``TRANSFORM_RANGE``), so that every Newton quotient fits a word; a leg vector
  component of 4 m or more (OV on its SALD) counts as the longest length;
- the soft stops SLO/SHI, ``MARGIN`` inside the stroke ends, the knees KLO/KHI ``CUSHION``
  before them (between knee and stop a leg moves at half the rate of its transformed length),
  and DMAX, the leg speed limit of the geometry times one frame.

``limit`` applies exactly those limits in float64 to float64 leg lengths: with
``kss747.platform.leg_lengths`` of the same commands it is the reference the emulated words are
held against (``kss747.motout_accuracy``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from kss747 import checks
from kss747 import variables as V
from kss747.errors import GeometryError, Kss747ArgumentError, Kss747ArgumentTypeError
from kss747.frame import FRAME_S
from kss747.platform import Geometry, default_geometry
from sigma2 import Machine
from sigma2.frames import run_frames

MARGIN = 0.03
"""m: the soft stops lie this far inside the stroke ends. The largest overshoot of the base's
second-order lag beyond a command moving at the leg speed limit and then held is 23.6 mm (the
linear programme of ``kss747.base.worst_overshoot``), so a limited command keeps the base off
its end stops."""
CUSHION = 0.10
"""m: the cushion zone before each soft stop; there the command moves half as far as the
transformed length, so that it reaches the stop 2 * CUSHION beyond the knee."""
TRANSFORM_RANGE = 0.84
"""m: the transform holds lengths within LEGZERO -/+ this; every length it clamps lies
beyond where the limits give the soft stop (``check_geometry``)."""
NEWTON_STEPS = 3
"""Newton steps of the square root, from LEGZERO: the first is the tangent; within the range
where the limits do not give a soft stop the third leaves less than 4e-6 m."""
LEG_LSB = V.S_LEG / V.WORD_STEPS
"""m: one step of an actuator word (2**-15 m)."""
CONSTANTS_BEGIN = "* ---- CONSTANTS: WRITTEN BY TOOLS/MOTOUT_CONSTANTS.PY, DO NOT EDIT ----"
CONSTANTS_END = "* ---- END OF CONSTANTS ----"


@dataclass(frozen=True)
class Constants:
    """MOTOUT's DATA words for one geometry (signed integers; the 32-bit ones whole)."""

    joints: np.ndarray        # (6, 3) q_i, words of S_JOINT
    minus_base: np.ndarray    # (6, 3) round(-b_i * 2**25) + 2**11, 32-bit
    legzero: int              # LEGZERO, 2**-13 m
    s_low: int                # SLOH: the least S, 2**-9 m**2
    s_high: int               # SHIH: the largest S, 2**-9 m**2
    knee_low: int             # KLO, actuator word steps (2**-15 m)
    stop_low: int             # SLO
    knee_high: int            # KHI
    stop_high: int            # SHI
    step: int                 # DMAX: the most an actuator word may move in one frame
    neutral: np.ndarray       # (6,) the actuator words of the neutral pose (MLEG before frame 0)
    k_xy: int = round(V.S_X * 2**11)    # KXY: MXC, MYC words to 2**-25 m (MUL, SARD 1)
    k_z: int = round(V.S_Z * 2**9)      # KZ: MZ words to 2**-25 m (MUL, SALD 1)
    k_1pi: int = round(2**16 / math.pi)  # K1PI: angle words (rad) to LOOKY's angle / pi

    @property
    def legzero_m(self) -> float:
        """m: the length an actuator word of 0 commands."""
        return self.legzero / 2**V.LEGZERO_BITS

    @property
    def c2(self) -> int:
        """LEGZERO**2 in 2**-27 m**2 (the word pair C2H/C2L)."""
        return 2 * self.legzero**2

    def lengths_m(self, words) -> np.ndarray:
        """m: the lengths actuator words (signed steps) command."""
        return self.legzero_m + np.asarray(words, dtype=np.float64) * LEG_LSB


def constants(geometry: Geometry | None = None) -> Constants:
    """MOTOUT's constants for ``geometry`` (default: the packaged KSS B-747 base);
    ``GeometryError`` if its word formats cannot hold that base (``check_geometry``)."""
    g = checks.optional(geometry, checks.instance, Geometry, "geometry") or default_geometry()
    legzero = round((g.leg_min + g.leg_max) / 2 * 2**V.LEGZERO_BITS)
    c = legzero / 2**V.LEGZERO_BITS
    per_m = V.WORD_STEPS / V.S_LEG
    stop_high = math.floor((g.leg_max - MARGIN - c) * per_m)
    stop_low = math.ceil((g.leg_min + MARGIN - c) * per_m)
    cushion = round(CUSHION * per_m)
    k = Constants(
        joints=np.rint(g.platform_joints / V.S_JOINT * V.WORD_STEPS).astype(np.int64),
        minus_base=np.rint(-g.base_joints_earth * 2**V.LEGVEC_BITS).astype(np.int64) + 2**11,
        legzero=legzero,
        s_low=math.floor((c - TRANSFORM_RANGE)**2 * S_HIGH_WORD_PER_M2),
        s_high=math.ceil((c + TRANSFORM_RANGE)**2 * S_HIGH_WORD_PER_M2),
        knee_low=stop_low + cushion, stop_low=stop_low,
        knee_high=stop_high - cushion, stop_high=stop_high,
        step=math.floor(g.leg_speed_max * FRAME_S * per_m),
        neutral=np.rint((g.neutral_lengths - c) * per_m).astype(np.int64))
    check_geometry(g, k)
    return k


S_HIGH_WORD_PER_M2 = 2**(V.LEGSQ_BITS - 16)
"""The high word of S = |d|**2 (32 bits of 2**-25 m**2) counts 2**-9 m**2."""


def newton_error(length: float, legzero: float, steps: int = NEWTON_STEPS) -> float:
    """m: what ``steps`` exact Newton steps from ``legzero`` leave of sqrt(length**2) (the
    first step is the tangent at legzero; after it every iterate lies above the root and
    e_next = e**2 / (2 (length + e)))."""
    e = (length - legzero)**2 / (2 * legzero)
    for _ in range(steps - 1):
        e = e * e / (2 * (length + e))
    return e


def check_geometry(g: Geometry, k: Constants) -> None:
    """Raise ``GeometryError`` naming the first rule of MOTOUT's words ``g`` breaks: joints
    within their words, the leg vector sums within 32 bits, every Newton quotient within a
    word, the clamped lengths beyond the soft stops' reach, ``NEWTON_STEPS`` enough there."""
    c, lsb = k.legzero_m, LEG_LSB
    low, high = (math.sqrt(s / S_HIGH_WORD_PER_M2) for s in (k.s_low, k.s_high))
    reach = ((k.stop_low - (k.knee_low - k.stop_low)) * lsb + c,      # lengths where the
             (k.stop_high + (k.stop_high - k.knee_high)) * lsb + c)   # stops are reached
    rules = [
        (np.all(np.abs(k.joints) < V.WORD_STEPS), "a platform joint coordinate is not "
         f"within -/+{V.S_JOINT:g} m"),
        (np.all(np.abs(g.platform_joints).sum(axis=1) < 2 * V.S_JOINT),
         f"a platform joint is {2 * V.S_JOINT:g} m or more from the centroid (|x|+|y|+|z|)"),
        (np.all(np.abs(g.base_joints_earth) + np.abs(g.platform_joints).sum(axis=1)[:, None]
                + V.S_Z < 2**(31 - V.LEGVEC_BITS)), "a leg vector sum can pass 32 bits"),
        (high < V.S_LEGVEC, f"the transform range passes {V.S_LEGVEC:g} m"),
        (max(abs(low**2 - c * c), high**2 - c * c) / (2 * c) < V.S_LEG - lsb
         and max(c - low, high - c) < V.S_LEG - lsb, "a Newton step can pass 1 m"),
        (low <= reach[0] and high >= reach[1], "the transform range does not reach the soft "
         "stops' lengths"),
        (max(newton_error(reach[0], c), newton_error(reach[1], c)) < lsb / 8,
         f"{NEWTON_STEPS} Newton steps are too few for the stroke"),
        (k.knee_low < k.knee_high and k.step > 0, "the stroke is too short for the cushions"),
        (np.all((k.neutral > k.knee_low) & (k.neutral < k.knee_high)),
         "the neutral legs lie in a cushion zone"),
    ]
    for ok, what in rules:
        if not ok:
            raise GeometryError(f"MOTOUT cannot hold this base: {what}")


def _data(label: str, values, comment: str = "", hex_words: bool = False) -> str:
    """One DATA card: label in column 1, DATA in 10, the operand in 17, a comment after it."""
    words = [f"X'{int(v) & 0xFFFF:04X}'" if hex_words else str(int(v)) for v in values]
    line = f"{label:<8} DATA   {','.join(words)}"
    return f"{line:<40} {comment}".rstrip() if comment else line


def asm_constants(k: Constants, source: str) -> str:
    """The card images between MOTOUT.asm's CONSTANTS markers for constants ``k`` of the
    geometry named ``source``: every DATA word MOTOUT holds of the base (markers excluded)."""
    base = k.minus_base
    lines = ["*        SCALES OF THE BLOCK (KSS747/VARIABLES.PY)",
             _data("KXY", [k.k_xy], "11.3952 * 2**11: X, Y TO 2**-25 M"),
             _data("KZ", [k.k_z], "49.854 * 2**9: Z TO 2**-25 M"),
             _data("K1PI", [k.k_1pi], "2**16/PI: ANGLE TO ANGLE/PI"),
             f"*        BASE: {source}",
             "*        PLATFORM JOINTS Q(I) IN THE PLATFORM FRAME, B0 OF 2 M, LEGS 1-6",
             _data("JQX", k.joints[:, 0]), _data("JQY", k.joints[:, 1]),
             _data("JQZ", k.joints[:, 2]),
             "*        -B(I) + 2**11: BASE JOINTS IN O(E), 2**-25 M, 32 BITS (H, L)"]
    for axis, name in enumerate("XYZ"):
        lines += [_data(f"JB{name}H", base[:, axis] >> 16),
                  _data(f"JB{name}L", base[:, axis] & 0xFFFF, hex_words=True)]
    lines += [
        "*        LEGZERO (MID-STROKE, 2**-13 M) AND ITS SQUARE (2**-27 M**2)",
        _data("LEGZERO", [k.legzero], f"{k.legzero_m:.7f} M"),
        _data("C2H", [k.c2 >> 16]), _data("C2L", [k.c2 & 0xFFFF], hex_words=True),
        "*        THE RANGE OF S = D**2 (HIGH WORD, 2**-9 M**2)",
        _data("SLOH", [k.s_low], f"({math.sqrt(k.s_low / S_HIGH_WORD_PER_M2):.4f} M)**2"),
        _data("SHIH", [k.s_high], f"({math.sqrt(k.s_high / S_HIGH_WORD_PER_M2):.4f} M)**2"),
        "*        LIMITS, ACTUATOR WORDS (2**-15 M FROM LEGZERO)",
        _data("KLO", [k.knee_low], "LOWER KNEE"), _data("SLO", [k.stop_low], "LOWER STOP"),
        _data("KHI", [k.knee_high], "UPPER KNEE"), _data("SHI", [k.stop_high], "UPPER STOP"),
        _data("DMAX", [k.step], "LEG SPEED * 50 MS"), _data("DMAX2", [2 * k.step]),
        "*        THE ACTUATOR WORDS (D/A), AT THE NEUTRAL POSE BEFORE FRAME 0"]
    lines += [_data(f"MLEG{i + 1}", [w]) for i, w in enumerate(k.neutral)]
    lines += ["*        THE TRANSFORMED LENGTHS BEFORE THE LIMITS"]
    lines += [_data(f"MLEGR{i + 1}", [w]) for i, w in enumerate(k.neutral)]
    return "\n".join(lines)


def with_constants(text: str, block: str) -> str:
    """MOTOUT.asm's ``text`` with the lines between its CONSTANTS markers replaced by
    ``block``; ``ValueError`` if the markers are not there once each, in order."""
    lines = text.split("\n")
    if lines.count(CONSTANTS_BEGIN) != 1 or lines.count(CONSTANTS_END) != 1:
        raise ValueError("the CONSTANTS markers are not in the file once each")
    first, last = lines.index(CONSTANTS_BEGIN), lines.index(CONSTANTS_END)
    if last < first:
        raise ValueError("the CONSTANTS markers are out of order")
    return "\n".join(lines[:first + 1] + block.split("\n") + lines[last:])


LEGS = tuple(f"MLEG{i}" for i in range(1, 7))
"""The actuator words (D/A), legs 1..6."""
RAW_LEGS = tuple(f"MLEGR{i}" for i in range(1, 7))
"""The transformed lengths before the limits, legs 1..6."""
HALT_AT = 0x7000
"""``run_block``'s return address: a ``B $`` word clear of the image (which ends below 4000)."""
BUDGET = 5_000
"""Instructions one call of MOTOUT may take in ``run_block`` (it takes about 1,500)."""


def image_constants(image) -> Constants:
    """The constants an image's MOTOUT holds, read from its memory: the words its geometry
    gave (``constants``) as they were linked (LEGZERO, the limits, the neutral words)."""
    mem, sym = V.signed_words(image.memory), image.symbols
    word = {name: int(mem[sym[name]]) for name in
            ("LEGZERO", "SLOH", "SHIH", "KLO", "SLO", "KHI", "SHI", "DMAX")}
    scales = {name: int(image.memory[sym[name]]) for name in ("KXY", "KZ", "K1PI")}
    table = {axis: mem[sym[f"JQ{axis}"]:sym[f"JQ{axis}"] + 6] for axis in "XYZ"}
    base = {axis: mem[sym[f"JB{axis}H"]:sym[f"JB{axis}H"] + 6] * 65536
            + image.memory[sym[f"JB{axis}L"]:sym[f"JB{axis}L"] + 6] for axis in "XYZ"}
    return Constants(np.stack([table[a] for a in "XYZ"], axis=1),
                     np.stack([base[a] for a in "XYZ"], axis=1), word["LEGZERO"],
                     word["SLOH"], word["SHIH"], word["KLO"], word["SLO"], word["KHI"],
                     word["SHI"], word["DMAX"], mem[[sym[n] for n in LEGS]].astype(np.int64),
                     scales["KXY"], scales["KZ"], scales["K1PI"])


def run_block(block, image, *, fast: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """Run MOTOUT alone on the machine for any motion output blocks: ``block`` uint16[F, 6]
    (MXC MYC MZ MYAWC MPITCHC MROLLC words, row k written to MOTION-6..-1 before call k), on
    one machine loaded with ``image`` (a ``harness.KssImage``), MOTOUT returning to a ``B $``
    at ``HALT_AT`` each time. Returns (MLEG1..6, MLEGR1..6) as signed int64[F, 6] words after
    each call: the limits carry over from call to call as from frame to frame."""
    checks.flag(fast, "fast")
    words = checks.word_array(block, "block")
    if words.ndim != 2 or words.shape[1] != 6:
        raise Kss747ArgumentError(f"block must be words [frames, 6], not shape {words.shape}")
    if not all(hasattr(image, a) for a in ("memory", "symbols")) or "MOTOUT" not in getattr(
            image, "symbols", {}):
        raise Kss747ArgumentTypeError(f"image must be a KssImage with MOTOUT, not "
                                      f"{type(image).__name__}")
    sym = image.symbols
    machine = Machine()
    machine.mem[:] = image.memory
    machine.mem[HALT_AT] = 0x4800                                 # B $
    machine.mem[sym["PROGRETN"]] = HALT_AT
    record = [sym[n] for n in LEGS + RAW_LEGS]
    run = run_frames(machine, sym["MOTOUT"], HALT_AT, np.arange(6) + sym["MOTION"] - 6, words,
                     record, budget_per_frame=BUDGET, fast=fast)
    recorded = V.signed_words(run.recorded)
    return recorded[:, :6], recorded[:, 6:]


def block_words(poses) -> np.ndarray:
    """uint16[F, 6]: the motion output block words of (F, 6) SI poses [x, y, z (m), psi, theta,
    phi (rad)] (``variables.MOTION_BLOCK`` scales, rounded, clipped to the words)."""
    p = checks.finite_frames(poses, "poses")
    lsb = np.array([V.variable(s).lsb for s in V.MOTION_BLOCK])
    steps = np.clip(np.rint(p / lsb), -V.WORD_STEPS, V.WORD_STEPS - 1).astype(np.int64)
    return (steps & 0xFFFF).astype(np.uint16)


def reference(lengths, k: Constants) -> tuple[np.ndarray, np.ndarray]:
    """MOTOUT's arithmetic replaced by float64: ``lengths`` (F, 6) m (``platform.leg_lengths`` of
    the block's commands) -> (transformed, limited), each (F, 6) in actuator word steps (floats):
    the length held within the transform's range (MLEGR), then the cushions, soft stops and the
    speed limit from the neutral words (MLEG), all with ``k``'s thresholds."""
    x = checks.finite_frames(lengths, "lengths")
    checks.instance(k, Constants, "k")
    low, high = (math.sqrt(v / S_HIGH_WORD_PER_M2) for v in (k.s_low, k.s_high))
    raw = (np.clip(x, low, high) - k.legzero_m) / LEG_LSB
    cushioned = np.where(raw >= k.knee_high,
                         np.minimum(k.knee_high + (raw - k.knee_high) / 2, k.stop_high), raw)
    cushioned = np.where(raw < k.knee_low,
                         np.maximum(k.knee_low + (raw - k.knee_low) / 2, k.stop_low), cushioned)
    return raw, _speed_limited(cushioned, k.neutral.astype(np.float64), float(k.step))


@njit(cache=True)
def _speed_limited(target, start, step):
    """Each column of ``target`` (F, 6) followed from ``start`` at most ``step`` per frame."""
    out = np.empty_like(target)
    last = start.copy()
    for f in range(target.shape[0]):
        for i in range(target.shape[1]):
            last[i] = min(max(target[f, i], last[i] - step), last[i] + step)
            out[f, i] = last[i]
    return out
