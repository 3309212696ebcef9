"""Ctrl-C in the kss747 application: the one SIGINT handler of its commands, and SIGINT held
for the short steps that must not be cut in the middle.

``stop_once`` is the handler ``kss747.cli`` installs for every command: the first Ctrl-C raises
``KeyboardInterrupt`` where the command is; every later one is ignored while it stops (what is
left is bounded: ending workers, writing what was kept, one line).

``held()`` holds SIGINT for a bounded step - starting worker processes, ending them: in the
main thread SIGINT is blocked, so a process started meanwhile inherits it blocked (a worker,
the resource tracker: they never see a terminal's Ctrl-C, which reaches the whole process
group, and leave the decision to the process that started them), and a SIGINT another thread
receives is recorded; when the step is done, the handler that was in place gets what came.
A launch cut in the middle would leave a process that nobody ends.
"""
from __future__ import annotations

import contextlib
import signal
import threading
from typing import Iterator

INTERRUPTED = 130
"""Exit status after Ctrl-C (128 + SIGINT), as shells report it (``sigma2 run`` too)."""


def stopped(command: str | None, kept: str = "") -> str:
    """The one line an interrupted command prints: ``interrupted (Ctrl-C): kss747 CMD stopped``
    and what it kept, if anything."""
    what = " ".join(filter(None, ("kss747", command)))
    return f"interrupted (Ctrl-C): {what} stopped" + (f"; {kept}" if kept else "")


def stop_once(signum, frame) -> None:
    """The SIGINT handler of every kss747 command (module docstring)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    raise KeyboardInterrupt


@contextlib.contextmanager
def held() -> Iterator[None]:
    """``with held():`` - SIGINT held for the block (module docstring). Outside the main thread,
    or where Python's ``signal`` module does not hold the handler, a no-op."""
    previous = (signal.getsignal(signal.SIGINT)
                if threading.current_thread() is threading.main_thread() else None)
    if previous is None or not hasattr(signal, "pthread_sigmask"):
        yield
        return
    came: list = []
    signal.signal(signal.SIGINT, lambda signum, frame: came.append(frame))
    mask = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, mask)
        signal.signal(signal.SIGINT, previous)
        if came and callable(previous):
            previous(signal.SIGINT, came[0])
        elif came and previous == signal.SIG_DFL:
            signal.raise_signal(signal.SIGINT)
