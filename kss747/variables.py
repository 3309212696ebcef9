"""THE variable map of MAINMN1 / MAINMN2: symbol, SI unit, scale, role, description.

Every scale factor of the application lives here. A word w of a ``fraction`` variable is the
signed B0 fraction w / 32768 of its scale S (Appendix A: "x / S"): ``value_SI = w / 32768 * S``.
Other kinds:

- ``low``: the unsigned least-significant half L of a double-precision integrator whose
  most-significant half is ``pair`` (Appendix B's "L/S PART"); the pair is
  (M * 65536 + L) / 2**31 * S, so L alone is ``L / 2**31 * S``.
- ``count``: a signed integer (TIMER counts frames up to 0).
- ``flag``: a signed word tested by sign or for zero (VBOG, VVXBP, STOPFLAG, LTCNDT).
- ``bits``: a word of discrete bits (ACTFLG04, DISOP075).

Roles: ``input`` (written by the harness before every frame), ``output`` (the six lead-
compensated commands to the motion output program, and the heave word MZ of that block, which
includes the runway bumps), ``state`` (everything else the programs keep or compute; the
reference models reproduce them). Addresses are never typed here: they come from the linked
image's symbol table (``symbol_address``).

Where the program's arithmetic gives a word another scale than Appendix A states, the entry
records what the program does and says so in ``note`` (docs/kss-system.md#half-scale-roll).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np

from kss747 import checks
from kss747.errors import Kss747ArgumentTypeError, Kss747Error
from kss747.frame import FRAME_S
from sigma2 import isa

G = 9.81
"""m/s^2, the report's g (Appendix A: KXU1 = 1.748 / 10 * 9.81)."""
WORD_STEPS = 32768
"""A B0 fraction's word steps per unit: value = word / 32768 * S."""

S_X, S_Z = 11.3952, 49.854
"""m, the position scales of the x/y and z filters (Appendix A: S_x = S_y, S_z)."""

# The word formats of the output program MOTOUT (ours; kss747.motout derives its constants).
S_LEG = 1.0
"""m: actuator words MLEG1..6 / MLEGR1..6, the extension from the D/A zero LEGZERO (2**-15 m)."""
S_JOINT = 2.0
"""m: the platform joint coordinates JQX/JQY/JQZ (platform frame), B0 fractions of 2 m."""
S_LEGVEC = 4.0
"""m: the leg vector components DX/DY/DZ that are squared, B0 fractions of 4 m (2**-13 m)."""
LEGVEC_BITS, LEGSQ_BITS, LEGZERO_BITS = 25, 25, 13
"""Binary places: of the 32-bit leg vector sums (base joints JB..H/L, the translations PX..PZ;
m), of S = DX**2 + DY**2 + DZ**2 (32 bits, m**2; its Newton residuals 2**-27 m**2), and of
LEGZERO, the one-word length (m) the actuator words count from."""


class InputRangeError(Kss747Error):
    """An input value that does not fit its word (or the program's own range for it).
    ``where``: the place the value was read from, if a file (``file:line`` of a CSV row, or the
    file), put before the message; ``at(where)`` is the same error located there."""

    def __init__(self, symbol: str, frame: int, value: float, low: float, high: float,
                 unit: str, why: str, where: str | None = None):
        self.symbol, self.frame, self.value, self.low, self.high = symbol, frame, value, low, high
        self.unit, self.why, self.where = unit, why, where
        column = f"{where}: column {symbol}" if where else symbol
        super().__init__(
            f"{column}: frame {frame} (t = {frame * FRAME_S:.2f} s): {value:.6g} {unit} is "
            f"outside {low:+.6g} .. {high:+.6g} {unit} ({why}); use saturate=True (kss747 fly "
            f"--saturate) to clip and record the frames")

    def at(self, where: str) -> InputRangeError:
        """This error, located at ``where``."""
        return InputRangeError(self.symbol, self.frame, self.value, self.low, self.high,
                               self.unit, self.why, where)


class UnknownVariableError(Kss747Error, KeyError):
    """A symbol that is not in the variable map, or not in the linked image."""

    def __str__(self) -> str:
        return str(self.args[0])


