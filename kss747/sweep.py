"""Batch sweeps: scenarios x variants flown on every core or on a Dask cluster, one table.

A spec (TOML or JSON, the README's "Sweeps" section) names scenarios and variants; ``load_spec``
checks it and expands it into ``Run`` records (plain, picklable data). ``fly_run`` flies one
run (``kss747.harness.fly`` on an image whose Table 2 constants are patched by symbol) and
returns its metrics as one table row, or the row of its error: a failing run never stops the
others. ``run_sweep`` runs them all in local processes or on ``dask.distributed`` and returns a
``Table`` (rows in run order, so local and cluster tables are identical), written as CSV or
Parquet by ``write_table``.

Constants: a variant gives the value a symbol's ``DEC`` statement would hold, at that
statement's own binary scale (``DEC xBn`` is x * 2^(15+n), ``sigma2.asm.dec``); the word is
assembled by the assembler's own ``dec_word`` and stored at the symbol's linked address.

The simulator's cues (``kss747.cues.cue_errors``): RMS and peak |simulator - aircraft| of the
cab's achieved motion (``cues.flight_cab``: the base driven by MOTOUT's words) and, prefixed
``cmd_``, of the commanded one (``cues.cab``: the program's MXMDD.. and the body rates of its
attitude), against the aircraft's at the program's pilot station (``fx_station``.., ``p q r``);
``kss747.cues`` says how each is formed.
"""
from __future__ import annotations

import concurrent.futures
import csv
import dataclasses
import functools
import inspect
import io
import itertools
import json
import math
import multiprocessing
import os
import re
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping

import numpy as np

try:
    import tomllib
except ImportError:                     # Python 3.10: the same parser as the tomli package
    import tomli as tomllib

from kss747 import catalog, checks, cue_columns, outputs
from kss747 import platform as pf
from kss747.aircraft import turbulence
from kss747.errors import Kss747Error, OutputError
from kss747.frame import FRAME_S
from kss747.cues import ERROR_COLUMNS, cue_errors
from kss747.cues import body_rates  # noqa: F401  (sweep.body_rates, as before)
from kss747.harness import KssImage, build_image, fly, source_files
from kss747.scenarios import Scenario, ScenarioError, check_seconds
from sigma2 import files
from sigma2.asm import assemble_file
from sigma2.asm.dec import DecError, dec_word
from sigma2.errors import SourceError
from sigma2.isa import signed
from sigma2.text import line_column


class SpecError(Kss747Error):
    """A sweep spec that cannot be read or is wrong: one message naming the file and key."""


class SweepError(Kss747Error):
    """A sweep that cannot run (no Dask, no scheduler, no Parquet writer)."""


# ------------------------------------------------------------------------------------------------
# Table 2 constants: DEC words by symbol
# ------------------------------------------------------------------------------------------------

_B_SCALE = re.compile(r"B([+-]?\d+)$", re.IGNORECASE)


@dataclass(frozen=True)
class DecConstant:
    """One ``DEC`` word of the listings: ``value = signed(word) / 2^(15 + bits)``."""

    label: str          # the DEC statement's label
    address: int        # linked address
    text: str           # the operand as written (``-03E-2B3``)
    bits: int           # the B scale n
    word: int           # the word as assembled

    def word_of(self, value: float) -> int:
        """The word ``DEC <value>B<bits>`` assembles to (``DecError`` if it does not fit)."""
        return dec_word(f"{float(value)!r}B{self.bits}")

    def value_of(self, word: int) -> float:
        """The value a word holds at this statement's scale."""
        return signed(word) / 2.0 ** (15 + self.bits)


