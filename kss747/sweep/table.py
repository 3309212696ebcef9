"""The sweep table: one row per run (its parameters, then its metrics), written as CSV or
Parquet and read back from CSV exactly.

Every cell fits its column's kind (``Table.kind``): text columns hold a str, integer columns an
int, number columns a float; an empty cell (None) is a number not there: the run failed or was
not flown, or the scenario lacks the channel it needs (``kss747.cues.cue_errors``). A row's
``status`` is ``ok``, ``error`` (its message in ``error``) or ``interrupted`` (Ctrl-C stopped the
sweep before the run finished: it was not flown).
"""
from __future__ import annotations

import csv
import io
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

from kss747 import checks, cue_columns, outputs
from kss747.audit import columns as audit_columns
from kss747.cues import CUES
from kss747.dec_constants import constant
from kss747.errors import OutputError, SweepError, TableError
from kss747.sweep.metrics import COMMANDS
from kss747.sweep.spec import Run, Spec

METRIC_COLUMNS = (
    ["status", "error", "frames"] + [f"peak_{s}_{u}" for s, u in COMMANDS]
    + ["stroke_used_pct", "leg_min_m", "leg_max_m", "limit_violations", "frames_over_limit",
       "first_violation", "achieved_stroke_used_pct", "frames_limited"]
    + [f"{prefix}{stem}_{kind}_{unit}" for prefix in ("", "cmd_") for stem, _, unit in CUES
       for kind in ("rms", "peak")]
    + ["cpu_mean_us", "cpu_max_us"] + list(audit_columns.NAMES))
"""The metric columns of every row (after the run's parameters)."""
TEXT_COLUMNS = {"scenario", "variant", "model", "status", "error", "first_violation",
                *audit_columns.TEXT}
INT_COLUMNS = {"run", "severity", "seed", "frames", "limit_violations", "frames_over_limit",
               "frames_limited", "false_cues", *audit_columns.INT}
STATUSES = ("ok", "error", "interrupted")
"""A row's ``status``: flown, failed (``error`` says why), not flown (the sweep was stopped)."""
NOT_FLOWN = {"status": "interrupted", "error": "not flown: the sweep was interrupted (Ctrl-C)"}
"""The metrics of a run the sweep did not finish."""

_KINDS = {"str": (str,), "int": (int,), "float": (float, int)}


@dataclass(frozen=True)
class Table:
    """One row per run: ``columns`` names (unique), ``rows`` tuples of one cell per column,
    each of its column's kind or None (an empty number; text cells are always a str).
    TableError when they do not fit."""

    columns: tuple[str, ...]
    rows: tuple[tuple, ...]

    def __post_init__(self):
        if not isinstance(self.columns, tuple) or not all(isinstance(c, str)
                                                           for c in self.columns):
            raise TableError(f"columns must be a tuple of str, not {_shown(self.columns)}")
        twice = next((c for c in self.columns if self.columns.count(c) > 1), None)
        if twice is not None:
            raise TableError(f"column {twice!r} is named twice")
        if not isinstance(self.rows, tuple):
            raise TableError(f"rows must be a tuple of tuples, not {_shown(self.rows)}")
        kinds = [self.kind(c) for c in self.columns]
        for i, row in enumerate(self.rows):
            if not isinstance(row, tuple) or len(row) != len(self.columns):
                raise TableError(f"row {i} must be a tuple of {len(self.columns)} cells, not "
                                 f"{_shown(row)}")
            for column, kind, cell in zip(self.columns, kinds, row):
                if not _fits(cell, kind):
                    raise TableError(f"row {i}, column {column!r}: expected "
                                     f"{_WHAT[kind]}, not {_shown(cell)}")

    def column(self, name: str) -> list:
        i = self.columns.index(name)
        return [r[i] for r in self.rows]

    def kind(self, name: str) -> str:
        """``str``, ``int`` or ``float``: how the column is written and read back."""
        if name in TEXT_COLUMNS or name.endswith("_word"):
            return "str"
        return "int" if name in INT_COLUMNS else "float"


_WHAT = {"str": "a str", "int": "an int or None", "float": "a number or None"}


def _fits(cell, kind: str) -> bool:
    if cell is None:
        return kind != "str"
    return isinstance(cell, _KINDS[kind]) and not isinstance(cell, bool)


