"""Benchmark: ``kss747 compare --scenario all`` at the default length (docs/regression.md#run-time:
under a minute).

Times each part of one scenario's comparison (the emulator's flight with its input words,
as-programmed model, as-written model, bounds) and the whole of every named scenario, after one
warm-up comparison (numba compilation, the image, the LOOKY sweep and the gains are per process).

    python tools/bench/compare.py [--repeats 3] [--seconds 60]

Prints medians of the repeats. Not a test: the machines are shared and noisy.
"""
from __future__ import annotations

import argparse
import statistics
import time

from kss747 import catalog, compare, compare_report, dec_constants, harness, washout
from kss747 import reference as ref


def parts(name: str, seconds: float) -> dict[str, float]:
    """Seconds spent in each stage of one scenario's comparison."""
    image = harness.build_image()
    k = dec_constants.program_constants(image.memory, image.symbols)
    out, t = {}, time.perf_counter()
    flight = harness.fly(catalog.get(name), seconds)
    words = compare.words_by_symbol(flight.input_words[1])
    out["emulator"], t = time.perf_counter() - t, time.perf_counter()
    run = ref.run_as_programmed(words, k)
    out["as-programmed"], t = time.perf_counter() - t, time.perf_counter()
    washout.run_as_written(*compare.written_inputs(words))
    out["as-written"], t = time.perf_counter() - t, time.perf_counter()
    compare.bounds(run, k, compare.looky_error_lsb())
    out["bounds"] = time.perf_counter() - t
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--seconds", type=float, default=compare_report.DEFAULT_SECONDS)
    args = ap.parse_args()
    start = time.perf_counter()
    compare.compare_scenario(catalog.get("aileron-step"), args.seconds)
    print(f"warm-up (compile, image, LOOKY sweep, gains, one scenario): "
          f"{time.perf_counter() - start:.2f} s")
    stages = [parts("aileron-step", args.seconds) for _ in range(args.repeats)]
    for stage in stages[0]:
        print(f"aileron-step {stage:14s}: {statistics.median(s[stage] for s in stages):.3f} s")
    totals = []
    for _ in range(args.repeats):
        start = time.perf_counter()
        compare_report.compare_all(catalog.scenario_names(), args.seconds)
        totals.append(time.perf_counter() - start)
    print(f"all {len(catalog.scenario_names())} scenarios x {args.seconds:g} s: median "
          f"{statistics.median(totals):.2f} s (of {args.repeats})")


if __name__ == "__main__":
    main()