@functools.lru_cache(maxsize=1)
def dec_constants() -> dict[int, DecConstant]:
    """Every one-word ``DEC`` statement of the image's sources, by linked address."""
    image = build_image()
    found = {}
    for assembly in (assemble_file(str(f)) for f in source_files()):
        for st in assembly.statements:
            if st.line.mnemonic.text.upper() != "DEC" or len(st.words) != 1:
                continue
            base = image.sections[st.section.name][0] if st.section.kind == "csect" else 0
            m = _B_SCALE.search(st.line.operand.text)
            found[base + st.loc] = DecConstant(st.line.label.text, base + st.loc,
                                               st.line.operand.text, int(m.group(1)) if m else 0,
                                               st.words[0].word)
    return found


def constant(symbol: str) -> DecConstant:
    """The DEC word ``symbol`` names (its label, or an EQU to it); SpecError otherwise."""
    address = build_image().symbols.get(symbol)
    found = dec_constants().get(address) if address is not None else None
    if found is None:
        what = "no symbol of the image" if address is None else (
            f"at X'{address:04X}', not a DEC constant")
        raise SpecError(f"{symbol}: {what}; constants are the DEC words of the listings "
                        f"({', '.join(sorted(c.label for c in dec_constants().values()))})")
    return found


@functools.lru_cache(maxsize=16)
def patched_image(constants: tuple[tuple[str, float], ...]) -> KssImage:
    """``build_image()`` with each (symbol, value) stored as its DEC word (read-only memory)."""
    image = build_image()
    if not constants:
        return image
    memory = image.memory.copy()
    for symbol, value in constants:
        c = constant(symbol)
        memory[c.address] = c.word_of(value)
    memory.flags.writeable = False
    return dataclasses.replace(image, memory=memory)


# ------------------------------------------------------------------------------------------------
# the spec
# ------------------------------------------------------------------------------------------------

INPUT_GROUPS = {
    "force": ("MFXWB", "MFYWB", "MFZWB"),
    "rates": ("VPR", "VHR", "VRR"),
    "accelerations": ("VPRD", "VHRD", "VRRD"),
    "bumps": ("BUMPS",),
}
"""Input scalings of a variant: a group name or one of its symbols -> factor on that signal."""
SCALABLE = {s for group in INPUT_GROUPS.values() for s in group}
TURBULENCE_KEYS = ("severity", "seed", "model")
MAX_RUNS = 100_000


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


SPEC_LIMIT = 1 << 20
"""Bytes: the largest spec file read."""


def _read(path: str) -> dict:
    try:
        text = files.read_text(path, SPEC_LIMIT, "the spec")
    except SourceError as exc:
        raise SpecError(str(exc)) from None
    if path.lower().endswith(".json"):
        try:
            spec = json.loads(text)
        except json.JSONDecodeError as exc:
            line, column = line_column(text, exc.pos)        # the one line rule
            raise SpecError(f"{path}:{line}:{column}: bad JSON: {exc.msg}") from None
    elif path.lower().endswith(".toml"):
        try:
            spec = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise SpecError(f"{path}: bad TOML: {exc}") from None
    else:
        raise SpecError(f"{path}: a spec is a .toml or .json file")
    if not isinstance(spec, dict):
        raise SpecError(f"{path}: the spec must be a table (a JSON object)")
    return spec


class _Where:
    """Builds located SpecErrors: ``FILE: key.path: problem``."""

    def __init__(self, path: str):
        self.path = path

    def fail(self, key: str, problem: str):
        raise SpecError(f"{self.path}: {key}: {problem}")

    def table(self, value, key: str, known: Iterable[str]) -> dict:
        if not isinstance(value, dict):
            self.fail(key, f"expected a table, got {value!r}")
        unknown = sorted(set(value) - set(known))
        if unknown:
            self.fail(f"{key}.{unknown[0]}" if key else unknown[0],
                      f"unknown key (known: {', '.join(known)})")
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
            self.fail(key, f"expected a finite number in [{low:g}, {high:g}], got {value!r}")
        return float(value)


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


