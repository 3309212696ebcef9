"""The sweep spec (docs/sweeps.md): a TOML or JSON file, checked and expanded into ``Run``s.

``load_spec`` refuses a bad spec with one ``SpecError`` naming the file and the key
(``variants[1].constants.KX1[0]``), before any run, in this order:

1. the file: a regular file of at most ``SPEC_LIMIT`` bytes of UTF-8 (``sigma2.files``), named
   ``.toml`` or ``.json``, that its parser reads (JSON: no key twice in one object);
2. the data, in one walk before anything else looks at it (``_walk``): at most ``MAX_DEPTH``
   levels of arrays and tables (a parser that runs out of stack first is refused the same way);
   every key and string Unicode text (no lone surrogate: the table could not hold it) of at
   most ``MAX_TEXT`` characters; every integer within 64 bits;
3. the shape: known keys, tables where tables belong;
4. the count: the runs are counted from the lengths of the lists, before any is expanded, and
   refused beyond ``MAX_RUNS``;
5. the values: scenario names, durations, turbulence parameters, constants that assemble at
   their DEC scale, scale factors, variant names of at most ``MAX_NAME`` characters.
"""
from __future__ import annotations

import itertools
import json
import math
import os
import re
from dataclasses import dataclass
from typing import Any, Iterable

try:
    import tomllib
except ImportError:                     # Python 3.10: the same parser as the tomli package
    import tomli as tomllib

from kss747 import catalog, checks, cue_columns
from kss747.aircraft import turbulence
from kss747.aircraft.plans import TURBULENCE_PARAMETERS
from kss747.dec_constants import constant
from kss747.errors import Kss747Error, SpecError
from kss747.scenarios import ScenarioError, check_seconds
from sigma2 import files
from sigma2.asm.dec import DecError
from sigma2.errors import SourceError
from sigma2.text import line_column

INPUT_GROUPS = {
    "force": ("MFXWB", "MFYWB", "MFZWB"),
    "rates": ("VPR", "VHR", "VRR"),
    "accelerations": ("VPRD", "VHRD", "VRRD"),
    "bumps": ("BUMPS",),
}
"""Input scalings of a variant: a group name or one of its symbols -> factor on that signal."""
SCALABLE = {s for group in INPUT_GROUPS.values() for s in group}
TURBULENCE_KEYS = tuple(p.name for p in TURBULENCE_PARAMETERS)
TOP_KEYS = ("scenarios", "seconds", "turbulence", "variants", "cues")
VARIANT_KEYS = ("name", "constants", "scale", "seconds")

SPEC_LIMIT = 1 << 20
"""Bytes: the largest spec file read."""
MAX_RUNS = 100_000
"""The most runs a spec may expand to (counted before any is expanded)."""
MAX_DEPTH = 16
"""The deepest nesting of arrays and tables a spec may hold (the top table is level 1; a
value list of a variant's constants is level 5)."""
MAX_TEXT = 4096
"""Characters: the longest key or string of a spec (a path's length on Linux)."""
MAX_NAME = 200
"""Characters: the longest variant name."""
_INT_BITS = 63
"""An integer of a spec is within 64 bits: |i| < 2^63."""


@dataclass(frozen=True)
class Run:
    """One flight of a sweep. ``params``: the turbulence scenario's (severity, seed, model);
    ``constants``: (symbol, DEC value); ``scales``: (group or symbol, factor)."""

    index: int
    scenario: str
    seconds: float
    variant: str
    params: tuple[tuple[str, Any], ...] = ()
    constants: tuple[tuple[str, float], ...] = ()
    scales: tuple[tuple[str, float], ...] = ()
    cues: tuple = ("", ())          # the spec's [cues] columns (kss747.cue_columns)


@dataclass(frozen=True)
class Spec:
    """A checked spec: its file and its runs in order."""

    path: str
    runs: tuple[Run, ...]
    constants: tuple[str, ...]      # every constant symbol a variant patches, in spec order
    scales: tuple[str, ...]         # every scaled group / symbol, in spec order
    cues: tuple = ("", ())          # the [cues] table (kss747.cue_columns.parse)


# ------------------------------------------------------------------------------------------------
# 1-2: the file and its data
# ------------------------------------------------------------------------------------------------

_PLAIN = re.compile(r"[A-Za-z0-9_-]+")


def _key(parent: str, key: str) -> str:
    """The located name of ``key`` in the table at ``parent``: bare if it is a plain word,
    else quoted with escapes (so that a message stays one line of ASCII-safe text)."""
    name = key if _PLAIN.fullmatch(key) else json.dumps(key)
    return f"{parent}.{name}" if parent else name


