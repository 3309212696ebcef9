"""Scenario files: a user's CSV or NPZ of SI columns, one row (element) per 50 ms frame, read
within bounded memory and checked whole before any run (docs/scenarios.md#files,
docs/reliability.md#inputs).

A CSV is decoded (UTF-8) and parsed a row at a time into one float64 table, its rows' text never
kept, at most ``MAX_FILE_FRAMES`` rows; an NPZ file goes through the one bounded NPZ reader
(``kss747.npzfile``). Every problem is one ``ScenarioError`` naming the file, and for a CSV the
line of the file (``sigma2.text``'s line rule).

A saved flight (``kss747 fly --out`` / ``--csv``: ``harness.columns``) is a scenario file too,
known by its ``in_<SYMBOL>`` columns: those are its inputs (SI, before quantisation, so it
flies again to the same words), ``t``, the discretes and the aircraft channels are kept, and
every other column (what the flight recorded) is left aside.
"""
from __future__ import annotations

import array
import csv
import math
import re
from typing import Mapping

import numpy as np

from kss747 import checks
from kss747.frame import FRAME_S
from kss747.kinematics import wind_to_body
from kss747.npzfile import read_npz
from kss747.scenarios import (
    AIRCRAFT_KEYS,
    DISCRETES,
    INPUT_SYMBOLS,
    TIME_TOLERANCE_S,
    History,
    Scenario,
    ScenarioError,
    first_frames,
    frame_times,
)
from kss747.variables import G
from sigma2 import files
from sigma2.errors import SourceError
from sigma2.text import BLANKS, REAL, iter_lines

REQUIRED_COLUMNS = tuple(s for s in INPUT_SYMBOLS
                         if s not in ("UWD", "VWD", "WWD", "UBD", "VBDM", "WBD", "BUMPS"))
"""The columns a scenario file must have: the analogue words the program reads."""
OPTIONAL_COLUMNS = ("t", "BUMPS", "UWD", "VWD", "WWD", "UBD", "VBDM", "WBD") + DISCRETES
"""Optional: ``t`` (must be k * 0.05 s), BUMPS (default 0), the accelerations (default: what
the program computes from the F/W words, ``accelerations_from_forces``), the discretes (0 or 1,
default 0) and any of AIRCRAFT_KEYS (kept for the figures)."""
MAX_FILE_BYTES = 256 * 2**20
"""The largest scenario file read (bytes): 10^6 frames of the required columns as CSV."""
MAX_FILE_FRAMES = 1_000_000
"""The most frames (CSV data rows, NPZ elements) a scenario file may hold: 13.9 h at 20 Hz;
its table of every column then takes 320 MB (float64)."""
MAX_NPZ_MEMBERS = 1024
"""The most arrays a scenario NPZ file may hold (``kss747.npzfile``)."""
MAX_NPZ_INFLATED = 512 * 2**20
"""bytes: the most a scenario NPZ file's arrays may inflate to (``kss747.npzfile``)."""


def accelerations_from_forces(si: Mapping[str, np.ndarray], on_ground) -> dict:
    """UWD..WBD as the program forms them from the F/W words (Appendix A section 3, in float):
    g * F/W in wind axes off ground (UBD.. by ``wind_to_body``), in body axes on ground."""
    force = np.stack([si["MFXWB"], si["MFYWB"], si["MFZWB"]]) * G
    alpha = np.arctan2(si["VSNAB"], si["VCSAB"])
    beta = np.arctan2(si["VSNB"], si["VCSB"])
    body = np.einsum("nij,jn->in", wind_to_body(alpha, beta), force)
    body = np.where(np.asarray(on_ground, bool), force, body)
    return dict(zip(("UWD", "VWD", "WWD", "UBD", "VBDM", "WBD"), (*force, *body)))


SAVED_INPUT = "in_"
"""The prefix of a saved flight's input columns (``harness.columns``)."""


def _saved_flight(names: list[str]) -> dict[str, str] | None:
    """For a saved flight's column ``names`` (some ``in_<SYMBOL>``): file column -> scenario
    column of those read (``in_X`` -> X; ``t``, discretes, aircraft channels as they are);
    None for any other file."""
    if not any(n.startswith(SAVED_INPUT) for n in names):
        return None
    kept = ("t", *DISCRETES, *AIRCRAFT_KEYS)
    return {n: n[len(SAVED_INPUT):] if n.startswith(SAVED_INPUT) else n for n in names
            if n.startswith(SAVED_INPUT) or n in kept}


