"""Every output bit of ``kss747.harness.fly``: record them, or compare them with a record.

    python tools/bench/fly_outputs.py --save FILE.npz      # record (e.g. on main, before a change)
    python tools/bench/fly_outputs.py --compare FILE.npz   # fly again, compare byte for byte

Flies every catalog scenario (``kss747.catalog``): the kinematic ones for 0.05, 1, 7.3, 60 and
600 s (whole 50 ms frames), the flown ones (JSBSim's B747, from the aircraft cache, flown and
cached on a miss) for one frame, 5 s and the length their script is written for
(``kss747.aircraft.SECONDS``); then a flight-hour of ``aileron-step`` and of ``turbulence``
(the benchmark's flights), ``rest`` on the reference interpreter (0.5 s), ``surge-step`` with
``saturate=True`` and ``liftoff`` with ``profile=True`` (1 s each).

Every attribute of every ``Flight`` is walked recursively (dataclasses field by field, dicts key
by key, tuples and lists item by item: ``words``, ``si``, ``inputs_si``, ``input_words``,
``discretes``, ``legs``, the ``limits`` report with its violations, ``counts``, ``saturated``,
``memory``, the ``history`` with its aircraft arrays and meta, ``geometry``, ``profile``, ...);
each array is stored under its path, a tuple of records (the violations) column by column
(one array per field, with the set of its Python types), each other value (str, number, None)
as the 0-d array of its ``repr`` (with its type), so a changed type or value is a difference.
``--compare`` checks that both records hold the same paths and, for each, the same dtype, shape
and bytes (``np.array_equal`` on the raw bytes, so NaNs in the same places compare equal and
-0.0 differs from 0.0); it prints every difference and exits 1 if there is any, else how many
arrays were compared. The properties ``poses`` and ``cab_specific_force`` are recorded too.
Not a test: a tool for proving that an optimisation changes no output (about 0.6 GB, 10 s).
"""
from __future__ import annotations

import argparse
import dataclasses
import sys
import time

import numpy as np

from kss747 import catalog, harness
from kss747.aircraft import SECONDS

KINEMATIC_SECONDS = (0.05, 1.0, 7.3, 60.0, 600.0)
FLOWN_SECONDS = (0.05, 5.0)
HOUR = 3600.0


def flights():
    """(label, scenario, seconds, fly options) of every recorded flight."""
    runs = []
    for name, sc in catalog.scenarios().items():
        if sc.kind == "flown":
            for s in (*FLOWN_SECONDS, SECONDS[name]):
                runs.append((f"{name}@{s:g}", name, s, {}))
        else:
            for s in KINEMATIC_SECONDS:
                runs.append((f"{name}@{s:g}", name, s, {}))
    runs += [(f"aileron-step@{HOUR:g}", "aileron-step", HOUR, {}),
             (f"turbulence@{HOUR:g}", "turbulence", HOUR, {}),
             ("rest@0.5,reference", "rest", 0.5, {"fast": False}),
             ("surge-step@1,saturate", "surge-step", 1.0, {"saturate": True}),
             ("liftoff@1,profile", "liftoff", 1.0, {"profile": True})]
    return runs


def flatten(value, path: str, out: dict) -> None:
    """Every array under ``value`` into ``out[path/...]``; other leaves as repr strings."""
    if isinstance(value, np.ndarray):
        out[path] = value
    elif dataclasses.is_dataclass(value) and not isinstance(value, type):
        out[path + "#type"] = np.array(type(value).__qualname__)
        for f in dataclasses.fields(value):
            flatten(getattr(value, f.name), f"{path}/{f.name}", out)
    elif isinstance(value, dict) or hasattr(value, "keys") and hasattr(value, "items"):
        out[path + "#keys"] = np.array(repr(list(value.keys())))
        for k, v in value.items():
            flatten(v, f"{path}/{k}", out)
    elif _records(value):
        out[path + "#records"] = np.array(f"{type(value).__name__} {len(value)} "
                                          f"{type(value[0]).__qualname__}")
        for f in dataclasses.fields(value[0]):
            column = [getattr(v, f.name) for v in value]
            out[f"{path}/*/{f.name}#types"] = np.array(repr(sorted({type(x).__name__
                                                                     for x in column})))
            out[f"{path}/*/{f.name}"] = np.array(column)
    elif isinstance(value, (tuple, list)):
        out[path + "#len"] = np.array(f"{type(value).__name__} {len(value)}")
        for i, v in enumerate(value):
            flatten(v, f"{path}/{i}", out)
    else:
        out[path] = np.array(f"{type(value).__name__} {value!r}")


def _records(value) -> bool:
    """A non-empty tuple or list of dataclasses of one type with str / int / float fields
    (the limit report's violations): stored column by column."""
    if not isinstance(value, (tuple, list)) or not value:
        return False
    kind = type(value[0])
    return (dataclasses.is_dataclass(kind) and all(type(v) is kind for v in value)
            and all(type(getattr(v, f.name)) in (str, int, float)
                    for v in value for f in dataclasses.fields(kind)))


def record() -> dict[str, np.ndarray]:
    """Fly every flight; every array of every Flight by path."""
    out: dict[str, np.ndarray] = {}
    for label, name, seconds, options in flights():
        start = time.perf_counter()
        flight = harness.fly(name, seconds, **options)
        flatten(flight, label, out)
        flatten(flight.poses, f"{label}/.poses", out)
        flatten(flight.cab_specific_force, f"{label}/.cab_specific_force", out)
        print(f"{label:32s} {flight.frames:6d} frames {time.perf_counter() - start:6.2f} s",
              file=sys.stderr)
    return out


def same(a: np.ndarray, b: np.ndarray) -> bool:
    """Same dtype, shape and bytes."""
    return (a.dtype == b.dtype and a.shape == b.shape
            and np.array_equal(np.ascontiguousarray(a).view(np.uint8).ravel(),
                               np.ascontiguousarray(b).view(np.uint8).ravel()))


def compare(path: str, now: dict[str, np.ndarray]) -> int:
    """Print every difference between the record at ``path`` and ``now``; the exit status."""
    differences = 0
    with np.load(path, allow_pickle=False) as z:
        before = set(z.files)
        for key in sorted(before - set(now)):
            print(f"only in {path}: {key}")
            differences += 1
        for key in sorted(set(now) - before):
            print(f"only now: {key}")
            differences += 1
        for key in sorted(before & set(now)):
            a, b = z[key], now[key]
            if not same(a, b):
                differences += 1
                detail = f"{a.dtype}{a.shape} -> {b.dtype}{b.shape}"
                if a.shape == b.shape and a.dtype == b.dtype and a.size:
                    bad = np.flatnonzero(a.view(np.uint8).ravel() != b.view(np.uint8).ravel())
                    detail += f", {bad.size} bytes differ, first at byte {bad[0]}"
                print(f"differs: {key}: {detail}")
        compared = len(before & set(now))
    print(f"{compared} arrays compared, {differences} difference(s)")
    return 1 if differences else 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    mode = parser.add_mutually_exclusive_group(required=True)
    mode.add_argument("--save", metavar="FILE", help="record every output array in FILE (.npz)")
    mode.add_argument("--compare", metavar="FILE", help="compare with the record in FILE")
    args = parser.parse_args()
    now = record()
    if args.compare:
        return compare(args.compare, now)
    np.savez(args.save, **now)
    print(f"{len(now)} arrays saved in {args.save}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
