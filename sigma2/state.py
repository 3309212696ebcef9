"""The layout of the machine state every interpreter shares (a leaf: imports nothing of sigma2).

- ``Counter``: the indices of a counts vector (int64[N_COUNTERS]): instructions, memory cycles,
  MULs, DIVs, shift positions - the inputs of the timing model (docs/isa.md#cycles); ``Counts``
  reads one;
- ``Flag``: the indices of the indicator vector (int64[N_FLAGS]): OV, C (docs/isa.md#indicators);
- ``StopReason``: why a run returned; ``MAX_BUDGET``: the largest instruction budget;
- ``Snapshot``: a frozen copy of memory, registers, indicators and counters;
- ``MachineState``: what the interpreters need of a machine (``machine.Machine`` has it).
"""
from __future__ import annotations

import enum
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Callable, Protocol, runtime_checkable

import numpy as np

from sigma2.errors import ArgumentError, ArgumentTypeError
from sigma2.intrule import integer, show


class Counter(enum.IntEnum):
    """Index of each counter in ``Machine.counts`` (and in each row of a profile)."""

    INSTRUCTIONS = 0
    CYCLES = 1        # memory cycles (docs/isa.md#cycles)
    MUL = 2
    DIV = 3
    SHIFT = 4         # shift positions


N_COUNTERS = len(Counter)


class Flag(enum.IntEnum):
    """Index of each indicator in ``Machine.flags``."""

    OV = 0
    C = 1


N_FLAGS = len(Flag)

MAX_BUDGET = 2**63 - 1
"""The largest instruction budget (the counters are int64)."""


class StopReason(enum.Enum):
    """Why ``Machine.run`` returned (a machine fault raises instead)."""

    BREAKPOINT = "breakpoint"
    BUDGET = "budget"


@dataclass(frozen=True)
class Counts:
    """One counts vector by name: instructions, memory cycles, MULs, DIVs, shift positions."""

    instructions: int
    cycles: int
    muls: int
    divs: int
    shifts: int

    @classmethod
    def from_array(cls, counts) -> Counts:
        """From N_COUNTERS ints 0..MAX_BUDGET in ``Counter`` order (a list, tuple or 1-D
        array); ``ArgumentTypeError`` / ``ArgumentError`` otherwise (``sigma2.intrule``)."""
        if isinstance(counts, (str, bytes)) or not isinstance(counts, (Sequence, np.ndarray)):
            raise ArgumentTypeError(f"a counts vector must be a list or array of {N_COUNTERS} "
                                    f"ints, not {show(counts)}")
        if isinstance(counts, np.ndarray) and counts.ndim != 1:
            raise ArgumentError(f"a counts vector is 1-D, not of shape {counts.shape}")
        if len(counts) != N_COUNTERS:
            raise ArgumentError(f"a counts vector has {N_COUNTERS} entries, not {len(counts)}")
        return cls(*(integer(counts[c], f"counts {c.name}", 0, MAX_BUDGET) for c in Counter))


@dataclass(frozen=True, eq=False)
class Snapshot:
    """A copy of a machine's whole state (``Machine.snapshot`` / ``Machine.restore``)."""

    mem: np.ndarray
    regs: np.ndarray
    flags: np.ndarray
    counts: np.ndarray

    def __eq__(self, other) -> bool:
        if not isinstance(other, Snapshot):
            return NotImplemented
        return all(np.array_equal(getattr(self, name), getattr(other, name))
                   for name in ("mem", "regs", "flags", "counts"))

    __hash__ = None


@runtime_checkable
class MachineState(Protocol):
    """The machine as the interpreters see it (``machine.Machine``; see its docstring).
    ``isinstance(m, MachineState)`` checks that ``m`` has every member below."""

    mem: np.ndarray
    regs: np.ndarray
    flags: np.ndarray
    counts: np.ndarray
    profile: np.ndarray | None
    events: np.ndarray | None
    direct_handlers: dict[tuple[int, int], Callable]
    memory_words: int
    translate_after: int
    p: int
    ov: int
    c: int
