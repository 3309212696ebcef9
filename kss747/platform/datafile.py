"""The JSON data files (a geometry, Table 1): read as untrusted input, checked field by field.

A data file is at most ``DATA_LIMIT`` bytes of UTF-8 JSON, nested at most ``MAX_DEPTH`` deep,
with integers of at most ``MAX_DIGITS`` digits and no NaN/Infinity. Every problem found in the
structure is reported, one located line each (``file: field: problem``), in one GeometryError.
Keys starting with ``_`` are comments. This module also writes geometry files and holds the
packaged KSS B-747 base.
"""
from __future__ import annotations

import json
import math
from importlib import resources
from pathlib import Path
from typing import Any

from kss747 import checks
from kss747.errors import GeometryError
from kss747.outputs import write_file
from sigma2.errors import SourceError
from sigma2.files import read_text

from .geometry import Geometry

DATA_LIMIT = 1 << 20
"""bytes: largest geometry or Table-1 file read (the packaged ones are about 2 KB)."""
MAX_DEPTH = 16
"""levels of JSON arrays and objects a data file may nest (notes included)."""
MAX_DIGITS = 20
"""digits an integer in a data file may have."""
MAX_LENGTH = 1000.0
"""m: largest magnitude of a joint coordinate, height or leg length in a geometry file."""
MAX_SPEED = 1000.0
"""m/s: largest leg speed limit in a geometry file."""

DEFAULT_GEOMETRY = "kss747_base.json"
"""The packaged geometry, in ``kss747/data/``: the base fitted by ``tools/fit_platform.py``."""
REQUIRED = ("base_joints", "platform_joints", "neutral_height", "leg_min", "leg_max",
            "leg_speed_max")
UNITS = {"length": "m", "speed": "m/s"}


class _Refused(ValueError):
    """A JSON value the data-file format does not allow (raised from the parser's hooks)."""


def _parse_int(text: str) -> int:
    digits = len(text.lstrip("-"))
    if digits > MAX_DIGITS:
        raise _Refused(f"an integer of {digits} digits (at most {MAX_DIGITS})")
    return int(text)


def _parse_constant(text: str) -> None:
    raise _Refused(f"{text} is not a number in JSON")


def _too_deep(data: Any) -> bool:
    """Whether ``data`` nests arrays/objects deeper than MAX_DEPTH (checked without recursion)."""
    level = [data]
    for _ in range(MAX_DEPTH):
        level = [v for x in level if isinstance(x, (list, dict))
                 for v in (x.values() if isinstance(x, dict) else x)]
    return any(isinstance(x, (list, dict)) for x in level)


def read_json(path: str | Path | None, packaged: str, what: str) -> tuple[Any, str]:
    """The parsed JSON of ``path`` (``None``: ``kss747/data/<packaged>``) and the name to report
    it by; an unreadable, oversized or invalid file raises GeometryError naming it."""
    where = f"kss747/data/{packaged}" if path is None else checks.path(path, what)
    try:
        if path is None:                      # (the package's own file: read the same way)
            with resources.as_file(resources.files("kss747").joinpath("data", packaged)) as f:
                text = read_text(str(f), DATA_LIMIT, what)
        else:
            text = read_text(where, DATA_LIMIT, what)
    except SourceError as exc:
        raise GeometryError(str(exc)) from None
    try:
        data = json.loads(text, parse_int=_parse_int, parse_constant=_parse_constant)
    except json.JSONDecodeError as exc:
        raise GeometryError(f"{where}: not valid JSON ({exc})") from None
    except _Refused as exc:
        raise GeometryError(f"{where}: not a {what}: {exc}") from None
    except RecursionError:
        deep = True
    else:
        deep = _too_deep(data)
    if deep:
        raise GeometryError(f"{where}: not a {what}: nested deeper than {MAX_DEPTH} levels")
    return data, where


def refuse(where: str, problems: list[str]) -> None:
    """Raise one GeometryError with a ``where: problem`` line per problem, if there are any."""
    if problems:
        raise GeometryError("\n".join(f"{where}: {p}" for p in problems))


def number(value: Any, field: str, problems: list[str], low: float, high: float,
           unit: str, null_ok: bool = False) -> float | None:
    """``value`` as a float if it is a JSON number within [low, high] (or null, if allowed);
    else a problem naming ``field`` is added and None returned."""
    if value is None and null_ok:
        return math.inf
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        problems.append(f"{field}: expected a number, got {json.dumps(value)[:40]}")
    elif not low <= value <= high:
        u = f" {unit}" if unit else ""
        problems.append(f"{field}: {value:g}{u} is outside {low:g} .. {high:g}{u}")
    else:
        return float(value)
    return None


