"""Real-time factor of every flown scenario from an empty cache, beside JSBSim alone.

    python tools/bench/aircraft.py [--seconds 3600] [--repeats 3] [--names takeoff,roll]
    python tools/bench/aircraft.py --against /work/main [--seconds 3600] [--repeats 3]

Per scenario and repeat, alternating: (a) ``kss747.aircraft.fly(name, seconds)`` into a fresh
temporary ``KSS747_CACHE`` (load, trim, the pilots and the frame sums inside JSBSim, the reads
once a frame, the history, the cache file written); (b) JSBSim alone: the same aircraft
loaded, trimmed and started the same way, then stepped ``seconds`` x 120 times with nothing
else (no pilots, no recorder, no reads). Prints the medians of the wall times, the real-time
factors (flight seconds per wall second) and (b)/(a), with the load average before and after:
the machine is shared, so the ratio is the figure to compare across runs.

``--against TREE`` compares this checkout with another one (e.g. main's) instead: per scenario
and repeat, (a) in a child process importing kss747 from this tree, then the same in one
importing it from TREE, each timing ``fly`` alone (not the interpreter's start); prints both
medians, both real-time factors and TREE's time over ours (the speed-up), of the wall times
and (on a loaded machine the steadier figure) of the children's CPU times.
"""
from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from kss747.aircraft import SECONDS, flown, plans
from kss747.aircraft.model import DT, Session

HERE = Path(__file__).resolve().parents[2]
CHILD = """import os, sys, tempfile, time
from kss747 import aircraft
with tempfile.TemporaryDirectory() as cache:
    os.environ["KSS747_CACHE"] = cache
    t, c = time.perf_counter(), time.process_time()
    aircraft.fly(sys.argv[1], float(sys.argv[2]))
    print(time.perf_counter() - t, time.process_time() - c)
"""


def flown_hour(name: str, seconds: float) -> float:
    with tempfile.TemporaryDirectory() as cache:
        os.environ["KSS747_CACHE"] = cache
        t = time.perf_counter()
        flown.flown_history(name, seconds)
        return time.perf_counter() - t


def flown_in(tree: Path, name: str, seconds: float) -> tuple[float, float]:
    """``flown_hour`` in a child process importing kss747 from ``tree``: wall and CPU s."""
    env = dict(os.environ, PYTHONPATH=str(tree))
    done = subprocess.run([sys.executable, "-c", CHILD, name, repr(seconds)], env=env,
                          capture_output=True, text=True, check=True)
    wall, cpu = done.stdout.split()[-2:]
    return float(wall), float(cpu)


def jsbsim_alone(name: str, seconds: float) -> float:
    t = time.perf_counter()
    plan = plans.plan_of(name, {})
    flight = Session(plan.seed)
    flight.start(plan.trim, plan.load, plan.settings)
    run = flight.fdm.run
    for _ in range(int(round(seconds / DT))):
        run()
    return time.perf_counter() - t


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=3600.0)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--names", default=",".join(SECONDS))
    ap.add_argument("--against", type=Path, help="another checkout to compare with")
    args = ap.parse_args()
    print(f"load average before: {os.getloadavg()}")
    if args.against:
        print(f"{'scenario':12s} {'ours s':>8s} {'x real':>7s} {'theirs s':>8s} {'x real':>7s} "
              f"{'speed-up':>8s} {'CPU: ours':>10s} {'theirs':>7s} {'speed-up':>8s}"
              f"   (theirs: {args.against})")
    else:
        print(f"{'scenario':12s} {'flown s':>8s} {'x real':>7s} {'alone s':>8s} {'x real':>7s} "
              f"{'ratio':>6s}")
    for name in args.names.split(","):
        if args.against:
            runs = [(flown_in(HERE, name, args.seconds), flown_in(args.against, name,
                                                                   args.seconds))
                    for _ in range(args.repeats)]
            (a, ca), (b, cb) = ([statistics.median(r[i][j] for r in runs) for j in (0, 1)]
                                for i in (0, 1))
            print(f"{name:12s} {a:8.2f} {args.seconds / a:6.0f}x {b:8.2f} "
                  f"{args.seconds / b:6.0f}x {b / a:8.2f} {ca:10.2f} {cb:7.2f} {cb / ca:8.2f}",
                  flush=True)
            continue
        ours, alone = [], []
        for _ in range(args.repeats):
            ours.append(flown_hour(name, args.seconds))
            alone.append(jsbsim_alone(name, args.seconds))
        a, b = statistics.median(ours), statistics.median(alone)
        print(f"{name:12s} {a:8.2f} {args.seconds / a:6.0f}x {b:8.2f} {args.seconds / b:6.0f}x "
              f"{b / a:6.2f}", flush=True)
    print(f"load average after: {os.getloadavg()}")


if __name__ == "__main__":
    main()