def _scenario_params(where: _Where, spec: dict) -> list[tuple[tuple[str, Any], ...]]:
    """The turbulence parameter combinations: the product of the lists of ``[turbulence]``,
    each complete (``kss747.aircraft.turbulence``'s defaults for what the spec leaves out)."""
    table = where.table(spec.get("turbulence", {}), "turbulence", TURBULENCE_KEYS)
    axes = []
    for key in (k for k in TURBULENCE_KEYS if k in table):
        kind = str if key == "model" else int
        for at, v in where.items(table[key], f"turbulence.{key}"):
            if not isinstance(v, kind) or isinstance(v, bool):
                where.fail(at, f"expected {'a string' if kind is str else 'an integer'}, "
                               f"got {v!r}")
        axes.append([(key, v) for _, v in where.items(table[key], key)])
    defaults = {k: p.default for k, p in inspect.signature(turbulence).parameters.items()}
    combos = [tuple({**defaults, **dict(c)}.items()) for c in itertools.product(*axes)]
    for combo in combos:                            # refuse bad parameters before any run
        try:
            turbulence(**dict(combo))
        except Kss747Error as exc:
            where.fail("turbulence", str(exc))
    return combos


def _constant_axes(where: _Where, table, key: str) -> list[list[tuple]]:
    """``constants = {SYMBOL = value or [values]}``: one axis of ("constant", symbol, value)
    per symbol, every value checked to assemble at the symbol's DEC scale."""
    if not isinstance(table, dict):
        where.fail(key, f"expected a table, got {table!r}")
    axes = []
    for symbol, values in table.items():
        try:
            c = constant(symbol)
        except SpecError as exc:
            where.fail(f"{key}.{symbol}", str(exc))
        axis = []
        for at, x in where.items(values, f"{key}.{symbol}"):
            x = where.number(x, at)
            try:
                c.word_of(x)
            except DecError as exc:
                where.fail(at, f"{exc} (the DEC scale of {symbol} is B{c.bits}: "
                               f"{c.label} DEC {c.text})")
            axis.append(("constant", symbol, x))
        axes.append(axis)
    return axes


def _scale_axes(where: _Where, table, key: str) -> list[list[tuple]]:
    """``scale = {group or symbol = factor or [factors]}``: one axis per entry; an input may be
    named once (by its group or by itself)."""
    where.table(table, key, list(INPUT_GROUPS) + sorted(SCALABLE))
    covered: dict[str, str] = {}
    axes = []
    for target, values in table.items():
        for s in INPUT_GROUPS.get(target, (target,)):
            if s in covered:
                where.fail(f"{key}.{target}", f"{s} is scaled twice (also by {covered[s]})")
            covered[s] = target
        axes.append([("scale", target, where.number(x, at, 0.0, 1e3))
                     for at, x in where.items(values, f"{key}.{target}")])
    return axes


def _variant(where: _Where, v, key: str, default_seconds: list[float]) -> list[dict]:
    """One ``[[variants]]`` entry expanded over its lists (their product, in key order); a
    swept entry's value is added to the variant's name."""
    where.table(v, key, ("name", "constants", "scale", "seconds"))
    name = v.get("name", key)
    if not isinstance(name, str) or not name:
        where.fail(f"{key}.name", f"expected a non-empty string, got {name!r}")
    axes = (_constant_axes(where, v.get("constants", {}), f"{key}.constants")
            + _scale_axes(where, v.get("scale", {}), f"{key}.scale"))
    swept = {(kind, symbol) for axis in axes if len(axis) > 1 for kind, symbol, _ in axis}
    seconds = (_seconds(where, v["seconds"], f"{key}.seconds") if "seconds" in v
               else default_seconds)
    if math.prod(len(axis) for axis in axes) * len(seconds) > MAX_RUNS:
        where.fail(key, f"more than {MAX_RUNS} runs")
    out = []
    for combo, s in itertools.product(itertools.product(*axes), seconds):
        label = ", ".join(f"{sym}={x:g}" for kind, sym, x in combo if (kind, sym) in swept)
        out.append({"name": f"{name} [{label}]" if label else name, "seconds": s,
                    "constants": tuple((sym, x) for k, sym, x in combo if k == "constant"),
                    "scales": tuple((sym, x) for k, sym, x in combo if k == "scale")})
    return out


