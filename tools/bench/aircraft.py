"""Real-time factor of every flown scenario from an empty cache, beside JSBSim alone.

    python tools/bench/aircraft.py [--seconds 3600] [--repeats 3] [--names takeoff,roll]

Per scenario and repeat, alternating: (a) ``kss747.aircraft.fly(name, seconds)`` into a fresh
temporary ``KSS747_CACHE`` (load, trim, the pilots and the frame sums inside JSBSim, the reads
once a frame, the history, the cache file written); (b) JSBSim alone: the same aircraft
loaded, trimmed and started the same way, then stepped ``seconds`` x 120 times with nothing
else (no pilots, no recorder, no reads). Prints the medians of the wall times, the real-time
factors (flight seconds per wall second) and (a)/(b), with the load average before and after:
the machine is shared, so the ratio is the figure to compare across runs.
"""
from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time

from kss747.aircraft import SECONDS, flown
from kss747.aircraft.model import DT, Flight


def flown_hour(name: str, seconds: float) -> float:
    with tempfile.TemporaryDirectory() as cache:
        os.environ["KSS747_CACHE"] = cache
        t = time.perf_counter()
        flown.fly(name, seconds)
        return time.perf_counter() - t


def jsbsim_alone(name: str, seconds: float) -> float:
    t = time.perf_counter()
    plan = flown._plan(name, {})
    flight = Flight(plan.seed)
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
    args = ap.parse_args()
    print(f"load average before: {os.getloadavg()}")
    print(f"{'scenario':12s} {'flown s':>8s} {'x real':>7s} {'alone s':>8s} {'x real':>7s} "
          f"{'ratio':>6s}")
    for name in args.names.split(","):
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