@dataclass(frozen=True)
class Variable:
    """One word of the programs. ``scale`` S: value_SI = word / 32768 * S (see module doc)."""

    symbol: str
    unit: str
    scale: float
    role: str             # input | output | state
    description: str
    kind: str = "fraction"  # fraction | low | count | flag | bits
    pair: str = ""        # for kind "low": the most-significant half
    note: str = ""        # where the program differs from Appendix A

    @property
    def lsb(self) -> float:
        """SI value of one word step."""
        if self.kind == "low":
            return self.scale / 2**31
        return self.scale / WORD_STEPS if self.kind == "fraction" else 1.0


def _v(symbol, unit, scale, role, description, **kw) -> Variable:
    return Variable(symbol, unit, scale, role, description, **kw)


def _pair(high: str, low: str, unit: str, scale: float, description: str) -> tuple:
    """A double-precision integrator: its M/S word and its L/S word (kind ``low``)."""
    return (_v(high, unit, scale, "state", f"{description}, M/S part"),
            _v(low, unit, scale, "state", f"L/S part of {high}", kind="low", pair=high))


VRRD_SCALE = 4.0
"""rad/s^2: the scale at which the lost flight program delivered p dot in VRRD, an ASSUMPTION
(the interface, not the program, fixes it). Evidence for 4 (the default, what the harness
writes): MAINMN1's listing says so twice, "S PHI HP DD = 4 RAD/SEC 2" and "VRRD = 4 RAD/SEC 2"
(Part 1 lines 208-212) and "ADRL VRRD ROLL ACCEL. 2B2" (line 344, B2 = scale 4), and Appendix A's
roll section states MROLLDD, the high-passed p dot that VRRD enters unscaled, at 4 rad/s^2.
Evidence for 2 (``VRRD_SCALE_ALTERNATIVE``): Appendix A's summation section writes
"p_s dot / 2 = p_lp dot / 2 + p_hp dot / 2", SROLLDD = BROLLDD + MROLLDD, i.e. the high-pass
term at the sum's scale 2, and Fig. 1c's "the rotational accelerations agree very well" holds
only then: in ``aileron-step`` the cab's roll acceleration SROLLDD is 0.47 of the aircraft's
p dot at 4 (correlation 0.97), 0.96 at 2 (correlation 0.97; ``kss747.fig1``, 12 s). At 4 the
roll cue is half-scale (SROLLDD, SROLLDM below); at 2 the whole high-pass roll chain (MROLLDD,
MROLLDM, MROLLM, and with it KY1's specific-force correction) doubles and the sums carry it at
its value. Runnable both ways: a sweep variant ``scale = { VRRD = 2 }`` (VRRD_SCALE /
VRRD_SCALE_ALTERNATIVE: the same p dot in a word at half the scale; ``docs/sweep-vrrd.toml``)
and ``kss747.fig1`` (``docs/fig1-vrrd-scale.png``)."""
VRRD_SCALE_ALTERNATIVE = 2.0
"""rad/s^2: the other reading of VRRD's interface scale (``VRRD_SCALE``)."""

_HALF_ROLL = ("the program adds the scale-{hp} word {m} to the scale-{lp} word {b} and uses the "
              "sum at scale {lp} (Appendix A states both at {lp}): the high-pass roll term "
              "enters at half its value - the half-scale roll cue of the 1975 program")

