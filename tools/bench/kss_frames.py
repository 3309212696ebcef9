"""The KSS frame loop as the benchmarks run it: exactly what ``kss747.harness.fly`` emulates.

``FrameLoop(scenario, seconds)`` prepares once (outside every timing) the linked image, the
input words of the scenario (``harness.input_words``: written before every frame) and the
recorded addresses; ``run()`` then flies all frames on a fresh machine through
``sigma2.frames.run_frames`` (MAINMN1 + MAINMN2 + LOOKY + the executive, counts per section,
the budget of ``fly``) and returns what it measured. Shared by ``kss_mips.py`` and
``vs_simh.py``.
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from kss747 import harness
from kss747 import variables as V
from sigma2 import Machine
from sigma2.frames import run_frames
from sigma2.machine import DEFAULT_TRANSLATE_AFTER

SCENARIO = "aileron-step"
"""The fixed scenario: kinematic (no JSBSim, so it is the same on every machine), every analogue
channel of Fig. 1's roll manoeuvre moving."""


@dataclass(frozen=True)
class Timed:
    """One flight of the frame loop: emulated instructions, frames, wall and CPU seconds."""

    instructions: int
    frames: int
    wall_s: float
    cpu_s: float

    @property
    def rate(self) -> float:
        """Emulated instructions per wall second."""
        return self.instructions / self.wall_s

    @property
    def cpu_rate(self) -> float:
        """Emulated instructions per CPU second of this thread."""
        return self.instructions / self.cpu_s


class FrameLoop:
    """``seconds`` of ``scenario`` prepared for repeated flights (see the module docstring)."""

    def __init__(self, scenario: str = SCENARIO, seconds: float = 3600.0):
        self.image = harness.build_image()
        self.addresses, self.words = harness.input_words(scenario, seconds)
        self.record = np.array([V.symbol_address(s, self.image.symbols) for s in V.RECORDED],
                               dtype=np.int64)
        self.frames = len(self.words)

    def run(self, frames: int | None = None,
            translate_after: int = DEFAULT_TRANSLATE_AFTER, profile: bool = False) -> Timed:
        """Fly the first ``frames`` frames (all by default) on a fresh machine: as ``fly``
        does (interpreted, then translated once the machine has run ``translate_after``
        instructions, ``fly``'s default; ``state.MAX_BUDGET``: on the compiled interpreter
        alone, ``fast.run_interpreted``), counting per address if ``profile``
        (``fly(profile=True)``)."""
        words = self.words[:frames]
        m = Machine(translate_after=translate_after)
        m.mem[:] = self.image.memory
        if profile:
            m.enable_profile()
        wall, cpu = time.perf_counter(), time.thread_time()
        run_frames(m, harness.FRAME_START, harness.FRAME_END, self.addresses, words,
                   self.record, ranges=self.image.sections,
                   budget_per_frame=harness.BUDGET_PER_FRAME, fast=True)
        cpu, wall = time.thread_time() - cpu, time.perf_counter() - wall
        return Timed(m.instructions, len(words), wall, cpu)


def machine_description() -> dict:
    """nproc, the CPU model (/proc/cpuinfo) and the load averages, for the record."""
    import os
    model = "unknown"
    try:
        with open("/proc/cpuinfo", encoding="ascii", errors="replace") as cpuinfo:
            for line in cpuinfo:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return {"nproc": os.cpu_count(), "cpu": model,
            "load_average": [round(x, 2) for x in os.getloadavg()]}
