"""Benchmark: the KSS frame loop on the fast path, and a whole flight through ``fly``.

    python tools/bench/kss_mips.py [--seconds 3600] [--repeats 5] [--compile] [--json]

Flies the fixed kinematic scenario ``aileron-step`` (``kss_frames.SCENARIO``) for ``--seconds``
of flight (20 frames per second) and prints, as medians of ``--repeats`` runs after a warm-up:

- emulation: the frame loop alone (``run_frames`` exactly as ``fly`` calls it, the input
  words prepared beforehand: interpreted, then translated by ``sigma2.translate``, as
  ``sigma2.tiers`` decides): emulated instructions/s
  (wall and thread CPU), frames/s and wall time per flight-hour; and the same flight on the
  compiled interpreter alone (``fast.run_interpreted``), for comparison;
- ``fly``: the same flight end to end through ``kss747.harness.fly`` (input history, encoding,
  emulation, conversion to SI, leg lengths, limit check) and its non-emulation part (``fly``
  minus the emulation median), in wall time and in this process's CPU time (which stays
  meaningful when other processes share the cores);
- the first call of this process (numba's on-disk cache loaded, or compiled if stale; the KSS
  translation loaded from its disk cache, or compiled) and, with ``--compile``, compilations
  from scratch in a subprocess with empty numba and translation caches.

Not a test: the machines are shared and noisy, so quote medians measured in one run.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

from kss_frames import SCENARIO, FrameLoop, machine_description
from sigma2.state import MAX_BUDGET

FLIGHT_HOUR_FRAMES = 72_000
COMPILE_SNIPPET = ("import time; t = time.perf_counter(); from sigma2 import Machine; "
                   "m = Machine(); m.mem[0] = 0x4800; m.run(max_instructions=10); "
                   "print(time.perf_counter() - t); from kss_frames import FrameLoop; "
                   "loop = FrameLoop(seconds=10.0); t = time.perf_counter(); "
                   "loop.run(translate_after=0); print(time.perf_counter() - t)")


def compile_seconds() -> tuple[float, float]:
    """In a fresh interpreter with empty numba and translation caches: the wall time of a
    first fast run (numba compiles the interpreter), then of a first KSS flight of 200
    frames translated from its first instruction (numba compiles the translator's driver,
    LLVM the KSS code)."""
    with tempfile.TemporaryDirectory() as cache:
        path = [os.path.dirname(os.path.abspath(__file__)), os.environ.get("PYTHONPATH", "")]
        env = dict(os.environ, NUMBA_CACHE_DIR=cache, SIGMA2_TRANSLATE_DIR=cache,
                   PYTHONPATH=os.pathsep.join(filter(None, path)))
        out = subprocess.run([sys.executable, "-c", COMPILE_SNIPPET], env=env, check=True,
                             capture_output=True, text=True).stdout
    interpreter, translation = out.split()[-2:]
    return float(interpreter), float(translation)


def measure(seconds: float, repeats: int, compile_too: bool) -> dict:
    from kss747 import harness
    from sigma2 import fast
    start = time.perf_counter()
    loop = FrameLoop(SCENARIO, seconds)
    prepare_s = time.perf_counter() - start
    first = loop.run()               # numba: load its cache (or compile); the KSS translation
    source = "numba cache" if fast.LOOPS[False].stats.cache_hits else "compiled"
    loop.run()                                         # warm-up
    runs = [loop.run() for _ in range(repeats)]
    interpreted = [loop.run(translate_after=MAX_BUDGET) for _ in range(repeats)]
    flights, flight_cpus = [], []
    for _ in range(repeats):
        start, cpu = time.perf_counter(), time.process_time()
        harness.fly(SCENARIO, seconds)
        flights.append(time.perf_counter() - start)
        flight_cpus.append(time.process_time() - cpu)
    wall = statistics.median(r.wall_s for r in runs)
    cpu = statistics.median(r.cpu_s for r in runs)
    fly_s, fly_cpu = statistics.median(flights), statistics.median(flight_cpus)
    per_hour = FLIGHT_HOUR_FRAMES / loop.frames
    return {
        "scenario": SCENARIO, "seconds": seconds, "frames": loop.frames, "repeats": repeats,
        "instructions": runs[0].instructions,
        "instructions_per_frame": runs[0].instructions / loop.frames,
        "emulation": {
            "wall_s": wall, "cpu_s": cpu,
            "mips": statistics.median(r.rate for r in runs) / 1e6,
            "cpu_mips": statistics.median(r.cpu_rate for r in runs) / 1e6,
            "frames_per_s": loop.frames / wall,
            "wall_s_per_flight_hour": wall * per_hour,
        },
        "interpreter": {
            "wall_s": statistics.median(r.wall_s for r in interpreted),
            "mips": statistics.median(r.rate for r in interpreted) / 1e6,
        },
        "fly": {"wall_s": fly_s, "wall_s_per_flight_hour": fly_s * per_hour,
                "non_emulation_s": fly_s - wall, "cpu_s": fly_cpu,
                "non_emulation_cpu_s": fly_cpu - cpu},
        "first_call": {"wall_s": first.wall_s, "from": source},
        "compile_s": compile_seconds() if compile_too else None,
        "input_preparation_s": prepare_s,
        "machine": machine_description(),
    }


def report(r: dict) -> str:
    e, f = r["emulation"], r["fly"]
    lines = [
        f"scenario {r['scenario']}, {r['seconds']:g} s = {r['frames']} frames, "
        f"{r['instructions_per_frame']:.1f} instructions/frame; medians of {r['repeats']}",
        f"emulation (run_frames): {e['mips']:7.1f} M instructions/s wall "
        f"({e['cpu_mips']:.1f} M/s thread CPU), {e['frames_per_s']:,.0f} frames/s, "
        f"{e['wall_s_per_flight_hour']:.3f} s per flight-hour",
        f"the same, interpreted : {r['interpreter']['mips']:7.1f} M instructions/s wall "
        f"(fast.run_interpreted, no translation)",
        f"fly end to end        : {f['wall_s']:.3f} s ({f['wall_s_per_flight_hour']:.3f} s per "
        f"flight-hour), of which not emulation {f['non_emulation_s']:.3f} s",
        f"fly, process CPU time : {f['cpu_s']:.3f} s, of which not emulation "
        f"{f['non_emulation_cpu_s']:.3f} s",
        f"first call            : {r['first_call']['wall_s']:.2f} s "
        f"({r['first_call']['from']})",
    ]
    if r["compile_s"] is not None:
        interpreter, translation = r["compile_s"]
        lines.append(f"compile from scratch  : {interpreter:.1f} s the interpreter, then "
                     f"{translation:.1f} s a first 200-frame KSS flight translated (driver + LLVM)")
    m = r["machine"]
    lines.append(f"machine: {m['nproc']} x {m['cpu']}, load average {m['load_average']}")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=3600.0,
                        help="flight seconds per run (default 3600: one flight-hour)")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--compile", action="store_true",
                        help="also time a compilation from scratch (subprocess, empty cache)")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    args = parser.parse_args()
    if args.repeats < 1 or not args.seconds > 0:
        parser.error("--repeats must be >= 1 and --seconds > 0")
    result = measure(args.seconds, args.repeats, args.compile)
    print(json.dumps(result, indent=2) if args.json else report(result))


if __name__ == "__main__":
    main()