_TABLE = [
    # ---- inputs: the flight-program words MAINMN1/2 read (Appendix A, FLTXREF, MOTXREF)
    _v("MFXWB", "g", 1.748, "input", "F_x / W, total force (weight included: 0 at rest, "
       "eq. 4.3): wind axes off ground, body axes on ground"),
    _v("MFYWB", "g", 2.0, "input", "F_y / W, total force (weight included: 0 at rest, "
       "eq. 4.3): wind axes off ground, body axes on ground"),
    _v("MFZWB", "g", 6.0, "input", "F_z / W, total force (weight included: 0 at rest, "
       "eq. 4.3): wind axes off ground, body axes on ground"),
    _v("VCSAB", "1", 1.0, "input", "cos alpha_b, body angle of attack"),
    _v("VSNAB", "1", 1.0, "input", "sin alpha_b"),
    _v("VCSB", "1", 1.0, "input", "cos beta, sideslip"),
    _v("VSNB", "1", 1.0, "input", "sin beta"),
    _v("VCSPB", "1", 1.0, "input", "cos theta, pitch attitude"),
    _v("VSNPB", "1", 1.0, "input", "sin theta"),
    _v("VSNRB", "1", 1.0, "input", "sin phi, roll attitude"),
    _v("VPR", "rad/s", 1.0, "input", "q, body pitch rate"),
    _v("VHR", "rad/s", 1.0, "input", "r, body yaw rate"),
    _v("VRR", "rad/s", 2.0, "input", "p, body roll rate"),
    _v("VPRD", "rad/s^2", 2.0, "input", "q dot, body pitch acceleration"),
    _v("VHRD", "rad/s^2", 2.0, "input", "r dot, body yaw acceleration"),
    _v("VRRD", "rad/s^2", VRRD_SCALE, "input", "p dot, body roll acceleration",
       note="the interface scale is an assumption: VRRD_SCALE (4, the listing) or "
            "VRRD_SCALE_ALTERNATIVE (2, the summation section and Fig. 1c)"),
    _v("BUMPS", "m", S_Z, "input", "runway-bumps heave increment, added to MZ (scale of MZC)"),
    _v("VBOG", "1", 1.0, "input", "on-ground flag: negative = on ground", kind="flag"),
    _v("VVXBP", "1", 1.0, "input", "ground speed: only zero / non-zero is used", kind="flag"),
    _v("ACTFLG04", "1", 1.0, "input", "executive flags; 0880 = flight / total freeze",
       kind="bits"),
    _v("DISOP075", "1", 1.0, "input", "console discretes; bit 12 (0008) = 0: return to ground",
       kind="bits"),
    # ---- MAINMN1: rescaling and wind-to-body transformation (Appendix A, section 3)
    _v("UWD", "m/s^2", 10.0, "state", "x acceleration u'-rv, wind axes (LOOP1: MFXWB * KXU1)"),
    _v("VWD", "m/s^2", 8.0, "state", "y acceleration v'+ru-pw, wind axes (MFYWB * KYV1)"),
    _v("WWD", "m/s^2", 40.0, "state", "z acceleration w'-qu+pv, wind axes (MFZWB * KZW1)"),
    _v("UBD", "m/s^2", 10.0, "state", "u' - r v, body axes (no +qw term, Appendix A)"),
    _v("VBDM", "m/s^2", 8.0, "state", "v' + r u - p w, body axes"),
    _v("WBD", "m/s^2", 40.0, "state", "w' - q u + p v, body axes"),
    _v("TIMER", "frame", 1.0, "state", "ground/air hold timer: -20 counting up to 0",
       kind="count"),
    _v("LTCNDT", "1", 1.0, "state", "VBOG of the last frame (last time condition)", kind="flag"),
    _v("STOPFLAG", "1", 1.0, "state", "-1: longitudinal chain held (ground/air transition)",
       kind="flag"),
    # ---- pitch, roll, yaw high-pass (section 9)
    _v("MPITCHDD", "rad/s^2", 2.0, "state", "q dot high-passed (tau 6 s)"),
    *_pair("MPITCHDM", "MPITCHDL", "rad/s", 1.0, "q high-passed"),
    *_pair("MPITCHM", "MPITCHL", "rad", 1.0, "theta_hp"),
    _v("MROLLDD", "rad/s^2", 4.0, "state", "p dot high-passed (tau 6 s)"),
    *_pair("MROLLDM", "MROLLDL", "rad/s", 2.0, "p high-passed"),
    *_pair("MROLLM", "MROLLL", "rad", 2.0, "phi_hp"),
    _v("MYAWDD", "rad/s^2", 2.0, "state", "r dot high-passed (tau 1.5 s)"),
    *_pair("MYAWDM", "MYAWDL", "rad/s", 1.0, "r high-passed"),
    *_pair("MYAWM", "MYAWL", "rad", 1.0, "psi_hp"),
    _v("MXDD", "m/s^2", 10.0, "state", "x specific-force error KX1 * theta_hp"),
    _v("MYDD", "m/s^2", 8.0, "state", "y specific-force error KY1 * phi_hp"),
    # ---- centroid transformation (section 5)
    _v("UBCD", "m/s^2", 10.0, "state", "x acceleration at the motion centroid"),
    _v("VBCD", "m/s^2", 8.0, "state", "y acceleration at the motion centroid"),
    _v("WBCD", "m/s^2", 40.0, "state", "z acceleration at the motion centroid"),
    # ---- longitudinal high-pass and low-pass (sections 6.1, 9.1)
    _v("BXDD", "m/s^2", 10.0, "state", "x'' high-passed (tau 0.7 s)"),
    *_pair("BXDM", "BXDL", "m/s", 10.0, "x' high-passed"),
    *_pair("BXM", "BXL", "m", S_X, "x high-passed"),
    _v("BPITCHDD", "rad/s^2", 1.0, "state", "q dot of the pitch tilt (low-pass, tau 2 s)"),
    *_pair("BPITCHDM", "BPITCHDL", "rad/s", 1.0, "q of the pitch tilt"),
    *_pair("BPITCHM", "BPITCHL", "rad", 1.0, "theta_lp, the pitch tilt"),
    # ---- lateral high-pass and low-pass (sections 6.2, 9.2)
    _v("BYDD", "m/s^2", 8.0, "state", "y'' high-passed (tau 1 s)"),
    *_pair("BYDM", "BYDL", "m/s", 10.0, "y' high-passed"),
    *_pair("BYM", "BYL", "m", S_X, "y high-passed"),
    _v("BROLLDD", "rad/s^2", 2.0, "state", "p dot of the roll tilt (low-pass, tau 2 s)"),
    *_pair("BROLLDM", "BROLLDL", "rad/s", 1.0, "p of the roll tilt"),
    *_pair("BROLLM", "BROLLL", "rad", 1.0, "phi_lp, the roll tilt"),
    # ---- vertical high-pass (section 6.3)
    _v("BZDD", "m/s^2", 40.0, "state", "z'' high-passed (tau 0.7 s)"),
    *_pair("BZDM", "BZDL", "m/s", 10.0, "z' high-passed"),
    *_pair("BZM", "BZL", "m", S_Z, "z high-passed"),
    # ---- MAINMN2: sums of rotational accelerations and rates (sections 9, 10)
    _v("SPITCHDD", "rad/s^2", 1.0, "state", "q dot sum: 2 * MPITCHDD + BPITCHDD"),
    _v("SROLLDD", "rad/s^2", 2.0, "state", "p dot sum: MROLLDD + BROLLDD",
       note=_HALF_ROLL.format(hp=4, lp=2, m="MROLLDD", b="BROLLDD")),
    _v("SPITCHDM", "rad/s", 1.0, "state", "q sum: MPITCHDM + BPITCHDM"),
    _v("SROLLDM", "rad/s", 1.0, "state", "p sum: MROLLDM + BROLLDM",
       note=_HALF_ROLL.format(hp=2, lp=1, m="MROLLDM", b="BROLLDM")),
    # ---- Euler rates, washout, angles, their sines and cosines (sections 10, 11)
    _v("MPITCHSD", "rad/s", 1.0, "state", "theta dot_i, Euler pitch rate"),
    _v("MROLLSD", "rad/s", 1.0, "state", "phi dot_i, Euler roll rate"),
    _v("MYAWSD", "rad/s", 1.0, "state", "psi dot_i, Euler yaw rate"),
    _v("MPITCHMD", "rad/s", 1.0, "state", "theta dot_m, pitch rate after washout (200 s)"),
    _v("MROLLMD", "rad/s", 1.0, "state", "phi dot_m, roll rate after washout (200 s)"),
    _v("MYAWMD", "rad/s", 1.0, "state", "psi dot_m, yaw rate after washout (20 s)"),
    *_pair("MPITCHSM", "MPITCHSL", "rad", 1.0, "theta_m, simulator pitch angle"),
    *_pair("MROLLSM", "MROLLSL", "rad", 1.0, "phi_m, simulator roll angle"),
    *_pair("MYAWSM", "MYAWSL", "rad", 1.0, "psi_m, simulator yaw angle"),
    _v("SPITCHSM", "1", 1.0, "state", "sin theta_m (LOOKY)"),
    _v("SMROLLSM", "1", 1.0, "state", "sin phi_m (LOOKY)"),
    _v("SMYAWSM", "1", 1.0, "state", "sin psi_m (LOOKY)"),
    _v("CPITCHSM", "1", 1.0, "state", "cos theta_m (LOOKY)"),
    _v("CMROLLSM", "1", 1.0, "state", "cos phi_m (LOOKY)"),
    _v("CMYAWSM", "1", 1.0, "state", "cos psi_m (LOOKY)"),
    # ---- translational sums, body to inertial, washout (sections 6, 7, 8)
    _v("SXDD", "m/s^2", 10.0, "state", "x'' sum: BXDD + MXDD"),
    _v("SYDD", "m/s^2", 8.0, "state", "y'' sum: BYDD + MYDD"),
    _v("MXSDD", "m/s^2", 10.0, "state", "x'' inertial"),
    _v("MYSDD", "m/s^2", 8.0, "state", "y'' inertial"),
    _v("MZSDD", "m/s^2", 40.0, "state", "z'' inertial"),
    _v("MXMDD", "m/s^2", 10.0, "state", "x'' after the translational washout (tau 2 s)"),
    *_pair("MXDM", "MXDL", "m/s", 10.0, "x' washed out"),
    *_pair("MXM", "MXL", "m", S_X, "x washed out"),
    _v("MYMDD", "m/s^2", 8.0, "state", "y'' after the translational washout (tau 2 s)"),
    *_pair("MYDM", "MYDL", "m/s", 10.0, "y' washed out"),
    *_pair("MYM", "MYL", "m", S_X, "y washed out"),
    _v("MZMDD", "m/s^2", 40.0, "state", "z'' after the translational washout (tau 2 s)"),
    *_pair("MZDM", "MZDL", "m/s", 10.0, "z' washed out"),
    *_pair("MZM", "MZL", "m", S_Z, "z washed out"),
    # ---- outputs: the lead-compensated commands (section 12) and the motion output block
    _v("MXC", "m", S_X, "output", "x_c, surge command (x forward)"),
    _v("MYC", "m", S_X, "output", "y_c, sway command (y right)"),
    _v("MZC", "m", S_Z, "output", "z_c, heave command (z down)"),
    _v("MYAWC", "rad", 1.0, "output", "psi_c, yaw command"),
    _v("MPITCHC", "rad", 1.0, "output", "theta_c, pitch command"),
    _v("MROLLC", "rad", 1.0, "output", "phi_c, roll command (MRLLC in Part 3)"),
    _v("MZ", "m", S_Z, "output", "heave word of the motion output block: MZC + BUMPS"),
    # ---- MOTOUT (ours): the actuator words, after and before the stroke and speed limits
    *(_v(f"MLEG{i}", "m", S_LEG, "output", f"actuator {i} length command (D/A word): "
         "extension from LEGZERO, limited to the stroke and the leg speed") for i in range(1, 7)),
    *(_v(f"MLEGR{i}", "m", S_LEG, "state", f"actuator {i} length as transformed, before the "
         "limits: extension from LEGZERO (held within the transform's range)")
      for i in range(1, 7)),
]