def _read_columns(path: str) -> tuple[dict[str, np.ndarray], list[int] | None]:
    """The file's columns (float64) and, for a CSV, the line number of each frame's row."""
    npz = path.lower().endswith(".npz")
    try:                                     # (a byte order mark, Excel's, is no column name)
        if not npz:
            return _read_csv(path, files.read_text(path, MAX_FILE_BYTES, "scenario file",
                                                   "utf-8-sig"))
        columns = read_npz(path, files.read_input(path, MAX_FILE_BYTES, "scenario file"),
                           members=MAX_NPZ_MEMBERS, inflated=MAX_NPZ_INFLATED)
    except SourceError as exc:
        raise ScenarioError(str(exc)) from None
    saved = _saved_flight(list(columns))
    if saved is not None:
        columns = {saved[n]: c for n, c in columns.items() if n in saved}
    _check_names(path, list(columns))
    for name, col in columns.items():
        if col.ndim != 1 or col.dtype.kind not in "biuf":
            raise ScenarioError(f"{path}: column {name}: expected a 1-D numeric array, got "
                                f"shape {col.shape} of {col.dtype}")
        if len(col) > MAX_FILE_FRAMES:
            raise ScenarioError(f"{path}: column {name}: {len(col):,} frames, more than a "
                                f"scenario file may hold ({MAX_FILE_FRAMES:,})")
    return {name: col.astype(np.float64) for name, col in columns.items()}, None


_NUMBER = re.compile(rf"{REAL.pattern}|[+-]?(?:inf|infinity|nan)", re.IGNORECASE)
"""A CSV cell: a decimal number by the one number rule (``sigma2.text.REAL``: ASCII digits;
``float`` also takes ``'1_0'`` and ``'٣'``); ``inf`` and ``nan`` are numbers here, refused as
not finite."""


def _check_names(where: str, names: list[str]) -> None:
    """``ScenarioError`` at ``where`` (file or file:line) for a column named twice, unknown or
    missing."""
    every = REQUIRED_COLUMNS + OPTIONAL_COLUMNS + AIRCRAFT_KEYS
    seen: set[str] = set()
    for name in names:
        if name in seen:
            raise ScenarioError(f"{where}: column {name} appears twice")
        if name not in every:
            shown = name if name.isprintable() else repr(name)     # (the message: one line)
            shown = shown if len(shown) <= 60 else shown[:60] + "..."
            raise ScenarioError(f"{where}: unknown column {shown} (columns: "
                                f"{', '.join(every)})")
        seen.add(name)
    missing = [n for n in REQUIRED_COLUMNS if n not in names]
    if missing:
        raise ScenarioError(f"{where}: missing column {missing[0]} (required: "
                            f"{', '.join(REQUIRED_COLUMNS)})")


def _cell_values(where: str, names: list[str], row: list[str]) -> list[float]:
    """One CSV data row's numbers (``_NUMBER``, finite); ``ScenarioError`` at ``where``
    (file:line) for the first field that is not one."""
    if len(row) != len(names):
        raise ScenarioError(f"{where}: {len(row)} fields, the header has {len(names)}")
    cells = [cell.strip(BLANKS) for cell in row]
    values = list(map(float, cells)) if all(map(_NUMBER.fullmatch, cells)) else []
    if values and all(map(math.isfinite, values)):
        return values
    name, cell = next((n, c) for n, c in zip(names, cells)
                      if not (_NUMBER.fullmatch(c) and math.isfinite(float(c))))
    what = "a finite number" if _NUMBER.fullmatch(cell) else "a number"
    raise ScenarioError(f"{where}: column {name}: {cell!r} is not {what}")