def _shown(value) -> str:
    """A value for a message: its repr, cut to 60 characters."""
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _text_problem(s: str) -> str | None:
    if len(s) > MAX_TEXT:
        return f"a string of {len(s)} characters (at most {MAX_TEXT})"
    bad = next((i for i, c in enumerate(s) if 0xD800 <= ord(c) <= 0xDFFF), None)
    if bad is not None:
        return (f"not Unicode text: a lone surrogate U+{ord(s[bad]):04X} at character "
                f"{bad + 1} (UTF-8 cannot hold it)")
    return None


def _walk(path: str, value, at: str = "", depth: int = 1) -> None:
    """Step 2 of the module docstring, on the parsed data (recursion bounded by MAX_DEPTH)."""
    def fail(key: str, problem: str):
        raise SpecError(f"{path}: {key or 'the spec'}: {problem}")

    if isinstance(value, (dict, list)) and depth > MAX_DEPTH:
        fail(at, f"nested deeper than {MAX_DEPTH} levels of arrays and tables")
    if isinstance(value, dict):
        for k, v in value.items():
            problem = _text_problem(k)
            if problem:
                fail(_key(at, k[:40]), f"the key is {problem}")
            _walk(path, v, _key(at, k), depth + 1)
    elif isinstance(value, list):
        for i, v in enumerate(value):
            _walk(path, v, f"{at}[{i}]", depth + 1)
    elif isinstance(value, str):
        problem = _text_problem(value)
        if problem:
            fail(at, problem)
    elif isinstance(value, int) and not isinstance(value, bool) and (
            value.bit_length() > _INT_BITS):
        fail(at, f"an integer of {value.bit_length()} bits (a spec's integers are within 64 "
                 "bits)")


def _unique_keys(pairs: list[tuple[str, Any]]) -> dict:
    keys = [k for k, _ in pairs]
    twice = next((k for k in keys if keys.count(k) > 1), None)
    if twice is not None:
        raise _Twice(twice)
    return dict(pairs)


class _Twice(ValueError):
    """A JSON object names a key twice (JSON's parser keeps the last one silently)."""


_TOML_AT = re.compile(r"^(.*) \(at line (\d+), column (\d+)\)$", re.DOTALL)


def _parse(path: str, text: str):
    """The parsed spec; SpecError (located where the parser says) if it cannot be read."""
    deep = f"{path}: nested deeper than {MAX_DEPTH} levels of arrays and tables"
    if path.lower().endswith(".json"):
        try:
            return json.loads(text, object_pairs_hook=_unique_keys)
        except json.JSONDecodeError as exc:
            line, column = line_column(text, exc.pos)        # the one line rule
            raise SpecError(f"{path}:{line}:{column}: bad JSON: {exc.msg}") from None
        except _Twice as exc:
            raise SpecError(f"{path}: {_key('', str(exc))}: given twice in one object"
                            ) from None
        except RecursionError:
            raise SpecError(deep) from None
        except ValueError as exc:        # Python's limit on the digits of one integer
            raise SpecError(f"{path}: bad JSON: {str(exc).split('; use ')[0]}") from None
    if path.lower().endswith(".toml"):
        try:
            return tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            m = _TOML_AT.match(str(exc))
            where = f"{path}:{m.group(2)}:{m.group(3)}" if m else path
            raise SpecError(f"{where}: bad TOML: {m.group(1) if m else exc}") from None
        except RecursionError:
            raise SpecError(deep) from None
        except ValueError as exc:        # Python's limit on the digits of one integer
            raise SpecError(f"{path}: bad TOML: {str(exc).split('; use ')[0]}") from None
    raise SpecError(f"{path}: a spec is a .toml or .json file")


def _read(path: str) -> dict:
    """Steps 1 and 2: the spec's data, a table."""
    try:
        text = files.read_text(path, SPEC_LIMIT, "the spec")
    except SourceError as exc:
        raise SpecError(str(exc)) from None
    spec = _parse(path, text)
    _walk(path, spec)
    if not isinstance(spec, dict):
        raise SpecError(f"{path}: the spec must be a table (a JSON object)")
    return spec


# ------------------------------------------------------------------------------------------------
# 3-5: shape, count, values
# ------------------------------------------------------------------------------------------------