VARIABLES: dict[str, Variable] = {v.symbol: v for v in _TABLE}
"""Every variable by symbol, in Appendix A order."""
COMMANDS = ("MXC", "MYC", "MZC", "MYAWC", "MPITCHC", "MROLLC")
"""The six commands in the order of a ``kss747.platform`` pose [x, y, z, psi, theta, phi]."""
MOTION_BLOCK = ("MXC", "MYC", "MZ", "MYAWC", "MPITCHC", "MROLLC")
"""The motion output block MOTION-6 .. MOTION-1 as the motion output program reads it, in pose
order: the six commands copied by ``STA MOTION,1`` with the heave word MZ = MZC + BUMPS (Part 2
lines 631-647). The actuator lengths are the Stewart transform of this pose."""
INPUTS = tuple(v.symbol for v in _TABLE if v.role == "input")
"""The words the harness writes before every frame."""
RECORDED = tuple(v.symbol for v in _TABLE if v.role != "input")
"""The words a flight records at every frame end (outputs and states)."""

DISCRETE_WORDS: dict[str, tuple[str, int, int]] = {
    "on_ground": ("VBOG", 0xFFFF, 0x0000),
    "ground_speed_zero": ("VVXBP", 0x0000, 0x0001),
    "freeze": ("ACTFLG04", 0x0880, 0x0000),
    "return_to_ground": ("DISOP075", 0x0000, 0x0008),
}
"""discrete -> (symbol, word when True, word when False). VBOG: any negative word is "on
ground" (Part 1 line 52 BAN), off ground must be 0 so that a run starting in the air matches
LTCNDT's initial 0 (line 146); FFFF is ours. VVXBP: only = 0 is tested (line 56); 0001 is ours.
ACTFLG04: the mask BIT4&8 = 0880 (Part 1 line 347, Part 2 line 177). DISOP075: bit 12 = 0008
(Part 2 lines 144-146, BIT12); all other bits 0."""

