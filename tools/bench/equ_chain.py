"""Benchmark: assembling N chained forward EQUs (docs/assembler.md#equ: they were quadratic).

``python tools/bench/equ_chain.py [N ...]`` assembles, for each N (default 1000 4000 16000),
``S0 EQU S1+1``, ``S1 EQU S2+1``, ..., ``S<N> EQU 1``: every EQU refers forward, so pass 1
defers them all and their settling order is the whole chain. Prints the median of 5 runs per N
and the ratio to the previous N (linear time: about 4 for each 4x).
"""
from __future__ import annotations

import statistics
import sys
import time

from sigma2.asm import assemble_lines

RUNS = 5


def chain(n: int) -> list[str]:
    """The source: N forward-chained EQUs, the last one absolute, then a DATA using S0."""
    lines = [f"S{i:<7} EQU      S{i + 1}+1" for i in range(n)]
    return lines + [f"S{n:<7} EQU      1", "         DATA     S0", "         END"]


def seconds(lines: list[str]) -> float:
    start = time.perf_counter()
    a = assemble_lines(lines, "chain.asm")
    elapsed = time.perf_counter() - start
    assert not a.errors and a.statements[-2].words[0].word == len(lines) - 2, a.errors[:3]
    return elapsed


def main(sizes: list[int]) -> None:
    previous = None
    for n in sizes:
        lines = chain(n)
        median = statistics.median(seconds(lines) for _ in range(RUNS))
        ratio = f"  x{median / previous:.1f}" if previous else ""
        print(f"{n:>7} chained EQUs: {median * 1000:8.1f} ms (median of {RUNS}){ratio}")
        previous = median


if __name__ == "__main__":
    main([int(a) for a in sys.argv[1:]] or [1000, 4000, 16000])
