"""Benchmark: what the per-address profile costs a flight-hour, profiled against unprofiled.

    python tools/bench/profiled_hour.py [--seconds 3600] [--repeats 5] [--json]

Flies the fixed kinematic scenario ``aileron-step`` (``kss_frames.SCENARIO``) for ``--seconds``
of flight, with and without ``Machine.enable_profile`` (what ``kss747 sweep``, ``timing`` and
``audit`` fly: the audit's columns need the per-address events), and prints, as medians of
``--repeats`` runs after a warm-up of each:

- emulation: the frame loop alone (``kss_frames.FrameLoop.run``, ``run_frames`` as ``fly``
  calls it, the tiers as ``sigma2.tiers`` decides), in thread CPU seconds per flight-hour;
- ``fly``: ``kss747.harness.fly`` end to end, in this process's CPU seconds per flight-hour,
  and the engine that flew it (``Flight.interpreter``);

and the ratios profiled / unprofiled. Not a test: the machines are shared and noisy, so quote
medians measured in one run, with the load it prints.
"""
from __future__ import annotations

import argparse
import json
import statistics
import time

from kss747 import harness
from kss_frames import SCENARIO, FrameLoop, machine_description


def measure(seconds: float, repeats: int) -> dict:
    loop = FrameLoop(seconds=seconds)
    hours = seconds / 3600.0
    result: dict = {"scenario": SCENARIO, "seconds": seconds, "repeats": repeats}
    for profile in (False, True):
        name = "profiled" if profile else "unprofiled"
        loop.run(profile=profile)                                  # warm-up: caches loaded
        emulation = statistics.median(loop.run(profile=profile).cpu_s
                                      for _ in range(repeats))
        harness.fly(SCENARIO, seconds, profile=profile)
        fly_cpu, engine = [], ""
        for _ in range(repeats):
            cpu = time.process_time()
            flight = harness.fly(SCENARIO, seconds, profile=profile)
            fly_cpu.append(time.process_time() - cpu)
            engine = flight.interpreter
        result[name] = {"emulation_cpu_s_per_hour": emulation / hours,
                        "fly_cpu_s_per_hour": statistics.median(fly_cpu) / hours,
                        "engine": engine}
    for key in ("emulation_cpu_s_per_hour", "fly_cpu_s_per_hour"):
        result[f"ratio_{key}"] = result["profiled"][key] / result["unprofiled"][key]
    result["machine"] = machine_description()
    return result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seconds", type=float, default=3600.0)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    r = measure(args.seconds, args.repeats)
    if args.json:
        print(json.dumps(r, indent=2))
        return
    print(f"scenario {r['scenario']}, {r['seconds']:g} s; CPU s per flight-hour, "
          f"medians of {r['repeats']}")
    for name in ("unprofiled", "profiled"):
        row = r[name]
        print(f"{name:10}: emulation {row['emulation_cpu_s_per_hour']:6.3f} s, "
              f"fly {row['fly_cpu_s_per_hour']:6.3f} s ({row['engine']})")
    print(f"profiled / unprofiled: emulation {r['ratio_emulation_cpu_s_per_hour']:.2f}, "
          f"fly {r['ratio_fly_cpu_s_per_hour']:.2f}")
    print(f"machine: {r['machine']['nproc']} x {r['machine']['cpu']}, "
          f"load average {r['machine']['load_average']}")


if __name__ == "__main__":
    main()