def load_spec(path: str | os.PathLike) -> Spec:
    """Read and check a sweep spec (``path``: a str or ``os.PathLike``); SpecError (file and
    key) on anything wrong."""
    path = checks.path(path, "spec")
    where = _Where(path)
    spec = where.table(_read(path), "",
                       ("scenarios", "seconds", "turbulence", "variants", "cues"))
    cues = cue_columns.parse(spec.get("cues"), where.fail)
    if "scenarios" not in spec:
        where.fail("scenarios", "missing (a list of scenario names)")
    names = []
    for at, name in where.items(spec["scenarios"], "scenarios"):
        if not isinstance(name, str):
            where.fail(at, f"expected a scenario name, got {name!r}")
        try:
            catalog.get(name)              # a named scenario, or a scenario file
        except Kss747Error as exc:
            where.fail(at, str(exc))
        names.append(name)
    if "turbulence" in spec and "turbulence" not in names:
        where.fail("turbulence", "parameters given, but no scenario is 'turbulence'")
    seconds = _seconds(where, spec.get("seconds", 10.0), "seconds")
    params = _scenario_params(where, spec)
    variants_in = spec.get("variants", [{"name": "as-1975"}])
    if not isinstance(variants_in, list) or not variants_in:
        where.fail("variants", "expected a non-empty array of tables ([[variants]])")
    variants = [x for i, v in enumerate(variants_in)
                for x in _variant(where, v, f"variants[{i}]", seconds)]
    runs = []
    for name in names:
        for p in (params if name == "turbulence" else [()]):
            for v in variants:
                if len(runs) == MAX_RUNS:
                    where.fail("variants", f"more than {MAX_RUNS} runs")
                runs.append(Run(len(runs), name, v["seconds"], v["name"], p, v["constants"],
                                v["scales"], cues))
    order = lambda key: tuple(dict.fromkeys(s for r in runs for s, _ in getattr(r, key)))
    return Spec(path, tuple(runs), order("constants"), order("scales"), cues)


# ------------------------------------------------------------------------------------------------
# one run -> one row
# ------------------------------------------------------------------------------------------------

COMMANDS = (("MXC", "m"), ("MYC", "m"), ("MZC", "m"),
            ("MYAWC", "rad"), ("MPITCHC", "rad"), ("MROLLC", "rad"))
"""The six motion commands (Appendix A) and their SI units."""
def scaled_history(history, scales: Mapping[str, float]):
    """A History whose input signals are multiplied by their factor (group or symbol)."""
    factor = {s: f for target, f in scales.items() for s in INPUT_GROUPS.get(target, (target,))}
    si = {s: np.asarray(x) * factor.get(s, 1.0) for s, x in history.si.items()}
    return dataclasses.replace(history, si=si)


@functools.lru_cache(maxsize=4)
def _history(scenario: str, params: tuple, seconds: float):
    """A scenario's History, kept for the next variant of the same flight in this process."""
    return (turbulence(**dict(params)) if params else catalog.get(scenario)).history(seconds)


def scenario_of(run: Run):
    """The run's Scenario: the catalog's (turbulence with the run's parameters), its inputs
    scaled by the run's factors."""
    base = catalog.get(run.scenario)
    scales = dict(run.scales)
    return Scenario(base.name, base.description, lambda seconds: scaled_history(
        _history(run.scenario, run.params, seconds), scales), base.kind)