class _Where:
    """Builds located SpecErrors: ``FILE: key.path: problem``."""

    def __init__(self, path: str):
        self.path = path

    def fail(self, key: str, problem: str):
        raise SpecError(f"{self.path}: {key}: {problem}")

    def table(self, value, key: str, known: Iterable[str] | None = None) -> dict:
        """``value``, a table whose keys are all ``known`` (None: any keys)."""
        if not isinstance(value, dict):
            self.fail(key or "the spec", f"expected a table, got {_shown(value)}")
        unknown = sorted(set(value) - set(known)) if known is not None else []
        if unknown:
            self.fail(_key(key, unknown[0]), f"unknown key (known: {', '.join(known)})")
        return value

    def items(self, value, key: str) -> list[tuple[str, Any]]:
        """A value, or each value of a list (a sweep axis), with its located key."""
        if not isinstance(value, list):
            return [(key, value)]
        if not value:
            self.fail(key, "an empty list")
        return [(f"{key}[{i}]", v) for i, v in enumerate(value)]

    def number(self, value, key: str, low: float = -math.inf, high: float = math.inf) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not (
                math.isfinite(value) and low <= value <= high):
            self.fail(key, f"expected a finite number in [{low:g}, {high:g}], "
                           f"got {_shown(value)}")
        return float(value)


def _length(value) -> int:
    """How many values a spec value stands for: a list its items, anything else one."""
    return len(value) if isinstance(value, list) else 1


def _count(where: _Where, spec: dict, names: list, variants: list) -> None:
    """Step 4: refuse a spec of more than MAX_RUNS runs, from the lengths of its lists (at the
    first variant that is too many alone, else at ``variants``)."""
    turbulent = math.prod(_length(v) for v in spec.get("turbulence", {}).values())
    per_name = sum(turbulent if n == "turbulence" else 1 for n in names)
    per_variant = [
        math.prod(_length(x) for key in ("constants", "scale") for x in v.get(key, {}).values())
        * _length(v.get("seconds", spec.get("seconds"))) for v in variants]
    runs = per_name * sum(per_variant)
    if runs > MAX_RUNS:
        alone = next((i for i, n in enumerate(per_variant) if per_name * n > MAX_RUNS), None)
        where.fail("variants" if alone is None else f"variants[{alone}]",
                   f"the spec expands to {runs} runs, more than {MAX_RUNS}")


def _seconds(where: _Where, value, key: str) -> list[float]:
    """The durations at ``key``: each a number ``scenarios.check_seconds`` takes (a whole
    number of frames up to its ``MAX_SECONDS``), refused at its key before any run."""
    out = []
    for k, v in where.items(value, key):
        try:
            out.append(check_seconds(where.number(v, k)))
        except ScenarioError as exc:
            where.fail(k, str(exc).removeprefix("seconds: "))
    return out


def _scenario_params(where: _Where, table: dict) -> list[tuple[tuple[str, Any], ...]]:
    """The turbulence parameter combinations: the product of the lists of ``[turbulence]``,
    each complete (the declared defaults, ``TURBULENCE_PARAMETERS``, for what the spec leaves
    out); each value checked once by ``turbulence`` itself."""
    axes = []
    for parameter in (p for p in TURBULENCE_PARAMETERS if p.name in table):
        key, kind = parameter.name, str if parameter.choices else int
        axis = []
        for at, v in where.items(table[key], f"turbulence.{key}"):
            if not isinstance(v, kind) or isinstance(v, bool):
                where.fail(at, f"expected {'a string' if kind is str else 'an integer'}, "
                               f"got {_shown(v)}")
            try:
                turbulence(**{key: v})
            except Kss747Error as exc:
                where.fail(at, str(exc))
            axis.append((key, v))
        axes.append(axis)
    defaults = {p.name: p.default for p in TURBULENCE_PARAMETERS}
    return [tuple({**defaults, **dict(c)}.items()) for c in itertools.product(*axes)]


def _constant_axes(where: _Where, table: dict, key: str) -> list[list[tuple]]:
    """``constants = {SYMBOL = value or [values]}``: one axis of ("constant", symbol, value)
    per symbol, every value checked to assemble at the symbol's DEC scale."""
    axes = []
    for symbol, values in table.items():
        if not _PLAIN.fullmatch(symbol):
            where.fail(_key(key, symbol), "no symbol of the image (a symbol is a plain word)")
        try:
            c = constant(symbol)
        except SpecError as exc:
            where.fail(_key(key, symbol), str(exc))
        axis = []
        for at, x in where.items(values, _key(key, symbol)):
            x = where.number(x, at)
            try:
                c.word_of(x)
            except DecError as exc:
                where.fail(at, f"{exc} (the DEC scale of {symbol} is B{c.bits}: "
                               f"{c.label} DEC {c.text})")
            axis.append(("constant", symbol, x))
        axes.append(axis)
    return axes


