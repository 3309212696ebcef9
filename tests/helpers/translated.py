"""A machine that translates from its first instruction (test_translate,
test_translate_equivalence)."""
from __future__ import annotations

from helpers.frames import machine_with as frame_machine
from sigma2 import Machine


def machine_with(program, log, translate_after=0) -> Machine:
    """``test_frames.machine_with``, translated from its first instruction on by default."""
    return frame_machine(program, log, translate_after)
