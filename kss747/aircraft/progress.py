"""A long flight's progress (``reporting``), without JSBSim: the CLI sets it before it knows
whether a flight will be flown or read from the cache."""
from __future__ import annotations

import contextlib
import contextvars
from typing import Callable, Iterator

Progress = Callable[[int, int], None]
"""``progress(frames flown, frames in all)``."""

SHOW_PROGRESS_FRAMES = 8_000
"""Frames (400 s of flight) above which a flight reports its progress (``reporting``): about a
second of JSBSim on a quiet machine (tools/bench/aircraft.py)."""
_PROGRESS: contextvars.ContextVar[Progress | None] = contextvars.ContextVar("progress",
                                                                            default=None)


@contextlib.contextmanager
def reporting(progress: Progress) -> Iterator[None]:
    """Within the block, every flight of over ``SHOW_PROGRESS_FRAMES`` frames that is flown
    (not read from the cache) calls ``progress(frames flown, frames in all)`` as it goes."""
    token = _PROGRESS.set(progress)
    try:
        yield
    finally:
        _PROGRESS.reset(token)


def current(frames: int) -> Progress | None:
    """The progress callback for a flight of ``frames`` being flown, or None."""
    return _PROGRESS.get() if frames > SHOW_PROGRESS_FRAMES else None
