"""Benchmark: ``kss747 omct`` (docs/cues.md#omct-run-time: the ten tests on the models under 30 s).

Runs the whole command in a fresh process ``--repeats`` times (tables, JSON and the ten Bode
plots, as a user would: imports, image, numba's cached code included) and prints the median
wall and CPU time, with the load average before and after; then the parts of one in-process
run (the test motions, the emulator's 72 flights with the achieved motion of each, the
as-programmed lanes, the as-written runs, the fits and the report).

    python tools/bench/omct.py [--repeats 3]

Not a test: the machines are shared and noisy; quote the load with the figures.
"""
from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time


def whole(repeats: int) -> None:
    walls, cpus = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(repeats):
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            t = time.perf_counter()
            subprocess.run([sys.executable, "-c", "from kss747.cli import cli; cli()", "omct",
                            "--json", "--plot", tmp],
                           check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            walls.append(time.perf_counter() - t)
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpus.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    print(f"kss747 omct --json --plot DIR: median wall {statistics.median(walls):.1f} s, "
          f"median CPU {statistics.median(cpus):.1f} s of {repeats} "
          f"(walls {', '.join(f'{w:.1f}' for w in walls)})")


def parts() -> None:
    from kss747 import omct, omct_report, omct_runs
    plans = [omct_runs.plan(m, w, omct.amplitude(m, w))
             for m in sorted({t.motion for t in omct.TESTS.values()}) for w in omct.FREQUENCIES]
    clock = time.process_time
    t = clock()
    scs = [omct_runs.scenario(p) for p in plans]
    print(f"  motions ({len(plans)} runs, {sum(p.frames for p in plans)} frames): "
          f"{clock() - t:.2f} s CPU")
    t = clock()
    em = [omct_runs.emulated(sc, p) for sc, p in zip(scs, plans)]
    print(f"  emulator flights and their achieved motion: {clock() - t:.2f} s CPU")
    t = clock()
    omct_runs.programmed([e[3] for e in em])
    print(f"  as-programmed lanes ({max(p.frames for p in plans)} frames): {clock() - t:.2f} s")
    t = clock()
    for sc, p in zip(scs, plans):
        omct_runs.written(sc, p)
    print(f"  as-written runs: {clock() - t:.2f} s CPU")
    t = clock()
    result = omct.measure_responses()
    omct_report.omct_json(result)
    print(f"  the whole omct.measure_responses + JSON again: {clock() - t:.2f} s CPU")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    print(f"load average before: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    whole(args.repeats)
    parts()
    print(f"load average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
