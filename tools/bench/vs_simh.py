"""Benchmark: our KSS frame loop against SIMH's Honeywell 316, side by side in one run.

    python tools/bench/vs_simh.py [--repeats 5] [--steps 200000000] [--frames 72000] [--json]

The peer is ``h316`` of Debian's ``simh`` package (``sudo apt-get install simh``; without it
this prints how to install it and exits with status 1). It runs a fixed-point kernel for the
Honeywell 316 written here in the shape of the KSS arithmetic (LDX, LDA table+8,X, MPY, LLS 1,
ADD, STA, IRS, JMP: an indexed loop of multiply, shift, add, store; 8 passes, then LDA/STA
restart the count), deposited by a generated SIMH command file with ``set nothrottle``, run
for exactly N instructions by ``step N``; SIMH's own count is read back (``show time``). Its
rate is (N2 - N1) / (t2 - t1) over two runs of N1 = steps/20 and N2 = steps, so that start-up
cancels. Ours is the KSS frame loop (MAINMN1 + MAINMN2 + LOOKY + executive, the inputs of
``aileron-step`` written every frame, ``run_frames`` as ``fly`` calls it). The two alternate
``--repeats`` times; printed are both rates (wall clock, and CPU time: the child's user+system
time for SIMH, this thread's for ours) and the ratios, as medians.
"""
from __future__ import annotations

import argparse
import json
import re
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from kss_frames import SCENARIO, FrameLoop, machine_description

INSTALL = ("h316 (SIMH's Honeywell 316 simulator) is not installed: on Debian or Ubuntu "
           "install it with `sudo apt-get install simh`, then run this again.")

# Honeywell 316 memory-reference words (non-extend mode, sector zero): (op << 10) | address.
LDA, LDA_X, STA, ADD, MPY, IRS, JMP, LDX = 0o02, 0o22, 0o04, 0o06, 0o16, 0o12, 0o01, 0o35
LLS_1 = 0o041177                                      # long left shift by 1: 041100 | (-1 & 077)
START, COUNT, MINUS_N, K, ACC, TABLE = 0o100, 0o200, 0o201, 0o202, 0o203, 0o210
PASSES = 8


def mr(op: int, address: int) -> int:
    return (op << 10) | address


KERNEL = [mr(LDA, MINUS_N), mr(STA, COUNT),                    # START: count = -8
          mr(LDX, COUNT), mr(LDA_X, TABLE + PASSES),            # START+2: A = table[8 + count]
          mr(MPY, K), LLS_1, mr(ADD, ACC), mr(STA, ACC),        # acc += (A * K) << 1
          mr(IRS, COUNT), mr(JMP, START + 2), mr(JMP, START)]   # count += 1, skip when 0
DATA = {MINUS_N: -PASSES & 0xFFFF, K: 0o12345,
        **{TABLE + i: 1000 * i + 17 for i in range(PASSES)}}


def command_file(steps: int) -> str:
    """The SIMH commands: no throttle, the kernel and its data, P, run ``steps``, the count."""
    lines = ["set nothrottle"]
    lines += [f"d {START + i:o} {word:o}" for i, word in enumerate(KERNEL)]
    lines += [f"d {address:o} {word:o}" for address, word in DATA.items()]
    lines += [f"d P {START:o}", f"step {steps}", "show time", "exit"]
    return "\n".join(lines) + "\n"


class SimhError(RuntimeError):
    pass


def simh_run(h316: str, steps: int, directory: Path) -> tuple[float, float]:
    """(wall s, CPU s) of one ``h316`` run of ``steps`` instructions, its count checked."""
    path = directory / f"kernel-{steps}.sim"
    path.write_text(command_file(steps), encoding="ascii")
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    done = subprocess.run([h316, str(path)], capture_output=True, text=True, timeout=600,
                          stdin=subprocess.DEVNULL)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    counted = re.search(r"Time:\s*(\d+)", done.stdout)
    if not counted or int(counted.group(1)) != steps:
        raise SimhError(f"h316 did not report {steps} instructions:\n{done.stdout}{done.stderr}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def simh_rate(h316: str, steps: int, directory: Path) -> tuple[float, float]:
    """SIMH's instructions/s (wall, CPU) as the difference of a short and a long run."""
    short = max(steps // 20, 1)
    wall_1, cpu_1 = simh_run(h316, short, directory)
    wall_2, cpu_2 = simh_run(h316, steps, directory)
    return (steps - short) / (wall_2 - wall_1), (steps - short) / max(cpu_2 - cpu_1, 1e-9)


def measure(h316: str, repeats: int, steps: int, frames: int) -> dict:
    loop = FrameLoop(SCENARIO, frames * 0.05)
    loop.run()                             # numba cache / compile, the translation, warm-up
    simh, ours = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(repeats):
            simh.append(simh_rate(h316, steps, Path(tmp)))
            ours.append(loop.run())
    simh_wall = statistics.median(w for w, _ in simh)
    simh_cpu = statistics.median(c for _, c in simh)
    ours_wall = statistics.median(r.rate for r in ours)
    ours_cpu = statistics.median(r.cpu_rate for r in ours)
    return {
        "repeats": repeats, "simh_steps": steps, "frames": frames,
        "ours_instructions_per_run": ours[0].instructions,
        "simh_mips": simh_wall / 1e6, "simh_cpu_mips": simh_cpu / 1e6,
        "ours_mips": ours_wall / 1e6, "ours_cpu_mips": ours_cpu / 1e6,
        "ratio": ours_wall / simh_wall, "cpu_ratio": ours_cpu / simh_cpu,
        "ratios_per_pair": [o.rate / s[0] for o, s in zip(ours, simh)],
        "machine": machine_description(),
    }


def report(r: dict) -> str:
    m = r["machine"]
    return "\n".join([
        f"medians of {r['repeats']} alternating pairs; machine: {m['nproc']} x {m['cpu']}, "
        f"load average {m['load_average']}",
        f"SIMH h316 kernel      : {r['simh_mips']:7.1f} M instructions/s wall, "
        f"{r['simh_cpu_mips']:7.1f} M/s CPU   (step {r['simh_steps']:,})",
        f"ours, KSS frame loop  : {r['ours_mips']:7.1f} M instructions/s wall, "
        f"{r['ours_cpu_mips']:7.1f} M/s CPU   ({r['frames']:,} frames)",
        f"ours / SIMH           : {r['ratio']:7.2f} wall, {r['cpu_ratio']:.2f} CPU",
    ])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--steps", type=int, default=200_000_000,
                        help="SIMH instructions of the long run (the short one is 1/20)")
    parser.add_argument("--frames", type=int, default=72_000,
                        help="KSS frames per run (default 72,000: a flight-hour)")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    args = parser.parse_args()
    if args.repeats < 1 or args.steps < 20 or args.frames < 1:
        parser.error("--repeats >= 1, --steps >= 20 and --frames >= 1")
    h316 = shutil.which("h316")
    if h316 is None:
        print(INSTALL, file=sys.stderr)
        sys.exit(1)
    try:
        result = measure(h316, args.repeats, args.steps, args.frames)
    except (SimhError, subprocess.SubprocessError, OSError) as error:
        print(f"vs_simh: {error}", file=sys.stderr)
        sys.exit(1)
    print(json.dumps(result, indent=2) if args.json else report(result))


if __name__ == "__main__":
    main()