def numbers(value: Any, field: str, problems: list[str], shape: tuple[int, ...], low: float,
            high: float, unit: str, null_ok: bool = False) -> list | None:
    """A nested list of ``shape`` of numbers as ``number`` checks them, or None after adding one
    problem for the field: its first bad entry, and how many more there are."""
    bad: list[str] = []
    out = _nested(value, field, bad, shape, low, high, unit, null_ok)
    if bad:
        more = f" (and {len(bad) - 1} more)" if len(bad) > 1 else ""
        problems.append(bad[0] + more)
    return out


def _nested(value: Any, field: str, bad: list[str], shape: tuple[int, ...], low: float,
            high: float, unit: str, null_ok: bool) -> list | None:
    if not isinstance(value, list) or len(value) != shape[0]:
        got = f"{len(value)} entries" if isinstance(value, list) else json.dumps(value)[:40]
        inner = f" lists of {shape[1]}" if len(shape) > 1 else ""
        bad.append(f"{field}: expected a list of {shape[0]}{inner} numbers, got {got}")
        return None
    count = len(bad)
    out = [_nested(v, f"{field}[{i}]", bad, shape[1:], low, high, unit, null_ok)
           if len(shape) > 1 else number(v, f"{field}[{i}]", bad, low, high, unit, null_ok)
           for i, v in enumerate(value)]
    return out if len(bad) == count else None


def unknown_keys(d: dict, known: set[str], problems: list[str]) -> None:
    """A problem for each key neither ``known`` nor a ``_comment``."""
    problems += [f"unknown key {k!r}" for k in d if k not in known and not str(k).startswith("_")]


def geometry_from_dict(d: Any, where: str = "geometry") -> Geometry:
    """Build from the data-file form; every problem is reported in one GeometryError."""
    if not isinstance(d, dict):
        refuse(where, ["expected a JSON object at the top level"])
    problems: list[str] = []
    unknown_keys(d, {*REQUIRED, "units", "name", "notes"}, problems)
    missing = [k for k in REQUIRED if k not in d]
    if missing:
        problems.append(f"missing key(s) {', '.join(missing)}")
    if d.get("units", UNITS) != UNITS:
        problems.append(f"units: must be {UNITS!r}, got {json.dumps(d['units'])[:60]}")
    for key in ("base_joints", "platform_joints"):
        if key in d:
            numbers(d[key], key, problems, (6, 3), -MAX_LENGTH, MAX_LENGTH, "m")
    for key in ("neutral_height", "leg_min", "leg_max"):
        if key in d:
            number(d[key], key, problems, -MAX_LENGTH, MAX_LENGTH, "m")
    if "leg_speed_max" in d:
        number(d["leg_speed_max"], "leg_speed_max", problems, 0.0, MAX_SPEED, "m/s")
    for key, kind, what in (("name", str, "a string"), ("notes", dict, "an object")):
        if key in d and not isinstance(d[key], kind):
            problems.append(f"{key}: expected {what}, got {json.dumps(d[key])[:40]}")
    refuse(where, problems)
    try:
        return Geometry(**{k: d[k] for k in REQUIRED}, name=d.get("name", ""),
                        notes=d.get("notes", {}))
    except GeometryError as exc:
        raise GeometryError(f"{where}: {exc}") from None


def load_geometry(path: str | Path | None = None) -> Geometry:
    """Read a geometry data file (JSON); ``None`` reads the packaged KSS B-747 base."""
    data, where = read_json(path, DEFAULT_GEOMETRY, "geometry file")
    return geometry_from_dict(data, where)


def save_geometry(geometry: Geometry, path: str | Path) -> None:
    """Write ``geometry`` as a data file readable by ``load_geometry`` (OutputError if it
    cannot be; an old file is then left as it was)."""
    write_file(path, json.dumps(geometry.to_dict(), indent=2) + "\n")


_default: Geometry | None = None


def default_geometry() -> Geometry:
    """The packaged KSS B-747 base (``kss747/data/kss747_base.json``), read once."""
    global _default
    if _default is None:
        _default = load_geometry()
    return _default


def geometry_or_default(geometry: Geometry | None) -> Geometry:
    """``geometry`` if it is a ``Geometry``, ``default_geometry()`` if None; anything else is a
    ``Kss747ArgumentTypeError`` (``kss747.checks``)."""
    return checks.optional(geometry, checks.instance, Geometry, "geometry") or default_geometry()
