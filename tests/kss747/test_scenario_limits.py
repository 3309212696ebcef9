"""Scenario files within their limits are read in bounded memory (docs/reliability.md#inputs: a 256
MiB CSV within the documented limit took 6 GB and failed). Rule
(docs/reliability.md#scenario-csv-files-in-bounded-memory): a CSV is read a row at a time into one
float64 table, its rows' text never kept (about twice the file's size at the peak, the text and its
bytes while it is decoded), at most ``MAX_FILE_FRAMES`` rows; an NPZ file's arrays are bounded by
``kss747.npzfile`` and the same frame count."""
from __future__ import annotations

import tracemalloc

import numpy as np
import pytest

from kss747 import scenario_files as SF
from kss747 import scenarios as S

COLUMNS = ("t", *SF.REQUIRED_COLUMNS, *S.DISCRETES, *S.AIRCRAFT_KEYS)


def scenario_csv(rows: int) -> str:
    """A CSV of every required column, the discretes and the aircraft channels: ``rows``
    frames of full-precision floats (as ``kss747 fly --csv`` writes them)."""
    rng = np.random.default_rng(7)
    table = rng.normal(size=(rows, len(COLUMNS))) * 1e-3
    table[:, 0] = np.arange(rows) * S.FRAME_S
    for name in ("VCSAB", "VCSB", "VCSPB"):
        table[:, COLUMNS.index(name)] = 1.0
    for name in S.DISCRETES:
        table[:, COLUMNS.index(name)] = np.arange(rows) % 2
    return ",".join(COLUMNS) + "\n" + "".join(",".join(map(repr, row)) + "\n"
                                              for row in table.tolist())


def test_a_csv_is_read_in_about_twice_its_size(tmp_path):
    """The reader before took over 9 times the file's size (every cell a str in a list of
    rows, then a list of floats); now the text, and the table of floats."""
    path = tmp_path / "s.csv"
    path.write_text(scenario_csv(5000))
    size = path.stat().st_size
    tracemalloc.start()
    try:
        history = SF.read_history(str(path))
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert history.frames == 5000 and size > 3_000_000
    assert peak < 3 * size, f"peak {peak:,} bytes for a file of {size:,}"


def test_a_csv_of_more_frames_than_the_limit_is_refused_at_that_row(tmp_path, monkeypatch):
    monkeypatch.setattr(SF, "MAX_FILE_FRAMES", 3)
    path = tmp_path / "s.csv"
    path.write_text("# four rows\n" + scenario_csv(4))
    with pytest.raises(S.ScenarioError, match=r"s.csv:6: more than 3 data rows, the most "
                                              "frames a scenario file may hold"):
        SF.read_history(str(path))
    path.write_text(scenario_csv(3))
    assert SF.read_history(str(path)).frames == 3


def test_csv_errors_are_at_the_file_line_after_a_quoted_line_break(tmp_path):
    """A quoted field may hold a line break (csv): a later error is on the line of the file
    (editors, ``grep -n``), not the record's number."""
    text = scenario_csv(3).splitlines(keepends=True)
    path = tmp_path / "s.csv"
    path.write_text('"# a comment\nin two lines"\n' + "".join(text[:3])
                    + text[3].replace("0.1", "zz", 1))
    with pytest.raises(S.ScenarioError, match=r"s.csv:6: column t: 'zz' is not a number"):
        SF.read_history(str(path))