def stroke_used(legs: np.ndarray, geometry) -> float:
    """Percent: the largest leg excursion from its neutral length toward the stroke end it
    approaches, over the distance from neutral to that end (100 = an end reached)."""
    neutral = pf.leg_lengths(np.zeros(6), geometry)
    up = (legs - neutral) / (geometry.leg_max - neutral)
    down = (neutral - legs) / (neutral - geometry.leg_min)
    return float(100.0 * np.max(np.maximum(up, down)))


def metrics(flight) -> dict[str, Any]:
    """The numbers of one flight's row (SI; see ``COLUMNS``)."""
    row: dict[str, Any] = {"frames": int(flight.frames)}
    for symbol, unit in COMMANDS:
        row[f"peak_{symbol}_{unit}"] = float(np.max(np.abs(flight.si[symbol])))
    row["stroke_used_pct"] = stroke_used(flight.legs, flight.geometry)
    row["leg_min_m"] = float(flight.legs.min())
    row["leg_max_m"] = float(flight.legs.max())
    violations = flight.limits.violations
    row["limit_violations"] = len(violations)
    row["frames_over_limit"] = int(np.sum(flight.limits.status == "over"))
    row["first_violation"] = " ".join(violations[0].display().split()) if violations else ""
    row["achieved_stroke_used_pct"] = stroke_used(flight.achieved.legs, flight.geometry)
    row["frames_limited"] = int(sum(flight.achieved.limits.values()).any(axis=1).sum())
    row.update(cue_errors(flight))
    us = flight.frame_us()
    row["cpu_mean_us"] = float(np.mean(us))
    row["cpu_max_us"] = float(np.max(us))
    return row


def fly_run(run: Run) -> dict[str, Any]:
    """Fly one run and return its row; any error is caught and recorded in the row."""
    try:
        image = patched_image(run.constants)
        flight = fly(scenario_of(run), run.seconds, image=image)
        return {"status": "ok", "error": "", **metrics(flight),
                **cue_columns.values(flight, run.cues, image)}
    except Exception as exc:         # a failing run is a row of the table, never the end
        return {"status": "error", "error": f"{type(exc).__name__}: {exc}"}


# ------------------------------------------------------------------------------------------------
# the table
# ------------------------------------------------------------------------------------------------

METRIC_COLUMNS = (
    ["status", "error", "frames"] + [f"peak_{s}_{u}" for s, u in COMMANDS]
    + ["stroke_used_pct", "leg_min_m", "leg_max_m", "limit_violations", "frames_over_limit",
       "first_violation", "achieved_stroke_used_pct", "frames_limited"]
    + [f"{prefix}{stem}_{kind}_{unit}" for prefix in ("", "cmd_") for stem, unit in ERROR_COLUMNS
       for kind in ("rms", "peak")]
    + ["cpu_mean_us", "cpu_max_us"])
"""The metric columns of every row (after the run's parameters)."""
TEXT_COLUMNS = {"scenario", "variant", "model", "status", "error", "first_violation"}
INT_COLUMNS = {"run", "severity", "seed", "frames", "limit_violations", "frames_over_limit",
               "frames_limited", "false_cues"}


@dataclass(frozen=True)
class Table:
    """One row per run: ``columns`` names, ``rows`` tuples (None = empty cell)."""

    columns: tuple[str, ...]
    rows: tuple[tuple, ...]

    def column(self, name: str) -> list:
        i = self.columns.index(name)
        return [r[i] for r in self.rows]

    def kind(self, name: str) -> str:
        """``str``, ``int`` or ``float``: how the column is written and read back."""
        if name in TEXT_COLUMNS or name.endswith("_word"):
            return "str"
        return "int" if name in INT_COLUMNS else "float"


def parameter_columns(spec: Spec) -> list[str]:
    """The columns naming each run: index, scenario, turbulence parameters, variant, seconds,
    each constant's requested value, patched word and the value it holds, each scaling."""
    cols = ["run", "scenario", "severity", "seed", "model", "variant", "seconds"]
    for s in spec.constants:
        cols += [s, f"{s}_word", f"{s}_value"]
    return cols + [f"scale_{s}" for s in spec.scales]