def _read_csv(path: str, text: str) -> tuple[dict[str, np.ndarray], list[int]]:
    """The columns of a CSV scenario file's ``text``, read a row at a time into one float64
    table (the rows' text is not kept), and the line each data row starts on
    (``sigma2.text.iter_lines``, the one line rule)."""
    reader = csv.reader(line + "\n" for line in iter_lines(text))
    names: list[str] | None = None
    values, lines = array.array("d"), array.array("q")
    end = 0                                  # the line the last record ended on
    try:
        for row in reader:
            line, end = end + 1, reader.line_num
            if not row or row[0].lstrip().startswith("#"):
                continue
            if names is None:
                names = [h.strip() for h in row]
                saved = _saved_flight(names)
                _check_names(f"{path}:{line}", names if saved is None else list(saved.values()))
                header_line = line
                continue
            if len(lines) == MAX_FILE_FRAMES:
                raise ScenarioError(f"{path}:{line}: more than {MAX_FILE_FRAMES:,} data rows, "
                                    "the most frames a scenario file may hold")
            values.extend(_cell_values(f"{path}:{line}", names, row))
            lines.append(line)
    except csv.Error as exc:
        raise ScenarioError(f"{path}:{reader.line_num}: cannot read as CSV ({exc})") from None
    if names is None:
        raise ScenarioError(f"{path}: empty (expected a header row of column names)")
    if not lines:
        raise ScenarioError(f"{path}: no data rows after the header (line {header_line})")
    table = np.frombuffer(values, dtype=np.float64).reshape(len(lines), len(names))
    kept = {n: n for n in names} if saved is None else saved
    return {kept[n]: table[:, i] for i, n in enumerate(names) if n in kept}, lines.tolist()


def read_history(path: str) -> History:
    """A scenario file -> History. One ``ScenarioError`` naming the file and the column and
    where (CSV: ``file:line``; NPZ: the element; both with the frame) for the first problem:
    unknown, repeated or missing column, a cell that is not a number (ASCII digits), a
    non-finite value, a discrete that is not 0/1, ``t`` not at the frame times.
    ``path``: a str or ``os.PathLike`` (``kss747.checks.path``)."""
    path = checks.path(path, "scenario file")
    columns, lines = _read_columns(path)
    lengths = {len(c) for c in columns.values()}
    if len(lengths) != 1 or 0 in lengths:
        raise ScenarioError(f"{path}: the columns must have one common, non-zero length "
                            f"(found {sorted(lengths)})")
    frames = lengths.pop()

    def at(name: str, k: int) -> str:
        """Where frame k of column ``name`` is: its CSV line, or its NPZ element."""
        if lines:
            return f"{path}:{lines[k]}: column {name} (frame {k})"
        return f"{path}: column {name}, element {k} (frame {k})"
    for name, col in columns.items():
        bad = ~np.isfinite(col)
        if bad.any():
            k = int(np.argmax(bad))
            raise ScenarioError(f"{at(name, k)}: {col[k]} is not a finite number")
    t = frame_times(frames * FRAME_S)
    if "t" in columns:
        off = np.abs(columns["t"] - t) > TIME_TOLERANCE_S
        if off.any():
            k = int(np.argmax(off))
            raise ScenarioError(f"{at('t', k)}: {columns['t'][k]} s, expected {t[k]:.2f} s "
                                f"(one row per {FRAME_S} s frame from 0)")
    discretes = {}
    for name in DISCRETES:
        col = columns.get(name, np.zeros(frames))
        bad = (col != 0) & (col != 1)
        if bad.any():
            k = int(np.argmax(bad))
            raise ScenarioError(f"{at(name, k)}: {col[k]} (a discrete is 0 or 1)")
        discretes[name] = col.astype(bool)
    si = {name: columns[name] for name in REQUIRED_COLUMNS}
    si["BUMPS"] = columns.get("BUMPS", np.zeros(frames))
    derived = accelerations_from_forces(si, discretes["on_ground"])
    for name, value in derived.items():
        si[name] = columns.get(name, value)
    si = {name: si[name] for name in INPUT_SYMBOLS}
    aircraft = {name: columns[name] for name in AIRCRAFT_KEYS if name in columns}
    return History(t=t, si=si, discretes=discretes, aircraft=aircraft,
                   meta={"scenario": path, "file": path}, rows=tuple(lines or ()))


def file_scenario(path: str) -> Scenario:
    """A scenario read from a CSV / NPZ file (read once, checked before any run)."""
    path = checks.path(path, "scenario file")
    history = read_history(path)
    return Scenario(path, f"file {path} ({history.frames} frames)",
                    lambda seconds: first_frames(history, seconds), kind="file",
                    seconds=history.frames * FRAME_S)
