"""The AS-PROGRAMMED model: MAINMN1 then MAINMN2 of Appendix B in float64, statement for statement.

Every value is a fraction in the program's own units (``word / 32768``; unbounded: nothing wraps
or saturates here), every constant is the assembled DEC word read from the linked image by symbol
(or, with ``constants="table2"``, the nominal Table 2 program value at the same word scale), and
the code follows the listing's order, its branches (freeze, on/off ground, the 21-frame hold,
return to ground, zero ground speed) and its scale quirks (``SROLLDD = MROLLDD + BROLLDD`` adds
4 rad/s^2 and 2 rad/s^2 words). Sine and cosine are exact. It reads the same input words as the
machine, so both take the same paths.

The arithmetic of one MUL: ``MUL y`` then ``SALD s`` then ``RCPY E,..`` leaves, as a fraction,
``x * y * 2**(s-1)`` floored to a word (``Quant.mul``); a double-length integration
(``MUL K`` / ``ADD ..L`` / ``RADDC E,A``) adds ``x * K / 2`` exactly to a 32-bit state whose high
word, read later, is its floor (``Quant.word``); ``MUL b`` / ``DIV c`` is ``a * b / c`` truncated
toward zero. The float model keeps every value exact; ``Quant`` names each place where the machine
drops bits, so that ``kss747.compare`` can derive the bound of every variable from them.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from kss747 import variables
from kss747.dec_constants import HOLD_WORD
from kss747.errors import Kss747Error
from kss747.frame import FRAME_S
from kss747.variables import INPUTS, WORD_STEPS, signed_words, variable

LSB = 1.0 / WORD_STEPS
"""One LSB of a B0 fraction word."""

INPUT_WORDS = INPUTS
"""The words the model reads: the harness's inputs (``kss747.variables.INPUTS``)."""
ANALOG_INPUTS = tuple(s for s in INPUT_WORDS if variable(s).kind == "fraction")
"""Input words the programs read as fractions (UWD..WBD are written by LOOP1 before any read)."""
DISCRETE_INPUTS = tuple(s for s in INPUT_WORDS if variable(s).kind != "fraction")
"""Words read as bit patterns: on-ground sign, ground speed zero, freeze bits 0880, bit 12."""

ACCUMULATORS = (
    ("MPITCHDM", "MPITCHDL"), ("MPITCHM", "MPITCHL"), ("MROLLDM", "MROLLDL"),
    ("MROLLM", "MROLLL"), ("MYAWDM", "MYAWDL"), ("MYAWM", "MYAWL"),
    ("BXDM", "BXDL"), ("BXM", "BXL"), ("BPITCHDM", "BPITCHDL"), ("BPITCHM", "BPITCHL"),
    ("BYDM", "BYDL"), ("BYM", "BYL"), ("BROLLDM", "BROLLDL"), ("BROLLM", "BROLLL"),
    ("BZDM", "BZDL"), ("BZM", "BZL"), ("MPITCHSM", "MPITCHSL"), ("MROLLSM", "MROLLSL"),
    ("MYAWSM", "MYAWSL"), ("MXDM", "MXDL"), ("MXM", "MXL"), ("MYDM", "MYDL"), ("MYM", "MYL"),
    ("MZDM", "MZDL"), ("MZM", "MZL"),
)
"""The double-length integrators: (M/S word, L/S word). The model keeps M/S + L/S / 65536."""
FULL = tuple(ms for ms, _ in ACCUMULATORS)
"""The double-length states, kept exact (M/S + L/S / 65536) in ``frame``'s state dict."""
HELD = ("BXDD", "BPITCHDD")
"""Words that keep last frame's value while the 21-frame hold skips the longitudinal filters."""
WORDS = FULL + HELD
"""Stored words read in a frame before that frame writes them: the M/S words (floored) of the
integrators and the held words. With FULL they are the state carried from frame to frame."""

OUTPUTS = ("MXC", "MYC", "MZC", "MYAWC", "MPITCHC", "MROLLC", "MZ")
"""The six commands (X-REF block 10C3-10C8) and the heave word MZ of the motion output block
(MOTION-4 = MZC + BUMPS; the other five words of the block are copies of the commands)."""

