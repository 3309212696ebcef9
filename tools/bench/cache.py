"""Benchmark: a flown flight's cache entry, format 1 (``np.savez``, stored) against format 2
(``kss747.aircraft.cache``: byte planes, deflate level 1) - its size, the time to write it and
the time to read it back (a hit: the bounded reader, the checks, the history).

    python tools/bench/cache.py [--scenario takeoff] [--seconds 3600] [--repeats 5]

Flies the scenario once (no cache), then encodes and reads each format ``--repeats`` times in
a temporary cache; prints sizes, medians and the load average. Not a test: the machine is
shared and noisy (the ratio of the two formats, measured in one run, is the figure).
"""
from __future__ import annotations

import argparse
import io
import json
import os
import statistics
import tempfile
import time

import numpy as np

from kss747.aircraft import cache, flown
from sigma2 import files


def format_1(key: str, h) -> bytes:
    """The entry as format 1 wrote it: every array as it is, ``np.savez`` (stored)."""
    arrays = {"t": h.t, "key": np.array(key), "meta": np.array(json.dumps(dict(h.meta)))}
    for group in ("si", "discretes", "aircraft"):
        arrays.update({f"{group}/{k}": v for k, v in getattr(h, group).items()})
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    return buffer.getvalue()


def timed(repeats: int, work) -> float:
    """s: the median wall time of ``work()``."""
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        work()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="takeoff")
    ap.add_argument("--seconds", type=float, default=3600.0)
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    print(f"load average before: {os.getloadavg()}")
    h = flown.flown_history(args.scenario, args.seconds, use_cache=False)
    key = h.meta["cache_key"]
    name = cache.path_for(key).name
    print(f"{args.scenario}, {args.seconds:g} s ({h.frames} frames): {len(h.aircraft)} aircraft "
          f"channels; medians of {args.repeats}")
    with tempfile.TemporaryDirectory() as where:
        for label, encode in (("format 1 (np.savez)", format_1), ("format 2", cache.encode_entry)):
            data = encode(key, h)
            write = timed(args.repeats, lambda: files.write_cache_entry(
                where, name, encode(key, h)))
            read = timed(args.repeats, lambda: cache._history(
                name, key, files.read_cache_entry(where, name, cache.FILE_LIMIT), h.frames))
            print(f"{label:20s}: {len(data) / 1e6:6.2f} MB, written in {write:.2f} s, "
                  f"read in {read:.2f} s")
    print(f"load average after: {os.getloadavg()}")


if __name__ == "__main__":
    main()