def _scale_axes(where: _Where, table: dict, key: str) -> list[list[tuple]]:
    """``scale = {group or symbol = factor or [factors]}``: one axis per entry; an input may be
    named once (by its group or by itself)."""
    covered: dict[str, str] = {}
    axes = []
    for target, values in table.items():
        for s in INPUT_GROUPS.get(target, (target,)):
            if s in covered:
                where.fail(_key(key, target), f"{s} is scaled twice (also by {covered[s]})")
            covered[s] = target
        axes.append([("scale", target, where.number(x, at, 0.0, 1e3))
                     for at, x in where.items(values, _key(key, target))])
    return axes


def _variant(where: _Where, v: dict, key: str, default_seconds: list[float]) -> list[dict]:
    """One ``[[variants]]`` entry expanded over its lists (their product, in key order); a
    swept entry's value is added to the variant's name."""
    name = v.get("name", key)
    if not isinstance(name, str) or not 0 < len(name) <= MAX_NAME:
        where.fail(f"{key}.name", f"expected a string of 1 to {MAX_NAME} characters, "
                                  f"got {_shown(name)}")
    axes = (_constant_axes(where, v.get("constants", {}), f"{key}.constants")
            + _scale_axes(where, v.get("scale", {}), f"{key}.scale"))
    swept = {(kind, symbol) for axis in axes if len(axis) > 1 for kind, symbol, _ in axis}
    seconds = (_seconds(where, v["seconds"], f"{key}.seconds") if "seconds" in v
               else default_seconds)
    out = []
    for combo, s in itertools.product(itertools.product(*axes), seconds):
        label = ", ".join(f"{sym}={x:g}" for kind, sym, x in combo if (kind, sym) in swept)
        out.append({"name": f"{name} [{label}]" if label else name, "seconds": s,
                    "constants": tuple((sym, x) for k, sym, x in combo if k == "constant"),
                    "scales": tuple((sym, x) for k, sym, x in combo if k == "scale")})
    return out


def _shape(where: _Where, spec: dict) -> tuple[list, list]:
    """Step 3: the scenario names and the variant tables, every table where one belongs."""
    where.table(spec, "", TOP_KEYS)
    if "scenarios" not in spec:
        where.fail("scenarios", "missing (a list of scenario names)")
    names = []
    for at, name in where.items(spec["scenarios"], "scenarios"):
        if not isinstance(name, str):
            where.fail(at, f"expected a scenario name, got {_shown(name)}")
        names.append(name)
    where.table(spec.get("turbulence", {}), "turbulence", TURBULENCE_KEYS)
    if "turbulence" in spec and "turbulence" not in names:
        where.fail("turbulence", "parameters given, but no scenario is 'turbulence'")
    variants = spec.get("variants", [{"name": "as-1975"}])
    if not isinstance(variants, list) or not variants:
        where.fail("variants", "expected a non-empty array of tables ([[variants]])")
    for i, v in enumerate(variants):
        where.table(v, f"variants[{i}]", VARIANT_KEYS)
        where.table(v.get("constants", {}), f"variants[{i}].constants")
        where.table(v.get("scale", {}), f"variants[{i}].scale",
                    list(INPUT_GROUPS) + sorted(SCALABLE))
    return names, variants


def load_spec(path: str | os.PathLike) -> Spec:
    """Read and check a sweep spec (``path``: a str or ``os.PathLike``); SpecError (file and
    key) on anything wrong, by the rules of the module docstring."""
    path = checks.path(path, "spec")
    where = _Where(path)
    spec = _read(path)
    names, variants_in = _shape(where, spec)
    cues = cue_columns.parse(spec.get("cues"), where.fail)
    _count(where, spec, names, variants_in)
    for name in dict.fromkeys(names):            # each file read once, however often named
        try:
            catalog.get(name)                    # a named scenario, or a scenario file
        except Kss747Error as exc:
            where.fail(f"scenarios[{names.index(name)}]", str(exc))
    seconds = _seconds(where, spec.get("seconds", 10.0), "seconds")
    params = _scenario_params(where, spec.get("turbulence", {}))
    variants = [x for i, v in enumerate(variants_in)
                for x in _variant(where, v, f"variants[{i}]", seconds)]
    runs = []
    for name in names:
        for p in (params if name == "turbulence" else [()]):
            for v in variants:
                runs.append(Run(len(runs), name, v["seconds"], v["name"], p, v["constants"],
                                v["scales"], cues))
    order = lambda key: tuple(dict.fromkeys(s for r in runs for s, _ in getattr(r, key)))
    return Spec(path, tuple(runs), order("constants"), order("scales"), cues)
