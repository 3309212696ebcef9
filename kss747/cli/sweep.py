"""``kss747 sweep``: a sweep of scenarios x variants into one table."""
from __future__ import annotations

import sys

import click

from kss747 import catalog, sweep
from kss747.cli.common import fails_cleanly, outputs
from kss747.outputs import CommandOutputs
from sigma2.options import Count


@click.command("sweep")
@click.argument("spec", type=click.Path(dir_okay=False))
@click.option("--out", type=click.Path(dir_okay=False),
              help="Write the table to exactly FILE: .csv, or .parquet (needs pyarrow). "
                   "Default: CSV on standard output.")
@click.option("--dask", "address", metavar="ADDRESS",
              help="Run on the Dask scheduler at ADDRESS (tcp://host:8786) instead of locally.")
@click.option("--workers", type=Count(1, 1024),
              help="Local worker processes (default: one per core; never more than the runs; "
                   "not with --dask).")
@fails_cleanly
def sweep_cmd(spec: str, out: str | None, address: str | None, workers: int | None) -> None:
    """Fly every scenario x variant of the sweep SPEC (TOML or JSON) and write one table of
    per-run metrics; prints the throughput in flight-hours per wall-hour. Ctrl-C stops it: the
    finished runs are written, the others as rows of status 'interrupted'."""
    if address is not None and not address.strip():
        raise click.UsageError("--dask: no address given (e.g. tcp://127.0.0.1:8786)")
    if address is not None and workers is not None:
        raise click.UsageError("--workers is for local runs; a Dask cluster has its own")
    plan = sweep.load_spec(spec)
    inputs = [spec, *catalog.scenario_files(dict.fromkeys(r.scenario for r in plan.runs))]
    with outputs({"--out": out or "-"}, inputs) as files:  # -: stdout, docs/reliability.md#outputs
        if not files.to_stdout:
            sweep.check_table_path(out)
        where = (f"the Dask cluster at {address}" if address else
                 f"{sweep.local_workers(workers, len(plan.runs))} local worker process(es)")
        click.echo(f"kss747 sweep: {len(plan.runs)} runs of {spec} on {where}", err=True)
        try:
            with click.progressbar(length=len(plan.runs), label="runs", file=sys.stderr,
                                   show_pos=True) as bar:
                result = sweep.run_sweep(plan, workers=workers, address=address,
                                         progress=bar.update)
        except sweep.SweepInterrupted as stop:
            kept = stop.result
            _put_table(sweep, files, out, kept.table)
            raise KeyboardInterrupt(
                f"{stop}; table {_table_place(files, out)}; "
                f"{len(kept.table.rows) - kept.finished} not flown (status interrupted)"
            ) from None
        _put_table(sweep, files, out, result.table)
    click.echo(f"table {_table_place(files, out)}", err=True)
    click.echo(f"{len(plan.runs)} runs ({result.failed} failed), {result.flown_s / 3600:.4f} "
               f"flight-hours in {result.wall_s:.1f} s wall on {result.workers} worker "
               f"process(es): {result.flight_hours_per_wall_hour:.1f} flight-hours per "
               "wall-hour", err=True)


def _put_table(sweep, files: CommandOutputs, out: str | None, table) -> None:
    """Write the table through the command's outputs and put it in place (``commit``)."""
    if files.to_stdout:
        files.write(out or "-", sweep.table_csv(table))
    else:
        sweep.write_table(out, table, write=files.write)
    files.commit()


def _table_place(files: CommandOutputs, out: str | None) -> str:
    return "written to standard output" if files.to_stdout else f"written to {out}"