VARIABLES = (
    "UWD", "VWD", "WWD", "UBD", "VBDM", "WBD", "TIMER", "STOPFLAG", "LTCNDT",
    "MPITCHDD", "MPITCHDM", "MPITCHM", "MROLLDD", "MROLLDM", "MROLLM",
    "MYAWDD", "MYAWDM", "MYAWM", "MXDD", "MYDD", "UBCD", "VBCD", "WBCD",
    "BXDD", "BXDM", "BXM", "BPITCHDD", "BPITCHDM", "BPITCHM",
    "BYDD", "BYDM", "BYM", "BROLLDD", "BROLLDM", "BROLLM", "BZDD", "BZDM", "BZM",
    "SPITCHDD", "SROLLDD", "SPITCHDM", "SROLLDM", "CMROLLSM", "SMROLLSM", "MPITCHSD",
    "SPITCHSM", "CPITCHSM", "MROLLSD", "MYAWSD", "MPITCHMD", "MROLLMD", "MYAWMD",
    "MPITCHSM", "MROLLSM", "MYAWSM", "SMYAWSM", "CMYAWSM", "SXDD", "SYDD",
    "MXSDD", "MYSDD", "MZSDD", "MXMDD", "MXDM", "MXM", "MYMDD", "MYDM", "MYM",
    "MZMDD", "MZDM", "MZM",
) + OUTPUTS
"""Every word the two programs store, in fraction units (TIMER, STOPFLAG, LTCNDT as integers)."""
CONTROL = ("TIMER", "STOPFLAG", "LTCNDT")
"""Counters and flags: integers, not fractions."""


class ReferenceError(Kss747Error):
    """The as-programmed model cannot run: a missing input word, symbol or Table 2 value."""


# ------------------------------------------------------------------------------ arithmetic
@dataclass
class Node:
    """One place where the machine drops bits: ``kind`` floor (a MUL's high half, an M/S word,
    SARS), trunc (DIV) or looky (sine/cosine); ``ops`` names the operands that are not
    constants (inputs and computed words), ``coef`` the constant factor of ``ops[0] * ops[1]``."""

    name: str
    kind: str
    ops: tuple[str, ...] = ()
    coef: float = 1.0
    fn: str = ""                 # looky: "sin" or "cos"


class Quant:
    """Float arithmetic that names each quantisation point; optionally injects errors there.

    ``v`` holds every value of the current frame by name (inputs, constants, stored words and
    the nodes). With ``inject`` = {node: value}, each node's result gets that value added (the
    linearisation of ``kss747.compare``); ``trace`` collects per node its operand values at
    every frame that computed it (for the trajectory-dependent terms of the bounds).
    """

    def __init__(self, k: Mapping[str, float], inject: Mapping[str, object] | None = None,
                 record: bool = True):
        self.k = k
        self.record = record
        self.v: dict[str, object] = {}
        self.nodes: dict[str, Node] = {}
        self.inject = inject or {}
        self.active: set[str] = set()
        self.trace: dict[str, list] = {}

    def _node(self, name, kind, ops=(), coef=1.0, fn=""):
        if name not in self.nodes:
            self.nodes[name] = Node(name, kind, ops, coef, fn)
        self.active.add(name)

    def _get(self, name):
        return self.k[name] if name in self.k and name not in self.v else self.v[name]

    def _out(self, name, value, ops=()):
        if self.inject:
            value = value + self.inject.get(name, 0.0)
        v = self.v
        v[name] = value
        if ops and self.record:
            self.trace.setdefault(name, []).append([v[o] for o in ops])
        return value

    def _signals(self, *names):
        """The operands that are not constants (inputs and computed words)."""
        return tuple(n for n in names if n in self.v)

    def mul(self, name: str, a: str, b: str, s: int = 0):
        """``LDA a`` (or A), ``MUL b``, ``SALD s``, high half: a * b * 2**(s-1), floored."""
        nd = self.nodes.get(name)
        if nd is None:
            kc = 1.0
            for o in (a, b):
                if o in self.k and o not in self.v:
                    kc *= self.k[o]
            self._node(name, "floor", self._signals(a, b), 2.0 ** (s - 1) * kc)
            nd = self.nodes[name]
        self.active.add(name)
        return self._out(name, self._get(a) * self._get(b) * 2.0 ** (s - 1), nd.ops)

    def div(self, name: str, a: str, b: str, c: str):
        """``MUL b`` then ``DIV c`` of the 32-bit product: a * b / c, truncated toward zero."""
        ops = self._signals(a, b, c)
        self._node(name, "trunc", ops)
        return self._out(name, self._get(a) * self._get(b) / self._get(c), ops)

    def half(self, name: str, a: str):
        """``SARS 1``: a / 2, floored."""
        self._node(name, "floor")
        return self._out(name, self._get(a) * 0.5)

    def trig(self, name: str, fn: str, arg: str):
        """``B *LOOKYSIN`` / ``*LOOKYCOS`` (``fn`` "sin" / "cos") on A = angle / pi, exact here;
        the routine's error is the node's. ``arg`` names the node holding the argument."""
        self._node(name, "looky", (arg,), fn=fn)
        return self._out(name, TRIG[fn](np.pi * self._get(arg)), (arg,))

    def word(self, name: str, full):
        """The M/S word of a double-length state: its floor (the L/S word stays in the state)."""
        self._node(name, "floor")
        return self._out(name, full)

    def set(self, name: str, value):
        """``STA name`` of a value the machine computed exactly (adds, shifts left)."""
        self.v[name] = value
        return value