FREEZE_MASK = DISCRETE_WORDS["freeze"][1]
RETURN_TO_GROUND_BIT = DISCRETE_WORDS["return_to_ground"][2]

RESCALE = (("MFXWB", "KXU1"), ("MFYWB", "KYV1"), ("MFZWB", "KZW1"))
"""LOOP1 (Part 1 lines 41-47): each F/W word times its KSCALE constant, SALD 3."""
RESCALE_SHIFT_AT = ("LOOP1", 2)
"""The SALD of LOOP1: the word at LOOP1 + 2 (line 44)."""


def variable(symbol: str) -> Variable:
    """The entry for ``symbol`` (a str); ``UnknownVariableError`` names it if there is none."""
    checks.text(symbol, "symbol")
    try:
        return VARIABLES[symbol]
    except KeyError:
        raise UnknownVariableError(f"no variable {symbol!r} in kss747.variables") from None


def symbol_address(symbol: str, symbols: Mapping[str, int]) -> int:
    """The address of ``symbol`` in a linked image's symbol table (``build_image().symbols``)."""
    checks.text(symbol, "symbol")
    checks.mapping(symbols, "symbols", "of symbol -> address")
    try:
        value = symbols[symbol]
    except KeyError:
        raise UnknownVariableError(f"symbol {symbol!r} is not in the linked image") from None
    return checks.integer(value, f"symbols[{symbol!r}]", 0, isa.WORD_MASK)


