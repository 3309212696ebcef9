"""The packed state of one compiled run (``Job``): everything the fast engines read and write.

A job is a flight of frames (``frames.run_frames``) or a single open-ended one
(``Machine.run``). Both compiled engines, the interpreter (``fast.py``) and the translated code
(``translate.py``), take one ``Job`` and a slice size and return a status; ``tiers.drive`` is
the one loop around them. The arrays are the machine's own (``mem``, ``regs``, ``flags``,
``counts``, ``profile``, ``events``) and the flight's (inputs written before each frame, memory
recorded after it, counts per frame and address range), all C-contiguous; ``control`` holds the
scalars, read by a call on entry and written back on return:

- ``START``: P at each frame's start (-1: P stays, ``Machine.run``); ``UNTIL``: the end address
  (-1: none), checked before each instruction but the frame's first; ``BUDGET``: instructions a
  frame may run (-1: no bound);
- ``FRAME``: the frame running; ``EXECUTED``: its instructions so far (-1: not begun: its
  inputs are written and P := START first); ``RANGING``: 1 if ``frame_counts[frame,
  slot_of[p]]`` gets each instruction's counts (``state.Counter`` columns).

A call returns ``STATUS_DONE`` (every frame reached its end address; for ``Machine.run``: the
breakpoint), ``STATUS_BUDGET`` (a frame used up its budget), ``STATUS_ESCAPE`` (the instruction
at P is handed back to Python: a direct-control handler or a fault, nothing of it done) or
``STATUS_SLICE`` (the call ran its slice: call again).
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from sigma2 import predecode, semantics
from sigma2.state import N_COUNTERS, MachineState

START, UNTIL, BUDGET, FRAME, EXECUTED, RANGING = range(6)
N_CONTROL = 6
STATUS_DONE, STATUS_BUDGET, STATUS_ESCAPE, STATUS_SLICE = range(4)
"""A compiled call's outcome (above)."""


class Job(NamedTuple):
    """The arrays of one compiled run (see the module docstring for their roles)."""

    mem: np.ndarray               # uint16[n]
    regs: np.ndarray              # uint16[8], block order Z P L T X1 X2 E A
    flags: np.ndarray             # int64[2]: OV, C
    counts: np.ndarray            # int64[N_COUNTERS]: the machine's counters
    profile: np.ndarray           # int64[n, N_COUNTERS], or [1, N_COUNTERS] unused
    events: np.ndarray            # int64[n, N_EVENTS] (semantics.EVENTS), or [1, ..] unused
    cache: np.ndarray             # int64[n]: predecode.decode_cache(n)
    slot_of: np.ndarray           # int64[n]: the range slot of each address
    frame_counts: np.ndarray      # int64[F, slots, N_COUNTERS]
    input_addresses: np.ndarray   # int64[k]
    input_words: np.ndarray       # uint16[F, k]
    record_addresses: np.ndarray  # int64[r]
    recorded: np.ndarray          # uint16[F, r]
    control: np.ndarray           # int64[N_CONTROL]

    @property
    def frame(self) -> int:
        return int(self.control[FRAME])

    @property
    def executed(self) -> int:
        return int(self.control[EXECUTED])


def begin_frame(job: Job, frame: int, p: int) -> int:
    """Frame ``frame`` begins: its input words are written; the P it starts at (``START``, or
    ``p`` if it has none). Compiled inline into both engines' loops (``jit.py``), so that what
    a frame is is written once (``frames.py`` says it)."""
    for j in range(job.input_addresses.shape[0]):
        job.mem[job.input_addresses[j]] = job.input_words[frame, j]
    start = job.control[START]
    return start if start >= 0 else p


def end_frame(job: Job, frame: int) -> None:
    """Frame ``frame`` has reached its end address: its record addresses are read."""
    for j in range(job.record_addresses.shape[0]):
        job.recorded[frame, j] = job.mem[job.record_addresses[j]]


NO_PROFILE = np.zeros((1, N_COUNTERS), dtype=np.int64)
NO_EVENTS = np.zeros((1, semantics.N_EVENTS), dtype=np.int64)
NO_ADDRESSES = np.zeros(0, dtype=np.int64)
NO_WORDS = np.zeros((1, 0), dtype=np.uint16)
_NO_RANGES: dict[int, np.ndarray] = {}


def _no_ranges(memory_words: int) -> np.ndarray:
    """``slot_of`` of a run without ranges: every address in slot 0."""
    if memory_words not in _NO_RANGES:
        _NO_RANGES[memory_words] = np.zeros(memory_words, dtype=np.int64)
    return _NO_RANGES[memory_words]


def _job(m: MachineState, slot_of, frame_counts, inputs, words, records, recorded,
         start: int, until: int, budget: int, executed: int, ranging: bool) -> Job:
    control = np.array([start, until, budget, 0, executed, int(ranging)], dtype=np.int64)
    profile, events = (NO_PROFILE, NO_EVENTS) if m.profile is None else (m.profile, m.events)
    return Job(m.mem, m.regs, m.flags, m.counts, profile, events,
               predecode.decode_cache(m.memory_words),
               slot_of, frame_counts, inputs, words, records, recorded, control)


def single_run(m: MachineState, until: int | None, budget: int) -> Job:
    """``Machine.run``: one frame from P on, until P reaches ``until`` or ``budget`` runs
    out; no inputs, recordings or counts per range (a scratch row takes the translated
    code's)."""
    scratch = np.zeros((1, 1, N_COUNTERS), dtype=np.int64)
    return _job(m, _no_ranges(m.memory_words), scratch, NO_ADDRESSES, NO_WORDS, NO_ADDRESSES,
                NO_WORDS, -1, -1 if until is None else until, budget, 0, False)


def flight(m: MachineState, start: int, end: int, inputs: np.ndarray, words: np.ndarray,
           records: np.ndarray, recorded: np.ndarray, slot_of: np.ndarray,
           frame_counts: np.ndarray, budget: int) -> Job:
    """``run_frames``: ``len(words)`` frames from ``start`` to ``end`` (arguments checked by
    the caller), counts per frame and range into ``frame_counts``."""
    return _job(m, slot_of, frame_counts, inputs, words, records, recorded, start, end, budget,
                -1, True)