TRIG = {"sin": np.sin, "cos": np.cos}


# -------------------------------------------------------------------------------- the frame
def new_state(q: Quant) -> dict:
    """The image before frame 0: every state, word, TIMER, LTCNDT and STOPFLAG 0. Returns the
    state dict (exact double-length values, control words); the words go into ``q.v``."""
    s = {n: 0.0 for n in FULL}
    s.update(TIMER=0, LTCNDT=0, STOPFLAG=0)
    q.v.update({n: 0.0 for n in VARIABLES if n not in CONTROL})
    return s


def frame(q: Quant, s: dict, u: Mapping[str, object]) -> bool:
    """One frame: MAINMN1 then MAINMN2 on the state ``s`` and the words ``q.v`` (both updated
    in place) with input words ``u`` (fractions for ANALOG_INPUTS, integer words for
    DISCRETE_INPUTS). Returns False when the freeze bits made both programs exit at once."""
    v, k = q.v, q.k
    if int(u["ACTFLG04"]) & 0x0880:                     # P1 27-30, P2 25-30: freeze
        return False
    v.update((n, u[n]) for n in ANALOG_INPUTS)
    _mainmn1(q, s, u, v, k)
    _mainmn2(q, s, u, v)
    return True


def _integrate(q: Quant, s: dict, ms: str, rate: str, gain: str):
    """``MUL gain`` / ``ADD ..L`` / ``RADDC E,A`` (e.g. P1 185-191): ms += rate * gain / 2,
    exact in 32 bits; returns the new M/S word (what ``MUL`` of the next line reads)."""
    s[ms] = s[ms] + q.v[rate] * q.k[gain] * 0.5
    return q.word(ms, s[ms])


