"""The output program in the timing report (docs/timing.md): MOTOUT as a program of its own,
with the LOOKY calls it makes, beside the motion programs MAINMN1 + MAINMN2 with theirs.

The counters are kept per address range, so LOOKY's time is one number for the callers of
both programs. A call costs the same every time (8 instructions: ``kss747.looky``), so the
calls divide it exactly: the profile counts, per program, the executions of its ``B *LOOKYSIN``
and ``B *LOOKYCOS`` words (``looky_calls``); MOTOUT calls LOOKY the same number of times in
every frame (six: the sine and cosine of three angles), and its share of LOOKY in a frame is
that many calls at LOOKY's time per call. ``split`` gives, per frame, the motion programs'
time (MAINMN1 + MAINMN2 + their calls) and the output program's (MOTOUT + its calls).

The gap: Table 3's 7.0 ms ("the average computation time ... amounts to 7 msec") less what
the model gives the motion programs and the executive; how much of it the output program
closes under the model, and what remains (``lines``, ``summary``).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np

from sigma2 import isa
from sigma2.state import Counter

LOOKY = "LOOKY"
OUTPUT = "MOTOUT"
MOTION = ("MAINMN1", "MAINMN2")
LOOKY_CELLS = ("LOOKYSIN", "LOOKYCOS")
"""The page-zero cells a LOOKY call branches through (``B *LOOKYSIN``, ``B *LOOKYCOS``)."""


def looky_calls(profile: np.ndarray, memory: np.ndarray, sections: Mapping[str, tuple],
                symbols: Mapping[str, int]) -> dict[str, int]:
    """{program: executions of its LOOKY calls over the flight}: the words of each section
    (but LOOKY's) that are an indirect ``B`` through a LOOKY cell, times their executions."""
    cells = {symbols[c] for c in LOOKY_CELLS}
    out = {}
    for name, (first, last) in sections.items():
        if name == LOOKY:
            continue
        calls = 0
        for address in np.flatnonzero(profile[first:last + 1, Counter.INSTRUCTIONS]) + first:
            d = isa.decode(int(memory[address]))
            if d.mnemonic == "B" and d.i and not (d.r or d.x or d.s) and d.d in cells:
                calls += int(profile[address, Counter.INSTRUCTIONS])
        out[name] = calls
    return out


@dataclass(frozen=True)
class Split:
    """Per frame (F,) us: ``motion`` (MAINMN1 + MAINMN2 + their LOOKY calls), ``output``
    (MOTOUT + its calls); ``output_calls`` LOOKY calls MOTOUT makes a frame, ``call_us`` the
    modelled time of one call."""

    motion: np.ndarray
    output: np.ndarray
    output_calls: float
    call_us: float


def split(report, calls: Mapping[str, int]) -> Split:
    """``Split`` of a ``timing_report.TimingReport`` with the flight's ``looky_calls``."""
    us = dict(zip(report.programs, report.microseconds.T))
    frames = report.frames
    total = sum(calls.values())
    looky = us.get(LOOKY, np.zeros(frames))
    call_us = float(looky.sum() / total) if total else 0.0
    per_frame = calls.get(OUTPUT, 0) / frames if frames else 0.0
    share = per_frame * call_us
    output = us.get(OUTPUT, np.zeros(frames)) + share
    motion = sum((us[n] for n in MOTION if n in us), np.zeros(frames)) + looky - share
    return Split(motion, output, per_frame, call_us)


def gap(report, s: Split) -> dict:
    """ms: the gap between Table 3's stated average and the motion programs with the executive
    (everything modelled but the output program), and what the output program closes of it."""
    stated = report.tables.stated_average_ms
    without = (report.frame_us - s.output).mean() / 1000.0
    output = s.output.mean() / 1000.0
    left = stated - without - output
    return {"table3_stated_ms": stated, "without_output_ms": without,
            "gap_ms": stated - without, "output_ms": output,
            "closed_share": output / (stated - without), "left_ms": left}


def lines(report, s: Split) -> list[str]:
    """The report's lines for the motion programs, the output program and the gap."""
    stated = report.tables.stated_average_ms
    motion, output = s.motion.mean() / 1000.0, s.output.mean() / 1000.0
    g = gap(report, s)
    return [
        f"motion programs (MAINMN1 + MAINMN2 + their LOOKY calls): modelled {motion:.3f} ms per "
        f"frame, {motion / stated:.1%} of Table 3's {stated} ms",
        f"output program (MOTOUT + its {s.output_calls:g} LOOKY calls): modelled {output:.3f} ms "
        f"per frame, {output / stated:.1%} of Table 3's {stated} ms",
        f"the gap: Table 3's {stated} ms less the rest of the frame ({g['without_output_ms']:.3f} "
        f"ms) is {g['gap_ms']:.3f} ms; the output program closes {output:.3f} ms of it "
        f"({g['closed_share']:.0%}), {g['left_ms']:.3f} ms remain"]


def summary(report, s: Split) -> dict:
    """The same numbers for ``kss747 timing --json`` (``summary`` and ``per_frame``)."""
    return {"motion_ms": s.motion.mean() / 1000.0, "output_ms": s.output.mean() / 1000.0,
            "output_program": [OUTPUT, LOOKY], "output_looky_calls_per_frame": s.output_calls,
            "looky_call_us": s.call_us, "gap": gap(report, s)}
