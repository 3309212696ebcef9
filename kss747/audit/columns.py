"""The audit's columns of a sweep row (``kss747.sweep``): the worst headroom and the value
overflows of one profiled flight, so that a sweep over a Table 2 constant shows where the
program starts to overflow.

- ``worst_headroom``: the largest |word| / 32768 of any scaled word (``headroom.tightest``: the
  sines and cosines aside), ``worst_headroom_symbol`` its variable;
- ``value_overflows``: the OV events of kind ``value`` (``overflow.event_kind``), all addresses;
- ``first_value_overflow``: the address of the most frequent one and its listing line
  (``ADDR PROGRAM line N``), or "".
"""
from __future__ import annotations

from typing import Any

from kss747 import compare
from kss747.audit import headroom as hr
from kss747.audit import lines as ln
from kss747.audit import overflow as ov

NAMES = ("worst_headroom", "worst_headroom_symbol", "value_overflows", "first_value_overflow")
TEXT = frozenset({"worst_headroom_symbol", "first_value_overflow"})
INT = frozenset({"value_overflows"})


def flight_values(flight, image) -> dict[str, Any]:
    """The columns of a flight flown with ``profile=True`` on ``image``."""
    rooms = hr.headroom({**compare.words_by_symbol(flight.input_words[1]), **flight.words})
    worst = hr.tightest(rooms)
    found = [o for o in ov.overflows(flight.events, image.memory, ln.program_lines(image))
             if o.kind == "value"]
    first = ""
    if found:
        o = found[0]
        first = f"{o.address:04X}" + (f" {o.line.program} line {o.line.line}" if o.line else "")
    return {"worst_headroom": worst.max_fraction if worst else None,
            "worst_headroom_symbol": worst.symbol if worst else "",
            "value_overflows": sum(o.count for o in found), "first_value_overflow": first}