def _mainmn1(q, s, u, v, k):
    for src, dst, kk in (("MFXWB", "UWD", "KXU1"), ("MFYWB", "VWD", "KYV1"),
                         ("MFZWB", "WWD", "KZW1")):            # P1 41-47: LOOP1, SALD 3
        q.mul(dst, src, kk, 3)
    if signed_words(int(u["VBOG"])) < 0:                           # P1 51-60: on ground
        for src, dst in (("UWD", "UBD"), ("VWD", "VBDM"), ("WWD", "WBD")):
            q.set(dst, 0.0 * v[src] if int(u["VVXBP"]) == 0 else v[src])
    else:                                                    # P1 67-136: wind to body
        q.mul("UBD.1", "UWD", "VCSAB", 1)
        t = q.mul("UBD.2", "UBD.1", "VCSB", 1)
        q.mul("UBD.3", "VWD", "VCSAB", 1)
        q.mul("UBD.4", "UBD.3", "VSNB", 1)
        t = t - q.mul("UBD.5", "UBD.4", "KUBBD", 1)
        t = t - q.mul("UBD.6", "WWD", "VSNAB", 3)
        q.set("UBD", t)
        q.mul("VBDM.1", "UWD", "VSNB", 1)
        t = q.mul("VBDM.2", "VBDM.1", "KVBBD", 2)
        q.set("VBDM", t + q.mul("VBDM.3", "VWD", "VCSB", 1))
        q.mul("WBD.1", "UWD", "VSNAB", 1)
        q.mul("WBD.2", "WBD.1", "VCSB", 1)
        t = q.mul("WBD.3", "WBD.2", "KWBBD1", 0)
        q.mul("WBD.4", "VWD", "VSNAB", 1)
        q.mul("WBD.5", "WBD.4", "VSNB", 1)
        t = t - q.mul("WBD.6", "WBD.5", "KWBBD2", 0)
        q.set("WBD", t + q.mul("WBD.7", "WWD", "VCSAB", 1))
    _timer(s, u, k)                                          # P1 141-155
    v.update(TIMER=s["TIMER"], STOPFLAG=s["STOPFLAG"], LTCNDT=s["LTCNDT"])
    for dd, d, p, k1, k2, k3, k4, acc in (                   # P1 170-293: high-pass filters
            ("MPITCHDD", "MPITCHDM", "MPITCHM", "KP1", "KP2", "KP3", "KP4", "VPRD"),
            ("MROLLDD", "MROLLDM", "MROLLM", "KR1", "KR2", "KR3", "KR4", "VRRD"),
            ("MYAWDD", "MYAWDM", "MYAWM", "KJ1", "KJ2", "KJ3", "KJ4", "VHRD")):
        t = q.mul(dd + ".1", d, k1) + q.mul(dd + ".2", p, k2)
        q.set(dd, v[acc] - t)
        _integrate(q, s, d, dd, k3)
        _integrate(q, s, p, d, k4)
    q.mul("MXDD", "MPITCHM", "KX1")                          # P1 300-303
    q.mul("MYDD", "MROLLM", "KY1")                           # P1 307-310
    t = q.mul("UBCD.1", "VPR", "VPR", 1) + q.mul("UBCD.2", "VHR", "VHR", 1)
    q.set("UBCD.3", t)
    q.set("UBCD", v["UBD"] - q.mul("UBCD.4", "UBCD.3", "KUBC", 3))      # P1 425-438
    q.set("VBCD.2", q.mul("VBCD.1", "VRR", "VPR", 1) + v["VHRD"])
    q.set("VBCD", q.mul("VBCD.3", "VBCD.2", "KVBC", 4) + v["VBDM"])     # P1 442-451
    q.set("WBCD.2", q.mul("WBCD.1", "VRR", "VHR", 1) - v["VPRD"])
    q.set("WBCD", q.mul("WBCD.3", "WBCD.2", "KWBC", 2) + v["WBD"])      # P1 455-464
    if s["STOPFLAG"] >= 0:                                   # P1 479-564 (BAN G03 skips)
        t = v["BXDM"] + v["BXDM"] + v["BPITCHM"] + q.mul("BXDD.1", "BXM", "KX11", 3)
        q.set("BXDD", v["UBCD"] - t)
        _integrate(q, s, "BXDM", "BXDD", "KX12")
        _integrate(q, s, "BXM", "BXDM", "KX13")
        t = q.mul("BPITCHDD.1", "BPITCHDM", "KP15", 1)
        el = q.mul("BPITCHDD.2", "UBCD", "KP13") + q.mul("BPITCHDD.3", "VSNPB", "KP14")
        el = el - q.mul("BPITCHDD.4", "BPITCHM", "KP16")
        q.set("BPITCHDD", el - t)
        _integrate(q, s, "BPITCHDM", "BPITCHDD", "KP17")
        _integrate(q, s, "BPITCHM", "BPITCHDM", "KP18")
    q.mul("BYDD.1", "VSNRB", "VCSPB", 1)                     # P1 580-601 (reconstructed page)
    t = q.mul("BYDD.2", "BYDD.1", "KR28", 2)
    t = t - q.mul("BYDD.3", "BROLLM", "KR12", 1)
    t = t + q.mul("BYDD.4", "BYDM", "KY10", 2) + q.mul("BYDD.5", "BYM", "KY11", 2)
    q.set("BYDD", v["VBCD"] - t)
    _integrate(q, s, "BYDM", "BYDD", "KY12")                 # P1 608-624
    _integrate(q, s, "BYM", "BYDM", "KY13")
    t = q.mul("BROLLDD.1", "VBCD", "KR13")                   # P1 638-654
    q.mul("BROLLDD.2", "VSNRB", "KR14")
    t = t + q.mul("BROLLDD.3", "BROLLDD.2", "VCSPB", 1)
    t = t + q.mul("BROLLDD.4", "BROLLDM", "KR15") + q.mul("BROLLDD.5", "BROLLM", "KR16")
    q.set("BROLLDD", -t)
    _integrate(q, s, "BROLLDM", "BROLLDD", "KR17")           # P1 661-677
    _integrate(q, s, "BROLLM", "BROLLDM", "KR18")
    t = q.mul("BZDD.1", "BZM", "KZ2", 3) + q.half("BZDD.2", "BZDM")    # P1 689-698
    q.set("BZDD", v["WBCD"] - t)
    _integrate(q, s, "BZDM", "BZDD", "KZ3")                  # P1 704-720
    _integrate(q, s, "BZM", "BZDM", "KZ4")