def signed_words(words) -> np.ndarray:
    """uint16 words -> int64 two's-complement values."""
    return np.asarray(words, dtype=np.uint16).astype(np.int16).astype(np.int64)


def to_si(symbol: str, words) -> np.ndarray:
    """Words of ``symbol`` -> float64 SI values (``count``/``flag``/``bits``: the integer)."""
    return _scaled(variable(symbol), checks.word_array(words, f"{symbol} words"))


def columns_to_si(symbols, words: np.ndarray) -> dict[str, np.ndarray]:
    """uint16[F, n] words, column i of ``symbols[i]`` (a frame runner's record) -> {symbol:
    float64[F]}: ``to_si`` of each column, from one transposed copy instead of n strided ones
    (for the harness's own record: no argument checks)."""
    rows = np.empty(words.shape[::-1], words.dtype)
    for first in range(0, len(words), TRANSPOSE_FRAMES):     # a block at a time, in cache
        rows[:, first:first + TRANSPOSE_FRAMES] = words[first:first + TRANSPOSE_FRAMES].T
    return {s: _scaled(variable(s), rows[i]) for i, s in enumerate(symbols)}


TRANSPOSE_FRAMES = 2048
"""Frames per block of ``columns_to_si``'s transposition (2048 x 103 words: 0.4 MB, in the
cache; numpy's own transposing copy is about 5 times slower)."""


def _scaled(v: Variable, w: np.ndarray) -> np.ndarray:
    """Checked uint16 words of ``v`` -> float64 SI values."""
    if v.kind == "low":
        return w.astype(np.float64) * v.lsb
    if v.kind == "bits":
        return w.astype(np.float64)
    return np.multiply(w.view(np.int16), v.lsb, dtype=np.float64)  # = signed(w) * lsb


def word_range(symbol: str) -> tuple[float, float]:
    """SI range a ``fraction`` word holds: -S .. +S (+S itself is stored as 7FFF, as the
    program's own +1 for a cosine: CPITCHSM DATA X'7FFF')."""
    v = variable(symbol)
    return -v.scale, v.scale