def parameters(run: Run, spec: Spec) -> dict[str, Any]:
    """The run's parameter cells. ``<SYM>_word``: the word in the run's image, ``X'hhhh'``."""
    row = {"run": run.index, "scenario": run.scenario, "variant": run.variant,
           "seconds": run.seconds, **dict(run.params)}
    given = dict(run.constants)
    for s in spec.constants:
        c = constant(s)
        word = c.word_of(given[s]) if s in given else c.word
        row.update({s: given.get(s), f"{s}_word": f"X'{word:04X}'",
                    f"{s}_value": c.value_of(word)})
    scales = dict(run.scales)
    row.update({f"scale_{s}": scales.get(s, 1.0) for s in spec.scales})
    return row


def make_table(spec: Spec, results: Mapping[int, Mapping[str, Any]]) -> Table:
    """The table of ``results`` (run index -> ``fly_run`` row), in run order."""
    columns = parameter_columns(spec) + METRIC_COLUMNS + cue_columns.names(spec.cues)
    rows = []
    for run in spec.runs:
        cells = {**parameters(run, spec), **results[run.index]}
        rows.append(tuple(cells.get(c, "" if c in TEXT_COLUMNS else None) for c in columns))
    return Table(tuple(columns), tuple(rows))


def csv_text(table: Table) -> str:
    """The table as CSV: a header, one row per run; floats exactly (repr), empty = None."""
    buffer = io.StringIO()
    w = csv.writer(buffer, lineterminator="\n")
    w.writerow(table.columns)
    for row in table.rows:
        w.writerow(["" if v is None else repr(v) if isinstance(v, float) else v for v in row])
    return buffer.getvalue()


def read_csv(text: str) -> Table:
    """A table back from ``csv_text`` (column kinds by ``Table.kind``; an empty text cell is
    "", an empty number None)."""
    reader = csv.reader(io.StringIO(text))
    columns = tuple(next(reader))
    probe = Table(columns, ())
    kinds = [{"str": str, "int": int, "float": float}[probe.kind(c)] for c in columns]
    rows = tuple(tuple(None if cell == "" and k is not str else k(cell)
                       for k, cell in zip(kinds, r))
                 for r in reader)
    return Table(columns, rows)


def parquet_bytes(table: Table) -> bytes:
    """The table as a Parquet file (needs pyarrow; SweepError otherwise)."""
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        raise SweepError("writing Parquet needs pyarrow (pip install pyarrow), or write a "
                         ".csv table") from None
    types = {"str": pa.string(), "int": pa.int64(), "float": pa.float64()}
    arrays = {c: pa.array(table.column(c), type=types[table.kind(c)]) for c in table.columns}
    buffer = io.BytesIO()
    pq.write_table(pa.table(arrays), buffer)
    return buffer.getvalue()


TABLE_FORMATS = (".csv", ".parquet")


def check_table_path(path: str) -> None:
    """Refuse an output name whose suffix is not a table format, or Parquet without pyarrow."""
    suffix = Path(path).suffix.lower()
    if suffix not in TABLE_FORMATS:
        raise OutputError(f"{path}: the table is written as .csv or .parquet, not "
                          f"{suffix or 'a file without suffix'!r}")
    if suffix == ".parquet":
        try:
            import pyarrow.parquet  # noqa: F401
        except ImportError:
            raise SweepError(f"{path}: writing Parquet needs pyarrow (pip install pyarrow); "
                             "or name a .csv file") from None


def write_table(path: str, table: Table, write=outputs.write_file) -> None:
    """Write the table to exactly ``path`` (CSV or Parquet by suffix), atomically, by ``write``
    (e.g. a command's ``OutputSet.write``)."""
    check_table_path(path)
    data = parquet_bytes(table) if path.lower().endswith(".parquet") else csv_text(table)
    write(path, data)