def _timer(s, u, k):
    """P1 141-155: a change of the VBOG word starts a hold of 1 + 20 frames (STOPFLAG = -1)."""
    if s["TIMER"] != 0:
        s["TIMER"] += 1                                      # IM TIMER
        return
    vbog = int(signed_words(int(u["VBOG"])))
    if vbog == s["LTCNDT"]:                                  # CP LTCNDT: C = equal
        s["STOPFLAG"] = 0
    else:
        s["TIMER"] = int(k[HOLD_WORD])
        s["STOPFLAG"] = -1
    s["LTCNDT"] = vbog


def _mainmn2(q, s, u, v):
    q.set("SPITCHDD", v["MPITCHDD"] + v["MPITCHDD"] + v["BPITCHDD"])  # P2 40-43 (SALS 1)
    q.set("SROLLDD", v["MROLLDD"] + v["BROLLDD"])                      # P2 47-49: 4 + 2
    q.set("SPITCHDM", v["MPITCHDM"] + v["BPITCHDM"])                   # P2 55-57
    q.set("SROLLDM", v["MROLLDM"] + v["BROLLDM"])                      # P2 61-63: 2 + 1
    q.mul("ARG.ROLL", "MROLLSM", "KR24")                               # P2 70-89
    q.trig("CMROLLSM", "cos", "ARG.ROLL")
    t = q.mul("MPITCHSD.1", "CMROLLSM", "SPITCHDM", 1)
    q.trig("SMROLLSM", "sin", "ARG.ROLL")
    q.set("MPITCHSD", t - q.mul("MPITCHSD.2", "SMROLLSM", "MYAWDM", 1))
    q.mul("ARG.PITCH", "MPITCHSM", "KP25")                             # P2 96-123
    q.trig("SPITCHSM", "sin", "ARG.PITCH")
    q.trig("CPITCHSM", "cos", "ARG.PITCH")
    q.mul("MROLLSD.1", "SPITCHDM", "SMROLLSM", 1)
    t = q.div("MROLLSD.2", "MROLLSD.1", "SPITCHSM", "CPITCHSM")
    q.mul("MROLLSD.3", "MYAWDM", "CMROLLSM", 1)
    t = q.div("MROLLSD.4", "MROLLSD.3", "SPITCHSM", "CPITCHSM") + t
    q.set("MROLLSD", t + v["SROLLDM"])
    t = q.div("MYAWSD.1", "SPITCHDM", "SMROLLSM", "CPITCHSM")          # P2 131-139
    q.set("MYAWSD", q.div("MYAWSD.2", "MYAWDM", "CMROLLSM", "CPITCHSM") + t)
    if int(u["DISOP075"]) & 0x0008 == 0:                               # P2 144-156
        for n in ("MPITCHMD", "MROLLMD", "MYAWMD", "MPITCHSD", "MROLLSD", "MYAWSD"):
            q.set(n, 0.0 * v[n])
        for n in ("MPITCHSM", "MROLLSM", "MYAWSM"):
            s[n] = 0.0 * s[n]
            v[n] = s[n]
    for md, sd, sm, kw, ki, kl, kd, dd, c in (                         # P2 222-328
            ("MPITCHMD", "MPITCHSD", "MPITCHSM", "KP24", "KP18", "KP19", "KP20", "SPITCHDD",
             "MPITCHC"),
            ("MROLLMD", "MROLLSD", "MROLLSM", "KR23", "KR18", "KR19", "KR20", "SROLLDD",
             "MROLLC"),
            ("MYAWMD", "MYAWSD", "MYAWSM", "KJ11", "KJ4", "KJ5", "KJ6", "MYAWDD", "MYAWC")):
        q.set(md, v[sd] - q.mul(md + ".1", sm, kw))
        _integrate(q, s, sm, md, ki)
        t = q.mul(c + ".1", md, kl) + q.mul(c + ".2", dd, kd)
        q.set(c, v[sm] + t)
    q.mul("ARG.YAW", "MYAWSM", "KJ9")                                  # P2 335-347
    q.trig("SMYAWSM", "sin", "ARG.YAW")
    q.trig("CMYAWSM", "cos", "ARG.YAW")
    q.set("SXDD", v["BXDD"] + v["MXDD"])                               # P2 351-357
    q.set("SYDD", v["BYDD"] + v["MYDD"])
    q.mul("MXSDD.1", "CMYAWSM", "SPITCHSM", 1)                         # P2 367-393
    t = q.mul("MXSDD.2", "MXSDD.1", "SMROLLSM", 1)
    q.set("MXSDD.4", t - q.mul("MXSDD.3", "CMROLLSM", "SMYAWSM", 1))
    q.mul("MXSDD.5", "MXSDD.4", "SYDD", 1)
    t = q.mul("MXSDD.6", "MXSDD.5", "KY16", 1)
    q.mul("MXSDD.7", "CMYAWSM", "CPITCHSM", 1)
    q.set("MXSDD", t + q.mul("MXSDD.8", "MXSDD.7", "SXDD", 1))
    t = q.mul("MYSDD.1", "CMROLLSM", "CMYAWSM", 1)                     # P2 401-427
    q.mul("MYSDD.2", "SMROLLSM", "SPITCHSM", 1)
    q.set("MYSDD.4", t + q.mul("MYSDD.3", "MYSDD.2", "SMYAWSM", 1))
    t = q.mul("MYSDD.5", "MYSDD.4", "SYDD", 1)
    q.mul("MYSDD.6", "SXDD", "KX16", 2)
    q.mul("MYSDD.7", "MYSDD.6", "CPITCHSM", 1)
    q.set("MYSDD", t + q.mul("MYSDD.8", "MYSDD.7", "SMYAWSM", 1))
    q.mul("MZSDD.1", "SPITCHSM", "SXDD", 1)                            # P2 436-459
    t = q.mul("MZSDD.2", "MZSDD.1", "KX17")
    q.mul("MZSDD.3", "CPITCHSM", "SMROLLSM", 1)
    q.mul("MZSDD.4", "MZSDD.3", "SYDD", 1)
    t = t + q.mul("MZSDD.5", "MZSDD.4", "KY17")
    q.mul("MZSDD.6", "CPITCHSM", "CMROLLSM", 1)
    q.set("MZSDD", t + q.mul("MZSDD.7", "MZSDD.6", "BZDD", 1))
    for mdd, d, p, sdd, k1, s1, k2, kv, kp, kb, ka, c in (            # P2 469-626
            ("MXMDD", "MXDM", "MXM", "MXSDD", "KX18", 1, "KX19", "KX12", "KX13", "KX14",
             "KX15", "MXC"),
            ("MYMDD", "MYDM", "MYM", "MYSDD", "KY18", 1, "KY19", "KY12", "KY13", "KY14",
             "KY15", "MYC"),
            ("MZMDD", "MZDM", "MZM", "MZSDD", "KZ8", 0, "KZ9", "KZ3", "KZ4", "KZ5", "KZ6",
             "MZC")):
        t = q.mul(mdd + ".1", d, k1, s1) + q.mul(mdd + ".2", p, k2)
        q.set(mdd, v[sdd] - t)
        _integrate(q, s, d, mdd, kv)
        _integrate(q, s, p, d, kp)
        t = q.mul(c + ".1", d, kb) + q.mul(c + ".2", mdd, ka)
        q.set(c, v[p] + t)
    q.set("MZ", v["MZC"] + v["BUMPS"])                                 # P2 631-647


