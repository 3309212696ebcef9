"""Benchmark: emulated instructions per second of each engine on a fixed-point loop.

A first-order filter in the 1975 style, iterated without end: ``LDA IN / MUL K / SALD 1 /
ADD STATE / STA STATE / RD X'C0' / IM COUNT / B $-7`` (8 instructions per pass), stopped by the
instruction budget.

    python tools/bench/mips.py [--repeats 7]

Prints the median of the repeats for the reference interpreter (``cpu.py``), the compiled
interpreter (``fast.py`` alone) and the fast path as ``Machine.run(fast=True)`` runs it (the
interpreter for the machine's default ``translate_after`` instructions, then the translated
code), and the ratios. Not a test: the machines are shared and noisy, so quote medians
measured in one run.
"""
from __future__ import annotations

import argparse
import statistics
import time

from sigma2 import Machine, isa
from sigma2.machine import DEFAULT_TRANSLATE_AFTER
from sigma2.state import MAX_BUDGET

CODE, IN, K, STATE, COUNT = 0x0400, 0x50, 0x51, 0x52, 0x53
LOOP = [isa.memory_word(isa.OP_LDA, IN), isa.memory_word(isa.OP_MUL, K), isa.shift_word("SALD", 1),
        isa.memory_word(isa.OP_ADD, STATE), isa.memory_word(isa.OP_STA, STATE), isa.RESET_OV_WORD,
        isa.memory_word(isa.OP_IM, COUNT), isa.memory_word(isa.OP_B, -7, relative=True)]


def rate(fast: bool, instructions: int, translate_after: int = DEFAULT_TRANSLATE_AFTER
         ) -> float:
    """Instructions per second over a run of ``instructions`` (a multiple of the loop) on a
    machine whose tier policy is ``translate_after``."""
    m = Machine(translate_after=translate_after)
    m.load_words(CODE, LOOP)
    m.mem[IN], m.mem[K] = 0x1234, 0x0CCD
    m.p = CODE
    start = time.perf_counter()
    m.run(max_instructions=instructions, fast=fast)
    elapsed = time.perf_counter() - start
    assert m.instructions == instructions
    assert m.mem[COUNT] == (instructions // len(LOOP)) & isa.WORD_MASK
    return instructions / elapsed


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    rate(True, len(LOOP))                            # compile / load the numba cache
    rate(True, len(LOOP), 0)                         # translate the loop (or load it)
    reference = statistics.median(rate(False, 40_000) for _ in range(args.repeats))
    interpreted = statistics.median(rate(True, 50_000_000, MAX_BUDGET)
                                    for _ in range(args.repeats))
    tiered = statistics.median(rate(True, 50_000_000) for _ in range(args.repeats))
    n = args.repeats
    print(f"reference cpu.py     : {reference / 1e6:9.3f} M instructions/s (median of {n})")
    print(f"compiled interpreter : {interpreted / 1e6:9.3f} M instructions/s (median of {n})")
    print(f"fast path (tiered)   : {tiered / 1e6:9.3f} M instructions/s (median of {n})")
    print(f"ratios               : interpreter/reference {interpreted / reference:.0f}, "
          f"tiered/interpreter {tiered / interpreted:.1f}")


if __name__ == "__main__":
    main()
