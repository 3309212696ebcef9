"""Quantisation error per variable: the emulator minus the as-programmed float model.

The as-programmed model (``kss747.reference``: the program's own arithmetic in floating point,
no word lengths) is flown on the flight's input words (``compare.compare_words``); the error
of each variable is emulator - model in LSB of its word (a low word: of its pair, in LSB of the
high word, as ``kss747 compare`` gives it) and in SI. Its growth over the flight is named by one
rule (``error_kind``), on the first and last quarter of the flight (``head``, ``tail``):

- ``rounding``: |error| stays under 1 LSB: no more than the word's own step;
- ``deadband``: in the tail the word does not move while it stays at least 1 LSB from the
  model: the increment that would move it falls under one LSB (a washout or integration term
  truncated to 0);
- ``limit cycle``: in the tail the model is settled (it moves less than 1 LSB) while the word
  keeps moving, by at least 1 LSB and turning back at least twice;
- ``drift``: the error grows: its mean |error| in the tail is at least 1 LSB and twice that in
  the head;
- ``bounded``: none of these: truncation noise that neither sticks nor grows.

A flight shorter than ``2 * MIN_FRAMES`` frames is only ``rounding`` or ``bounded``. The listing
lines a variable's error is attributed to (``attribution``) are its store (an STA of its
symbol) and the truncating instructions of the chain that computes it (``TRUNCATING``: a MUL
whose low half is dropped, a right shift, a DIV) between the previous store and that one (the
store of a pair's low word does not end the chain: the high word shares its MUL).
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from kss747 import compare
from kss747 import reference as ref
from kss747 import variables as V

KINDS = ("rounding", "bounded", "drift", "deadband", "limit cycle")
MIN_FRAMES = 20
"""Frames a quarter of the flight needs for ``deadband``, ``limit cycle`` and ``drift``."""
TRUNCATING = ("MUL", "DIV", "SARS", "SARD")
"""The instructions whose result drops low-order bits."""


@dataclass(frozen=True)
class Quantisation:
    """One variable's error: ``max_lsb``, ``rms_lsb`` (LSB of its word), ``max_si`` (``unit``),
    ``frame`` of the largest, ``kind`` (``KINDS``), and the listing lines it is attributed to
    (``lines.ListingLine``)."""

    symbol: str
    max_lsb: float
    rms_lsb: float
    max_si: float
    unit: str
    frame: int
    kind: str
    lines: tuple = ()

    def as_json(self) -> dict:
        return {"max_lsb": self.max_lsb, "rms_lsb": self.rms_lsb, "max_si": self.max_si,
                "unit": self.unit, "frame": self.frame, "kind": self.kind,
                "lines": [{"program": ln.program, "line": ln.line, "source": ln.text.strip()}
                          for ln in self.lines]}


def _turns(x: np.ndarray) -> int:
    """How often ``x`` turns back (a rise followed by a fall or the reverse), flat steps
    skipped."""
    steps = np.sign(np.diff(x))
    steps = steps[steps != 0]
    return int(np.sum(steps[1:] != steps[:-1]))


def error_kind(error: np.ndarray, word: np.ndarray, model: np.ndarray) -> str:
    """The kind of an error series (the module docstring's rule): ``error`` = ``word`` -
    ``model``, all in LSB per frame."""
    a = np.abs(error)
    if not len(a) or a.max() < 1.0:
        return "rounding"
    quarter = len(a) // 4
    if quarter < MIN_FRAMES:
        return "bounded"
    head, tail = slice(0, quarter), slice(len(a) - quarter, len(a))
    if np.ptp(word[tail]) == 0 and a[tail].min() >= 1.0:
        return "deadband"
    if np.ptp(model[tail]) < 1.0 and np.ptp(word[tail]) >= 1.0 and _turns(word[tail]) >= 2:
        return "limit cycle"
    if a[tail].mean() >= max(1.0, 2.0 * a[head].mean()):
        return "drift"
    return "bounded"


def attribution(lines: Mapping[int, object]) -> dict[str, tuple]:
    """symbol -> the listing lines its error is attributed to (module docstring), for every
    symbol some STA stores by name; ``lines``: address -> ``lines.ListingLine``."""
    out: dict[str, list] = {}
    chain: list = []
    for address in sorted(lines):
        line = lines[address]
        if chain and chain[-1].program != line.program:
            chain = []
        symbol = line.operand.split(",")[0] if line.mnemonic == "STA" else ""
        if symbol in V.VARIABLES:
            out.setdefault(symbol, []).extend(
                [ln for ln in chain if ln.mnemonic in TRUNCATING] + [line])
        if line.mnemonic != "STA" or (symbol in V.VARIABLES
                                      and V.VARIABLES[symbol].kind == "low"):
            chain.append(line)               # a low word's chain goes on to its pair's store
        else:
            chain = []
    return {s: tuple(dict.fromkeys(found)) for s, found in out.items()}


def _series(c, symbol: str) -> tuple[np.ndarray, np.ndarray]:
    """(word, model) of ``symbol`` in a comparison, in LSB per frame (a low word: its pair in
    LSB of the high word)."""
    v = V.variable(symbol)
    if v.kind == "low":
        return c.emulator[v.pair] + c.emulator[symbol] / 65536.0, c.programmed.lsb(v.pair)
    if symbol in ref.CONTROL:
        return c.emulator[symbol].astype(float), c.programmed.values[symbol]
    return c.emulator[symbol].astype(float), c.programmed.lsb(symbol)


def by_variable(name: str, input_words: Mapping[str, np.ndarray],
                 recorded: Mapping[str, np.ndarray], image, lines) -> dict[str, Quantisation]:
    """Every variable of the as-programmed model: its ``Quantisation`` on a flight's input
    words and recorded words (symbol -> uint16 per frame), largest error first."""
    c = compare.compare_words(name, input_words, image,
                              emulator=compare.emulator_words(recorded))
    attributed = attribution(lines)
    out = []
    for symbol, row in c.rows.items():
        word, model = _series(c, symbol)
        error = word - model
        k = int(np.argmax(np.abs(error))) if len(error) else 0
        out.append(Quantisation(symbol, row.max_lsb, row.rms_lsb, row.max_si, row.unit, k,
                                error_kind(error, word, model), attributed.get(symbol, ())))
    out.sort(key=lambda q: (-q.max_lsb, q.symbol))
    return {q.symbol: q for q in out}