# --------------------------------------------------------------------------------- the run
@dataclass
class ModelRun:
    """An as-programmed run: ``values[name]`` per frame in fraction units (``word / 32768``;
    TIMER, STOPFLAG, LTCNDT as integers), the quantisation nodes, which of them the run passed,
    and per node the operand values of every frame that computed it (``trace``)."""

    t: np.ndarray
    values: dict[str, np.ndarray]
    nodes: dict[str, Node]
    active: set[str]
    trace: dict[str, np.ndarray] = field(repr=False, default_factory=dict)
    frozen: np.ndarray | None = None

    def lsb(self, name: str) -> np.ndarray:
        """``values[name]`` in LSB of its word (= word equivalents)."""
        return self.values[name] / LSB

    def si(self, name: str) -> np.ndarray:
        """A variable in SI (``kss747.variables``: fraction x S; counts and flags as they are;
        an L/S word the low 16 bits of its pair's exact 32-bit value, ``L / 2**31 x S``)."""
        v = variables.VARIABLES[name]
        if v.kind == "low":
            return np.mod(self.values[v.pair] * 2.0**31, 65536.0) * v.lsb
        return self.values[name] * (v.lsb if name in CONTROL else v.scale)


def input_fractions(words: Mapping[str, np.ndarray]) -> tuple[dict, int]:
    """The input words of a run (uint16 per frame) as the model reads them, and the frame count."""
    missing = [n for n in INPUT_WORDS if n not in words]
    if missing:
        raise ReferenceError(f"input words missing: {', '.join(missing)}")
    lengths = {len(np.asarray(words[n])) for n in INPUT_WORDS}
    if len(lengths) != 1:
        raise ReferenceError(f"input words of different lengths {sorted(lengths)}")
    cols = {n: signed_words(words[n]).astype(float) * LSB for n in ANALOG_INPUTS}
    cols.update({n: np.asarray(words[n], dtype=np.int64) & 0xFFFF for n in DISCRETE_INPUTS})
    return cols, lengths.pop()


def run_as_programmed(words: Mapping[str, np.ndarray], constants: Mapping[str, float]) -> ModelRun:
    """Fly the as-programmed model on input words (symbol -> uint16 per frame) with
    ``program_constants`` or ``table2_constants``; every variable recorded at each frame end."""
    cols, frames = input_fractions(words)
    q = Quant(constants)
    s = new_state(q)
    out = {n: np.zeros(frames) for n in VARIABLES}
    frozen = np.zeros(frames, dtype=bool)
    for i in range(frames):
        u = {n: (float(c[i]) if n in ANALOG_INPUTS else int(c[i])) for n, c in cols.items()}
        frozen[i] = not frame(q, s, u)
        for n in VARIABLES:
            out[n][i] = s[n] if n in CONTROL else q.v[n]
    trace = {n: np.asarray(tr, dtype=float) for n, tr in q.trace.items()}
    return ModelRun(np.arange(frames) * FRAME_S, out, q.nodes, q.active, trace, frozen)