# ------------------------------------------------------------------------------------------------
# running: local processes or Dask
# ------------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Result:
    """A finished sweep: the table, wall time (s) and flight time flown (s, runs that ran)."""

    table: Table
    wall_s: float
    flown_s: float
    workers: int

    @property
    def failed(self) -> int:
        return self.table.column("status").count("error")

    @property
    def flight_hours_per_wall_hour(self) -> float:
        return self.flown_s / self.wall_s if self.wall_s > 0 else math.inf


def _error_row(exc: BaseException) -> dict[str, Any]:
    return {"status": "error", "error": f"{type(exc).__name__}: {exc}"}


def _process_context():
    """Workers forked from a clean server process that has imported this module once (no
    threads of the caller are forked; numba loads its compiled code from the on-disk cache)."""
    if "forkserver" not in multiprocessing.get_all_start_methods():
        return multiprocessing.get_context("spawn")
    context = multiprocessing.get_context("forkserver")
    context.set_forkserver_preload([__name__])
    return context


def _local(runs, workers: int, flyer) -> Iterable[tuple[int, dict]]:
    with concurrent.futures.ProcessPoolExecutor(max_workers=workers,
                                                mp_context=_process_context()) as pool:
        futures = {pool.submit(flyer, run): run.index for run in runs}
        for f in concurrent.futures.as_completed(futures):
            try:
                yield futures[f], f.result()
            except Exception as exc:      # the worker process died: that run failed
                yield futures[f], _error_row(exc)


CONNECT_TIMEOUT_S = 10.0
"""How long ``--dask`` tries to reach the scheduler."""


def dask_client(address: str):
    """A ``dask.distributed`` Client of the scheduler at ``address`` (SweepError if absent)."""
    try:
        from dask.distributed import Client
    except ImportError:
        raise SweepError("--dask needs dask.distributed: pip install 'sigma2-kss747[dask]'"
                         ) from None
    try:
        return Client(address, timeout=CONNECT_TIMEOUT_S)
    except (OSError, TimeoutError, ValueError) as exc:
        raise SweepError(f"cannot reach the Dask scheduler at {address}: {exc}") from None


def _dask(runs, client, flyer) -> Iterable[tuple[int, dict]]:
    from dask.distributed import as_completed
    futures = client.map(flyer, list(runs), pure=False)
    index = {f.key: run.index for f, run in zip(futures, runs)}
    for f in as_completed(futures):
        try:
            yield index[f.key], f.result()
        except Exception as exc:          # lost worker, unpicklable result: that run failed
            yield index[f.key], _error_row(exc)


def run_sweep(spec: Spec, *, workers: int | None = None, address: str | None = None,
              progress: Callable[[int], None] | None = None,
              flyer: Callable[[Run], dict] = fly_run) -> Result:
    """Fly every run of ``spec``: in ``workers`` local processes (default: every core), or on
    the Dask scheduler at ``address``; ``progress(1)`` after each finished run."""
    start = time.perf_counter()
    if address is not None:                        # ("" is no address: refused, not local)
        if not address.strip():
            raise SweepError("no Dask scheduler address given (e.g. tcp://127.0.0.1:8786)")
        client = dask_client(address)
        try:
            n = max(1, len(client.scheduler_info().get("workers", {})))
            results = dict(_tick(_dask(spec.runs, client, flyer), progress))
        finally:
            client.close()
    else:
        n = workers or os.cpu_count() or 1
        results = dict(_tick(_local(spec.runs, n, flyer), progress))
    wall = time.perf_counter() - start
    table = make_table(spec, results)
    flown = FRAME_S * sum(r["frames"] for r in results.values() if r["status"] == "ok")
    return Result(table, wall, flown, n)


def _tick(pairs, progress):
    for pair in pairs:
        yield pair
        if progress:
            progress(1)
