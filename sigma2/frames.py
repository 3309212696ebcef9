"""The frame runner: a whole flight of frames on one machine in one call.

A frame: write the frame's input words to the input addresses, P := start, run until P reaches
``end`` (checked before each instruction but the frame's first), read the record addresses.
Everything else (the other registers, indicators, memory) carries over from frame to frame.
Each instruction's counts (``state.Counter``) are also accounted to its frame and to the address
range its address lies in, so that one run times every program of an image separately.

``fast=True`` runs the whole flight in compiled code, no Python per frame, driven by
``tiers.drive`` exactly as ``Machine.run`` is: in the compiled interpreter (``fast.py``) and,
once the machine has run ``machine.translate_after`` instructions, translated into native code
(``translate.py``). Either returns only every ``fast.SLICE`` instructions (so that Ctrl-C is
seen, ``interrupts``) and for the instructions it does not execute (direct-control handlers,
faults), which ``cpu.step`` runs inside the same frame. ``fast=False`` is a plain loop over
``cpu.step``.
Both leave the machine exactly as running the frames one by one with ``Machine.run`` would.
A KeyboardInterrupt stops either at an instruction boundary (the partial results are lost).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np

from sigma2 import checks, cpu, interrupts, isa, job
from sigma2.errors import ArgumentError, ArgumentTypeError, MachineFault, Sigma2Error
from sigma2.state import MAX_BUDGET, N_COUNTERS, MachineState

OTHER = "other"
"""The name of the last range slot: every address outside the given ranges."""


class FrameBudgetExceeded(Sigma2Error):
    """A frame ran its whole instruction budget without reaching the end address."""

    def __init__(self, frame: int, executed: int, p: int):
        self.frame, self.executed, self.p = frame, executed, p
        super().__init__(f"frame {frame} ran {executed} instructions without reaching the end "
                         f"address (P={p:04X})")


@dataclass(frozen=True, eq=False)
class FrameRun:
    """What ``run_frames`` returns.

    ``recorded``: uint16[frames, r], memory at the record addresses at each frame's end;
    ``counts``: int64[frames, len(range_names), N_COUNTERS], per frame and range the counts of
    the instructions executed at its addresses (``state.Counter`` columns);
    ``range_names``: the ranges in the order given, then ``"other"``."""

    recorded: np.ndarray
    counts: np.ndarray
    range_names: tuple[str, ...]
    frames: int

    def range_counts(self, name: str) -> np.ndarray:
        """int64[frames, N_COUNTERS]: the counts of one range (or ``"other"``) per frame."""
        return self.counts[:, self.range_names.index(name)]


def run_frames(machine: MachineState, start: int, end: int, input_addresses, input_words,
               record_addresses, ranges: Mapping[str, tuple[int, int]] | None = None,
               budget_per_frame: int = 1_000_000, fast: bool = True) -> FrameRun:
    """Run ``len(input_words)`` frames (see the module docstring).

    ``input_addresses`` int[n] (distinct) and ``input_words`` uint16[F, n]: row k is written
    before frame k; ``record_addresses`` int[r]; ``ranges``: None or {name: (first, last)}
    inclusive, disjoint address ranges. A frame that runs ``budget_per_frame`` instructions
    without reaching ``end`` raises ``FrameBudgetExceeded``; a ``MachineFault`` names its frame.
    Bad arguments raise ``ArgumentError`` / ``ArgumentTypeError`` before anything runs."""
    checks.instance(machine, MachineState, "machine")
    size = machine.memory_words
    start = checks.address(start, "start")
    end = checks.address(end, "end")
    inputs = _addresses(input_addresses, "input_addresses", size)
    if len(np.unique(inputs)) != len(inputs):
        raise ArgumentError("input_addresses holds an address twice")
    words = _words(input_words, len(inputs))
    records = _addresses(record_addresses, "record_addresses", size)
    names, slot_of = _slots(ranges, size)
    budget_per_frame = checks.integer(budget_per_frame, "budget_per_frame", 1, MAX_BUDGET)
    fast = checks.flag(fast, "fast")
    frames = len(words)
    recorded = np.zeros((frames, len(records)), dtype=np.uint16)
    counts = np.zeros((frames, len(names), N_COUNTERS), dtype=np.int64)
    with interrupts.deferred() as check:
        if fast:
            _fly_fast(job.flight(machine, start, end, inputs, words, records, recorded, slot_of,
                                 counts, int(budget_per_frame)), machine, check)
        else:
            _fly_reference(machine, start, end, inputs, words, records, recorded, slot_of,
                           counts, int(budget_per_frame), check)
    return FrameRun(recorded, counts, names, frames)


def _fly_fast(flight: job.Job, m: MachineState, check) -> None:
    """The flight on the fast path (``tiers.drive``); a fault names its frame."""
    from sigma2 import tiers  # numba is imported only for a fast flight (jit.py)
    try:
        status = tiers.drive(m, flight, check)
    except MachineFault as fault:
        raise fault.in_frame(flight.frame) from None
    if status == job.STATUS_BUDGET:
        raise FrameBudgetExceeded(flight.frame, flight.executed, m.p)


def _fly_reference(m, start, end, inputs, words, records, recorded, slot_of, counts,
                   budget, check) -> None:
    for frame in range(len(words)):
        for address, word in zip(inputs, words[frame]):
            m.mem[address] = word
        m.p = start
        executed = 0
        while not (executed and m.p == end):
            if executed >= budget:
                raise FrameBudgetExceeded(frame, executed, m.p)
            _step(m, frame, slot_of, counts)
            executed += 1
            if executed % interrupts.REFERENCE_CHUNK == 0:
                check()
        recorded[frame] = m.mem[records]
        check()


def _step(m, frame: int, slot_of: np.ndarray, counts: np.ndarray) -> None:
    """One reference step inside ``frame``, accounted to its range; a fault names the frame."""
    p = m.p
    try:
        cost = cpu.step(m)
    except MachineFault as fault:
        raise fault.in_frame(frame) from None
    counts[frame, slot_of[p]] += cost


# ------------------------------------------------------------------ argument checks
def _addresses(values, what: str, size: int) -> np.ndarray:
    array = checks.integers(values, what, 1)
    bad = array[(array < 0) | (array >= size)]
    if len(bad):
        raise ArgumentError(f"{what}: {int(bad[0])} is outside memory (0..{size - 1:04X})")
    return np.ascontiguousarray(array, dtype=np.int64)


def _words(values, n: int) -> np.ndarray:
    array = checks.integers(values, "input_words", 2)
    if array.shape[1] != n:
        raise ArgumentError(f"input_words has {array.shape[1]} columns for {n} input addresses")
    bad = array[(array < 0) | (array > isa.WORD_MASK)]
    if len(bad):
        raise ArgumentError(f"input_words: {int(bad[0])} is not a 16-bit word")
    return np.ascontiguousarray(array, dtype=np.uint16)


def _slots(ranges, size: int) -> tuple[tuple[str, ...], np.ndarray]:
    """The range names (then ``"other"``) and, per address, the index of its range."""
    ranges = {} if ranges is None else ranges
    if not isinstance(ranges, Mapping):
        raise ArgumentTypeError(f"ranges must be a dict name -> (first, last), not {ranges!r}")
    slot_of = np.full(size, len(ranges), dtype=np.int64)
    spans = []
    for index, (name, span) in enumerate(ranges.items()):
        if not isinstance(name, str) or name == OTHER:
            raise ArgumentError(f"range name {name!r}: a str other than {OTHER!r} expected")
        try:
            first, last = span
        except (TypeError, ValueError):
            raise ArgumentTypeError(f"range {name}: (first, last) expected, not {span!r}")
        first = checks.address(first, f"range {name} first", size)
        last = checks.address(last, f"range {name} last", size)
        if last < first:
            raise ArgumentError(f"range {name}: last {last:04X} is before first {first:04X}")
        spans.append((first, last, name))
        slot_of[first:last + 1] = index
    spans.sort()
    for (_, last, name), (first, _, other) in zip(spans, spans[1:]):
        if first <= last:
            raise ArgumentError(f"ranges {name} and {other} overlap at {first:04X}")
    return (*ranges, OTHER), slot_of