def _shown(value) -> str:
    text = repr(value)
    return (text if len(text) <= 60 else text[:57] + "...") + f" ({type(value).__name__})"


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
    """The table of ``results`` (run index -> ``fly_run`` row), in run order; a run without a
    result is a row of ``NOT_FLOWN``."""
    columns = parameter_columns(spec) + METRIC_COLUMNS + cue_columns.column_names(spec.cues)
    rows = []
    for run in spec.runs:
        cells = {**parameters(run, spec), **results.get(run.index, NOT_FLOWN)}
        rows.append(tuple(cells.get(c, "" if c in TEXT_COLUMNS else None) for c in columns))
    return Table(tuple(columns), tuple(rows))


def table_csv(table: Table) -> str:
    """The table as CSV: a header, one row per run; floats exactly (repr), empty = None."""
    checks.instance(table, Table, "table")
    buffer = io.StringIO()
    w = csv.writer(buffer, lineterminator="\n")
    w.writerow(table.columns)
    for row in table.rows:
        w.writerow(["" if v is None else repr(v) if isinstance(v, float) else v for v in row])
    return buffer.getvalue()


_INT = re.compile(r"-?[0-9]{1,19}")
_FLOAT = re.compile(r"[-+]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][-+]?[0-9]{1,4})?|-?inf|nan")


def _cell(text: str, kind: str, line: int, column: str):
    """One CSV cell as its column's kind: what ``table_csv`` writes, in ASCII digits only."""
    if kind == "str":
        return text
    if text == "":
        return None
    if kind == "int" and _INT.fullmatch(text):
        return int(text)
    if kind == "float" and _FLOAT.fullmatch(text):
        return float(text)
    raise TableError(f"line {line}, column {column}: {text[:40]!r} is not "
                     f"{'an integer' if kind == 'int' else 'a number'}")


def read_csv(text: str) -> Table:
    """A table back from ``table_csv`` (column kinds by ``Table.kind``; an empty text cell is
    "", an empty number None). TableError, naming the line, for a text that is not one."""
    checks.text(text, "text")
    reader = csv.reader(io.StringIO(text))
    try:
        columns = tuple(next(reader, ()))
        if not columns or columns == ("",):
            raise TableError("line 1: no header (a sweep table starts with its column names)")
        kinds = [Table(columns, ()).kind(c) for c in columns]
        rows = []
        for r in reader:
            if len(r) != len(columns):
                raise TableError(f"line {reader.line_num}: {len(r)} cells, but the header "
                                 f"names {len(columns)} columns")
            rows.append(tuple(_cell(cell, k, reader.line_num, c)
                              for cell, k, c in zip(r, kinds, columns)))
    except csv.Error as exc:
        raise TableError(f"line {reader.line_num}: {exc}") from None
    return Table(columns, tuple(rows))


def parquet_bytes(table: Table) -> bytes:
    """The table as a Parquet file (needs pyarrow; SweepError otherwise)."""
    checks.instance(table, Table, "table")
    try:
        import pyarrow as pa  # deferred: optional extra [parquet]
        import pyarrow.parquet as pq  # deferred: optional extra [parquet]
    except ImportError:
        raise SweepError("writing Parquet needs pyarrow (pip install pyarrow), or write a "
                         ".csv table") from None
    types = {"str": pa.string(), "int": pa.int64(), "float": pa.float64()}
    arrays = {c: pa.array([None if v is None else float(v) if table.kind(c) == "float" else v
                           for v in table.column(c)], type=types[table.kind(c)])
              for c in table.columns}
    buffer = io.BytesIO()
    pq.write_table(pa.table(arrays), buffer)
    return buffer.getvalue()


TABLE_FORMATS = (".csv", ".parquet")


def check_table_path(path: str) -> None:
    """Refuse an output name whose suffix is not a table format, or Parquet without pyarrow."""
    path = checks.path(path, "path")
    suffix = Path(path).suffix.lower()
    if suffix not in TABLE_FORMATS:
        raise OutputError(f"{path}: the table is written as .csv or .parquet, not "
                          f"{suffix or 'a file without suffix'!r}")
    if suffix == ".parquet":
        try:
            import pyarrow.parquet  # noqa: F401  (deferred: optional extra [parquet])
        except ImportError:
            raise SweepError(f"{path}: writing Parquet needs pyarrow (pip install pyarrow); "
                             "or name a .csv file") from None


def write_table(path: str, table: Table, write=outputs.write_file) -> None:
    """Write the table to exactly ``path`` (CSV or Parquet by suffix), atomically, by ``write``
    (e.g. a command's ``OutputSet.write``)."""
    path = checks.path(path, "path")
    check_table_path(path)
    checks.instance(table, Table, "table")
    data = parquet_bytes(table) if path.lower().endswith(".parquet") else table_csv(table)
    write(path, data)
