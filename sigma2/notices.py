"""One-line notices of a slow first step, for a command line to show (``listen``).

The engines are compiled once per machine and kept in caches (numba's for the compiled
interpreter, ``sigma2.translate.cache_directory()`` for translated code); a run that finds a
cache cold compiles first, which takes a while. ``compiling()`` is called at the moment a
compile really starts - numba's ``numba:compile`` event, which numba raises only after its
cache missed (``sigma2.jit``), and the translator's build of an entry its cache lacks
(``sigma2.translate``) - never on a guess. The first call in a process hands ``COMPILING`` to
every listener; later ones say nothing. Without a listener nothing is said (the library is
silent). The command lines listen with ``to_terminal``: the notice is for a person waiting at
a terminal, so a pipe, a log or a test's captured stderr gets nothing from it."""
from __future__ import annotations

import contextlib
import sys
from collections.abc import Callable, Iterator

COMPILING = "compiling the emulator, once per machine: about {seconds} s (more on a busy machine)"
"""The notice; ``{seconds}``: ``SECONDS``."""
SECONDS = 30
"""s of CPU the first compile took, measured: a cold numba and translation cache, ``kss747 fly
--scenario aileron-step --seconds 60`` 36 s user (82 s wall at load 4.7 on 2 cores), warm
4.4 s (README "Set up")."""

_listeners: list[Callable[[str], None]] = []
_said: list[bool] = []


@contextlib.contextmanager
def listen(callback: Callable[[str], None]) -> Iterator[None]:
    """While the block runs, ``callback(text)`` gets each notice."""
    _listeners.append(callback)
    try:
        yield
    finally:
        _listeners.remove(callback)


def is_terminal() -> bool:
    """Whether standard error is a terminal."""
    return bool(getattr(sys.stderr, "isatty", lambda: False)())


def to_terminal(text: str) -> None:
    """The command lines' listener: ``text`` as one line on standard error when it is a
    terminal (``is_terminal``)."""
    if is_terminal():
        print(text, file=sys.stderr, flush=True)


def compiling() -> None:
    """A compile starts: the first time in this process, tell the listeners."""
    if _said or not _listeners:
        return
    _said.append(True)
    for callback in list(_listeners):
        callback(COMPILING.format(seconds=SECONDS))
