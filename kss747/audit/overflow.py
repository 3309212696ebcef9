"""Overflow and carry events per instruction address, each classified by one rule.

A profiled flight counts, per address, the instructions whose own result set OV and the shifts
that lost significant bits (``sigma2.semantics.EVENTS``: every engine that counts, counts by
that one statement). Each address that set OV at least once is one ``Overflow``, at its listing
line (``lines.program_lines``) and of one ``kind`` (``event_kind``):

- ``compare``: a CP. Its OV is the comparison result A < EW, not an overflow;
- ``low-word``: an ADD, SUB or COPY add on the low word of a double-precision (32-bit) sum
  or difference whose carry (borrow) goes on: the first later instruction of the straight-line
  code that touches C is an add with carry (RADDC, RADDC *: a COPY with +C), which adds C into
  the high word. The low word is unsigned, so its signed OV is a by-product, not an overflow of
  a value (MAINMN1/2's ``MUL K ; ADD low ; STA low ; RD X'C0' ; LDA high ; RADDC E,A ; STA
  high``);
- ``value``: anything else (an add or SUB whose carry does not go on, IM, an arithmetic left
  shift, a failed DIV): a value did not fit its word. Any of these is the audit's headline.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sigma2 import isa, semantics
from sigma2.disasm import disassemble

KINDS = ("value", "low-word", "compare")
"""The kinds, headline first."""
CARRY_REACH = 8
"""Instructions after an add that ``event_kind`` follows to the one that takes its carry."""
OVERFLOW, SHIFT_LOSS = (semantics.EVENTS.index(n) for n in ("overflow", "shift_loss"))
"""Columns of ``Machine.events``."""


def _touches_carry(word: int) -> str:
    """What ``word`` does to C: "takes" (an add with carry), "sets" (replaces C or tests it),
    "stops" (the straight-line code ends: a jump, a branch, a direct-control word other than
    RD X'C0') or "" (leaves C alone)."""
    dec = isa.decode(word)
    if dec.kind == isa.KIND_COPY:
        if (word >> 10) & 3 != isa.COPY_ADD:
            return ""
        return "takes" if word & isa.COPY_PLUS_C else "sets"
    if dec.op in (isa.OP_ADD, isa.OP_SUB, isa.OP_IM, isa.OP_CP):
        return "sets"
    if dec.kind in (isa.KIND_JUMP, isa.KIND_BRANCH):
        return "stops"
    if dec.kind == isa.KIND_DIRECT and not (dec.op == isa.OP_RD
                                            and dec.d == isa.DIRECT_RESET_OV):
        return "stops"
    return ""


def carry_taken_at(memory: np.ndarray, address: int) -> int | None:
    """The address of the add with carry that takes the carry of the add (or SUB) at ``address``
    (within ``CARRY_REACH`` words of straight-line code), or None."""
    for k in range(1, CARRY_REACH + 1):
        at = (address + k) & isa.WORD_MASK
        if at >= len(memory):
            return None
        what = _touches_carry(int(memory[at]))
        if what == "takes":
            return at
        if what:
            return None
    return None


def event_kind(memory: np.ndarray, address: int) -> str:
    """The kind (``KINDS``, the module docstring's rule) of an OV set by the word at
    ``address`` of ``memory`` (the image the flight ran)."""
    word = int(memory[address])
    dec = isa.decode(word)
    if dec.op == isa.OP_CP:
        return "compare"
    adds = dec.op in (isa.OP_ADD, isa.OP_SUB) or (dec.kind == isa.KIND_COPY
                                                  and (word >> 10) & 3 == isa.COPY_ADD)
    if adds and carry_taken_at(memory, address) is not None:
        return "low-word"
    return "value"


@dataclass(frozen=True)
class Overflow:
    """One address that set OV: ``count`` times over the flight, ``shift_losses`` of them shifts
    that lost significant bits, of ``kind``; its word disassembled and its listing line (None
    outside the programs' listings)."""

    address: int
    count: int
    shift_losses: int
    kind: str
    instruction: str
    line: object | None      # lines.ListingLine
    carry_into: int | None = None

    def as_json(self) -> dict:
        line = self.line
        return {"address": f"{self.address:04X}", "program": line.program if line else None,
                "line": line.line if line else None, "source": line.text.strip() if line
                else self.instruction, "count": self.count, "kind": self.kind,
                "shift_losses": self.shift_losses, "instruction": self.instruction,
                "file": line.file if line else None,
                "file_line": line.file_line if line else None,
                "carry_into": None if self.carry_into is None else f"{self.carry_into:04X}"}


def overflows(events: np.ndarray, memory: np.ndarray, lines) -> list[Overflow]:
    """Every address of a profile's ``events`` (``Machine.events``) that set OV, value
    overflows first, then by count; ``memory``: the image flown, ``lines``: address ->
    ``ListingLine``."""
    found = []
    for address in np.flatnonzero(events[:, OVERFLOW]):
        address = int(address)
        kind = event_kind(memory, address)
        into = carry_taken_at(memory, address) if kind == "low-word" else None
        found.append(Overflow(address, int(events[address, OVERFLOW]),
                              int(events[address, SHIFT_LOSS]), kind,
                              disassemble(int(memory[address])), lines.get(address), into))
    return sorted(found, key=lambda o: (KINDS.index(o.kind), -o.count, o.address))


def totals(found: list[Overflow]) -> dict[str, int]:
    """Events by kind (every kind, 0 included), and ``addresses``: how many set OV."""
    out = {kind: sum(o.count for o in found if o.kind == kind) for kind in KINDS}
    return out | {"addresses": len(found), "value_addresses":
                  sum(1 for o in found if o.kind == "value")}
