"""The fast path: which compiled engine runs a machine, and the one loop that drives them.

A machine runs in the compiled interpreter (``fast.run_interpreted``) until it has executed
``m.translate_after`` instructions (its tier policy: ``Machine(translate_after=...)``, by
default ``machine.DEFAULT_TRANSLATE_AFTER``), then in translated code
(``translate.run_translated``). Both tiers leave the machine exactly alike
(``tests/sigma2/test_translate.py``), so the choice is one of speed only: a short run would
spend more on translating (milliseconds with the code's object file on disk, about a second to
compile the KSS code the first time) than it saves, a long one gains about 8x. The count is the
machine's own (``Counter.INSTRUCTIONS``: a flight flown in chunks, or runs one after the other,
warm the same machine); machines of less than 64K words stay in the interpreter. A machine with
a per-address profile runs translated code that counts per address too
(``codegen.generate(profiled=True)``), to the same ``profile`` and ``events``.

``drive`` is the one driver of both ``Machine.run(fast=True)`` and ``run_frames(fast=True)``:
compiled calls of a ``job.Job`` in slices, Python executing what they hand back.
"""
from __future__ import annotations

from typing import Callable

from sigma2 import cpu, fast, translate
from sigma2.job import EXECUTED, FRAME, RANGING, STATUS_BUDGET, STATUS_DONE, STATUS_ESCAPE, Job
from sigma2.state import Counter, MachineState


def _eligible(m: MachineState) -> bool:
    """64K words: ``m`` may run translated (with its profile, if it has one)."""
    return m.memory_words == translate.MEMORY


def translates(m: MachineState) -> bool:
    """Whether the next compiled call on ``m`` runs translated."""
    return _eligible(m) and int(m.counts[Counter.INSTRUCTIONS]) >= m.translate_after


def ran_translated(m: MachineState) -> bool:
    """Whether ``m``, run on the fast path from zero counts, has run translated code (it went
    past ``m.translate_after`` instructions)."""
    return _eligible(m) and int(m.counts[Counter.INSTRUCTIONS]) > m.translate_after


def call(m: MachineState, job: Job, slice_size: int | None = None) -> int:
    """One compiled call of ``job`` (at most ``slice_size`` instructions, by default
    ``fast.SLICE``) on the tier ``m`` is in: its status. An interpreted call that could go on
    translated returns at the threshold (``STATUS_SLICE``: the caller calls again, as after
    any slice)."""
    slice_size = fast.SLICE if slice_size is None else slice_size
    if translates(m):
        return translate.run_translated(m, job, slice_size)
    if _eligible(m):
        slice_size = min(slice_size, m.translate_after - int(m.counts[Counter.INSTRUCTIONS]))
    return fast.run_interpreted(m, job, slice_size)


def drive(m: MachineState, job: Job, check: Callable[[], None]) -> int:
    """Run ``job`` on ``m`` to its end: compiled calls (``call``) with ``check()``
    (``interrupts.deferred``: raises a pending KeyboardInterrupt) between two, and Python
    (``cpu.step``) executing the instructions they hand back, accounted to the job's frame and
    range. Returns ``STATUS_DONE`` or ``STATUS_BUDGET``; a machine fault raises."""
    control = job.control
    while True:
        status = call(m, job)
        if status == STATUS_DONE or status == STATUS_BUDGET:
            return status
        if status == STATUS_ESCAPE:
            p = m.p
            cost = cpu.step(m)          # a handler, or the MachineFault the reference raises
            if control[RANGING]:
                job.frame_counts[control[FRAME], job.slot_of[p]] += cost
            control[EXECUTED] += 1
        check()
