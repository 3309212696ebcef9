"""Ctrl-C during a run, deferred to the next instruction boundary.

A SIGINT that Python would raise as ``KeyboardInterrupt`` wherever the interpreter happens to
be (possibly halfway through ``cpu.step``) is instead recorded while a run is going on, and
raised by ``check()`` where the runners call it: between two slices of the compiled loop
(``fast.SLICE`` instructions) or two chunks of reference steps (``REFERENCE_CHUNK``). So an
interrupted ``Machine.run`` or ``frames.run_frames`` stops within a fraction of a second, with
memory, registers, indicators and counters those of a whole number of instructions.

Only Python's own SIGINT handler is replaced, and only in the main thread (signal handlers can
be set nowhere else); a program that installed its own handler keeps it. An interrupt that
arrives after the last check is raised when the run ends, never lost.
"""
from __future__ import annotations

import signal
import threading
from contextlib import contextmanager
from typing import Callable, Iterator

REFERENCE_CHUNK = 10_000
"""Reference steps between two checks (a few tens of ms)."""


@contextmanager
def deferred() -> Iterator[Callable[[], None]]:
    """``with deferred() as check:`` - inside, SIGINT is recorded; ``check()`` raises
    ``KeyboardInterrupt`` if one came."""
    if (threading.current_thread() is not threading.main_thread()
            or signal.getsignal(signal.SIGINT) is not signal.default_int_handler):
        yield _nothing
        return
    pending: list[int] = []

    def record(signum, frame) -> None:
        pending.append(signum)

    def check() -> None:
        if pending:
            pending.clear()
            raise KeyboardInterrupt

    previous = signal.signal(signal.SIGINT, record)
    try:
        yield check
    finally:
        signal.signal(signal.SIGINT, previous)
    check()


def _nothing() -> None:
    return None


@contextmanager
def uninterrupted() -> Iterator[None]:
    """``with uninterrupted():`` - a few steps that must not be cut in half (the renames that put a
    command's outputs in place): a SIGINT that comes inside is held back, whatever handles it,
    and handed to that handler when the block ends (Python's: ``KeyboardInterrupt`` there)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    pending: list = []
    previous = signal.signal(signal.SIGINT, lambda signum, frame: pending.append(frame))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, signal.SIG_DFL if previous is None else previous)
        if pending:
            if callable(previous):
                previous(signal.SIGINT, pending[0])
            elif previous in (signal.SIG_DFL, None):
                signal.raise_signal(signal.SIGINT)
