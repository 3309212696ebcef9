"""The fast path's two tiers: a machine runs in the compiled interpreter (``fast.run``) until
it has executed ``TRANSLATE_AFTER`` instructions, then in translated code (``translate.run``).

Both tiers leave the machine exactly alike (``tests/test_translate.py``), so the choice is one
of speed only: a short run would spend more on translating (milliseconds with the code's object
file on disk, about 0.6 s to compile the KSS code the first time) than it saves, a long one
gains about 8x. The count is the machine's own (``Counter.INSTRUCTIONS``: a flight flown in
chunks, or runs one after the other, warm the same machine); machines with a per-address
profile or less than 64K words stay in the interpreter, which alone counts per address.
``run`` serves the frame runner (``frames.run_frames``), ``run_machine`` ``Machine.run``.
"""
from __future__ import annotations

from contextlib import contextmanager
from typing import Callable, Iterator

from sigma2 import cpu, fast, translate
from sigma2.state import Counter, MachineState, StopReason

TRANSLATE_AFTER = 2_000_000
"""Instructions a machine runs interpreted before it runs translated (about 10 ms)."""


def _eligible(m: MachineState) -> bool:
    """No per-address profile and 64K words: ``m`` may run translated."""
    return m.profile is None and m.memory_words == translate.MEMORY


def translates(m: MachineState) -> bool:
    """Whether the next compiled call on ``m`` runs translated."""
    return _eligible(m) and int(m.counts[Counter.INSTRUCTIONS]) >= TRANSLATE_AFTER


def ran_translated(m: MachineState) -> bool:
    """Whether ``m``, run on the fast path from zero counts, has run translated code (it went
    past ``TRANSLATE_AFTER`` instructions)."""
    return _eligible(m) and int(m.counts[Counter.INSTRUCTIONS]) > TRANSLATE_AFTER


@contextmanager
def translating_after(instructions: int) -> Iterator[None]:
    """``TRANSLATE_AFTER`` set to ``instructions`` inside the block (benchmarks: 0 translates
    from the first instruction, ``state.MAX_BUDGET`` never), restored after it."""
    global TRANSLATE_AFTER
    threshold, TRANSLATE_AFTER = TRANSLATE_AFTER, instructions
    try:
        yield
    finally:
        TRANSLATE_AFTER = threshold


def run(m: MachineState, **arguments) -> tuple[int, int, int]:
    """One compiled call (``fast.run``'s arguments and result) on the tier ``m`` is in; an
    interpreted call that could go on translated returns at the threshold (STATUS_SLICE: the
    caller calls again, as after any slice)."""
    if translates(m):
        return translate.run(m, **arguments)
    if _eligible(m):
        left = TRANSLATE_AFTER - int(m.counts[Counter.INSTRUCTIONS])
        arguments["slice_size"] = min(arguments.get("slice_size") or fast.SLICE, left)
    return fast.run(m, **arguments)


def run_machine(m: MachineState, until: int | None, budget: int,
                check: Callable[[], None]) -> StopReason:
    """``Machine.run(fast=True)``: compiled calls in slices of ``fast.SLICE`` instructions at
    most, with ``check()`` (``interrupts.deferred``: raises a pending KeyboardInterrupt)
    between two, and Python (``cpu.step``) executing the instructions they hand back."""
    executed = 0
    while True:
        status, _, executed = run(m, until=-1 if until is None else until, budget=budget,
                                  executed=executed)
        if status == fast.STATUS_DONE:
            return StopReason.BREAKPOINT
        if status == fast.STATUS_BUDGET:
            return StopReason.BUDGET
        if status == fast.STATUS_ESCAPE:
            cpu.step(m)          # a handler, or the MachineFault the reference raises
            executed += 1
        check()
