"""Benchmark: the work ``fly`` adds for the base (docs/motion-base.md#achieved):
``kss747.achieved.of_words`` (the actuator words to lengths, the six actuators integrated with their
limits, the forward kinematics, twist, specific force and rates of every frame) on a flight-hour of
the fixed kinematic scenario ``aileron-step`` (72,000 frames, flown once beforehand).

    python tools/bench/achieved_motion.py [--seconds 3600] [--repeats 5]

Prints the medians of ``--repeats`` runs after a warm-up, wall and process CPU time (the CPU
time stays meaningful when other processes share the cores). Not a test.
"""
from __future__ import annotations

import argparse
import os
import statistics
import time


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=3600.0)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    from kss747 import achieved, base, harness
    flight = harness.fly("aileron-step", args.seconds)
    image = harness.build_image()
    achieved.of_words(flight.words, image, flight.geometry)          # warm-up (numba cache)
    walls, cpus, legs = [], [], []
    for _ in range(args.repeats):
        start, cpu = time.perf_counter(), time.process_time()
        actuator, _ = achieved.of_words(flight.words, image, flight.geometry)
        walls.append(time.perf_counter() - start)
        cpus.append(time.process_time() - cpu)
        cpu = time.process_time()
        base.respond(actuator, base.actuator(flight.geometry), actuator[0])
        legs.append(time.process_time() - cpu)
    print(f"aileron-step, {flight.frames} frames: achieved.of_words median "
          f"{statistics.median(walls):.3f} s wall, {statistics.median(cpus):.3f} s CPU "
          f"(of which the actuators {statistics.median(legs):.3f} s CPU); medians of "
          f"{args.repeats}; load average {', '.join(f'{x:.1f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
