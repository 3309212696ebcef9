"""Batch sweeps: scenarios x variants flown on every core or on a Dask cluster, one table.

A spec (TOML or JSON, docs/sweeps.md) names scenarios and variants;
``load_spec`` checks it and expands it into ``Run`` records (plain, picklable data: ``spec``).
``fly_run`` flies one run and returns its metrics as one table row, or the row of its error
(``metrics``; the constants a variant patches: ``constants``). ``run_sweep`` runs them all in
local processes or on ``dask.distributed`` (``running``, ``cluster``) and returns a ``Result``
whose ``Table`` (rows in run order, so local and cluster tables are identical) ``write_table``
writes as CSV or Parquet and ``read_csv`` reads back (``table``). Ctrl-C during ``run_sweep``
ends its workers and raises ``SweepInterrupted`` with the runs that finished.
"""
from kss747.cues import CUES, cue_errors  # as before: the ones in kss747.cues
from kss747.dec_constants import DecConstant, constant, dec_constants, patched_image
from kss747.errors import SpecError, SweepError, SweepInterrupted, TableError
from kss747.sweep.cluster import CLOSE_TIMEOUT_S, HANDSHAKE_TIMEOUT_S, WORKERS_TIMEOUT_S
from kss747.sweep.metrics import (
                                  COMMANDS,
                                  fly_run,
                                  metrics,
                                  scaled_history,
                                  scenario_of,
                                  stroke_used,
)
from kss747.sweep.running import MAX_WORKERS, Result, local_workers, run_sweep
from kss747.sweep.spec import (
                                  INPUT_GROUPS,
                                  MAX_DEPTH,
                                  MAX_NAME,
                                  MAX_RUNS,
                                  MAX_TEXT,
                                  SCALABLE,
                                  SPEC_LIMIT,
                                  Run,
                                  Spec,
                                  load_spec,
)
from kss747.sweep.table import (
                                  METRIC_COLUMNS,
                                  NOT_FLOWN,
                                  STATUSES,
                                  TABLE_FORMATS,
                                  Table,
                                  check_table_path,
                                  make_table,
                                  parameter_columns,
                                  parameters,
                                  parquet_bytes,
                                  read_csv,
                                  table_csv,
                                  write_table,
)

__all__ = [
    "CLOSE_TIMEOUT_S", "COMMANDS", "CUES", "DecConstant", "HANDSHAKE_TIMEOUT_S",
    "INPUT_GROUPS", "MAX_DEPTH", "MAX_NAME", "MAX_RUNS", "MAX_TEXT", "MAX_WORKERS",
    "METRIC_COLUMNS", "NOT_FLOWN", "Result", "Run", "SCALABLE", "SPEC_LIMIT", "STATUSES",
    "Spec", "SpecError", "SweepError", "SweepInterrupted", "TABLE_FORMATS", "Table",
    "TableError", "WORKERS_TIMEOUT_S", "check_table_path", "constant",
    "table_csv", "cue_errors", "dec_constants", "fly_run", "load_spec", "local_workers",
    "make_table", "metrics", "parameter_columns", "parameters", "parquet_bytes",
    "patched_image", "read_csv", "run_sweep", "scaled_history", "scenario_of", "stroke_used",
    "write_table"]