def to_words(symbol: str, values, saturate: bool = False,
             limit: tuple[float, float, str] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """SI values of an input ``symbol`` (one per frame) -> (uint16 words, saturated bool[F]).

    A value must lie in the word's range ``word_range`` and, if given, in ``limit`` = (low,
    high, why) - the program's own range (``program_limits``). Outside: ``InputRangeError``
    naming the symbol, the first frame, its value and the range; NaN is never accepted. With
    ``saturate=True`` values are clipped to the range instead and ``saturated`` marks the
    frames that were (NaN is still an error). Rounding is to the nearest word step.
    ``values``: a 1-D array or list of numbers; ``limit``: None or (low, high, why)
    (``kss747.checks``).
    """
    v = variable(symbol)
    x = checks.reals(values, f"{symbol} values", 1)
    checks.flag(saturate, "saturate")
    if limit is not None:
        if not isinstance(limit, tuple) or len(limit) != 3:
            raise Kss747ArgumentTypeError(f"limit must be None or (low, high, why), not "
                                          f"{limit!r:.40}")
        limit = (checks.real(limit[0], "limit low"), checks.real(limit[1], "limit high"),
                 checks.text(limit[2], "limit why"))
    if v.kind != "fraction":
        raise UnknownVariableError(f"{symbol} is a {v.kind} word, not an SI value; use "
                                   "discrete_words")
    low, high = word_range(symbol)
    why = f"the word's scale {v.scale:g} {v.unit}"
    if limit is not None and (limit[0] > low or limit[1] < high):
        low, high, why = max(low, limit[0]), min(high, limit[1]), limit[2]
    bad_nan = ~np.isfinite(x)
    if bad_nan.any():
        k = int(np.argmax(bad_nan))
        raise InputRangeError(symbol, k, float(x[k]), low, high, v.unit, "not a finite number")
    outside = (x < low) | (x > high)
    if outside.any() and not saturate:
        k = int(np.argmax(outside))
        raise InputRangeError(symbol, k, float(x[k]), low, high, v.unit, why)
    clipped = np.clip(x, low, high)
    steps = np.clip(np.rint(clipped / v.lsb), -WORD_STEPS, WORD_STEPS - 1).astype(np.int64)
    return (steps & isa.WORD_MASK).astype(np.uint16), outside


def discrete_words(name: str, flags) -> tuple[str, np.ndarray]:
    """A discrete (``kss747.scenarios.DISCRETES``) per frame (``flags``: bools, or 0 and 1)
    -> (symbol, uint16 words)."""
    checks.text(name, "discrete")
    try:
        symbol, on, off = DISCRETE_WORDS[name]
    except KeyError:
        raise UnknownVariableError(f"no discrete {name!r}; known: "
                                   f"{', '.join(DISCRETE_WORDS)}") from None
    f = checks.flags(flags, f"{name} flags")
    return symbol, np.where(f, on, off).astype(np.uint16)


def program_limits(memory, symbols: Mapping[str, int]) -> dict[str, tuple[float, float, str]]:
    """The program's own input ranges, derived from the assembled image: the wind-to-body
    rescale ``MUL KSCALE,1`` / ``SALD n`` of LOOP1 wraps unless word * K * 2**n fits a signed
    32-bit product (K: the KXU1 / KYV1 / KZW1 word, n: the SALD count at LOOP1 + 2).
    Returns {input symbol: (low, high, why)} in SI."""
    mem = np.asarray(memory, dtype=np.uint16)
    label, offset = RESCALE_SHIFT_AT
    shift = isa.decode(int(mem[symbol_address(label, symbols) + offset]))
    if shift.mnemonic != "SALD":
        raise Kss747Error(f"{label}+{offset} holds {shift.mnemonic}, not the SALD of LOOP1")
    n = shift.d & isa.SHIFT_COUNT_MASK
    out = {}
    for symbol, constant in RESCALE:
        k = int(signed_words(mem[symbol_address(constant, symbols)]))
        if k <= 0:
            raise Kss747Error(f"{constant} = {k}: the rescale constants are positive")
        m = k << n                                     # -2^31 <= word * m <= 2^31 - 1
        w_high, w_low = (2**31 - 1) // m, -(2**31 // m)
        lsb = variable(symbol).lsb
        out[symbol] = (w_low * lsb, w_high * lsb,
                       f"MUL {constant} / SALD {n} of LOOP1 wraps beyond; Part 1 lines 42-46")
    return out


def describe_table() -> str:
    """The variable table as Markdown (docs/variables.md)."""
    rows = ["| symbol | role | unit | scale S | kind | description |",
            "|---|---|---|---|---|---|"]
    for v in _TABLE:
        desc = v.description + (f" **Note:** {v.note}." if v.note else "")
        scale = f"{v.scale:g}" if v.kind in ("fraction", "low") else "-"
        rows.append(f"| {v.symbol} | {v.role} | {v.unit} | {scale} | {v.kind} | {desc} |")
    return "\n".join(rows)

