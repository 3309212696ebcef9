"""Running a sweep: every run of a spec in local worker processes or on a Dask cluster, into
one table (rows in run order, so local and cluster tables are identical).

Local workers are spawned (fresh interpreters: no state or thread of the caller is inherited;
numba loads its compiled code from the on-disk cache), each launch held
(``kss747.interrupts.held``): a worker, and the resource tracker, start with SIGINT blocked, so a
terminal's Ctrl-C, which reaches the whole process group, is for the sweep's own process alone.
Ctrl-C (``KeyboardInterrupt`` in the calling thread) then ends the sweep at once: the runs not
started are cancelled, the worker processes terminated (SIGTERM), the pool's threads joined, and
``SweepInterrupted`` carries the ``Result`` of the runs that finished (the others are rows of
status ``interrupted``). Ending the workers is held too: a second Ctrl-C waits until they are
gone, so no worker or resource tracker outlives the sweep's process.
"""
from __future__ import annotations

import concurrent.futures
import contextlib
import functools
import multiprocessing
import os
import pickle
import socket
import time
from dataclasses import dataclass
from typing import Callable, Iterator

from kss747 import checks
from kss747.errors import Kss747ArgumentError, Kss747ArgumentTypeError, SweepError, SweepInterrupted
from kss747.frame import FRAME_S
from kss747.interrupts import held
from kss747.sweep import cluster
from kss747.sweep.metrics import error_row, fly_run
from kss747.sweep.spec import Run, Spec
from kss747.sweep.table import Table, make_table

MAX_WORKERS = 1024
"""The most local worker processes a sweep starts."""


@dataclass(frozen=True)
class Result:
    """A sweep's outcome: the table, wall time (s), flight time flown (s, runs that ran),
    the worker processes that flew at least one run, and whether Ctrl-C stopped it."""

    table: Table
    wall_s: float
    flown_s: float
    workers: int
    interrupted: bool = False

    @property
    def failed(self) -> int:
        return self.table.column("status").count("error")

    @property
    def finished(self) -> int:
        """Runs that ended, flown or failed (not ``interrupted``)."""
        return len(self.table.rows) - self.table.column("status").count("interrupted")

    @property
    def flight_hours_per_wall_hour(self) -> float:
        return self.flown_s / self.wall_s if self.wall_s > 0 else float("inf")


def flown(flyer: Callable[[Run], dict], run: Run) -> tuple[dict, str]:
    """In a worker: ``flyer(run)``'s row and the worker process that flew it (host:pid)."""
    return flyer(run), f"{socket.gethostname()}:{os.getpid()}"


def _end(pool: concurrent.futures.ProcessPoolExecutor) -> None:
    """End a pool at once: terminate its workers (running or idle), then join its threads
    (the pool sees its workers gone and fails what was pending)."""
    for process in list((pool._processes or {}).values()):   # (no public way before 3.14)
        process.terminate()
    pool.shutdown(wait=True, cancel_futures=True)


class _Pool(concurrent.futures.ProcessPoolExecutor):
    """A process pool of spawned workers whose every launch is held (``held``): building it
    starts the resource tracker, a submit may start a worker."""

    def __init__(self, workers: int):
        with held():
            super().__init__(max_workers=workers, mp_context=multiprocessing.get_context("spawn"))

    def submit(self, fn, /, *args, **kwargs):
        with held():
            return super().submit(fn, *args, **kwargs)


@contextlib.contextmanager
def _pool(workers: int) -> Iterator[_Pool]:
    """A ``_Pool``, shut down in order when the block ends normally, ended (``_end``) when it
    ends by an exception or Ctrl-C; both held."""
    pool = _Pool(workers)
    try:
        yield pool
    except BaseException:
        with held():
            _end(pool)
        raise
    with held():
        pool.shutdown(wait=True)


def _local(runs, workers: int, job) -> Iterator[tuple[int, dict, str | None]]:
    """(run index, row, worker) of each run as it finishes, ``job(run)`` in ``workers`` local
    processes."""
    with _pool(workers) as pool:
        futures = {pool.submit(job, run): run.index for run in runs}
        for f in concurrent.futures.as_completed(futures):
            try:
                row, who = f.result()
            except Exception as exc:      # the worker process died: that run failed
                row, who = error_row(exc), None
            yield futures[f], row, who


def local_workers(workers: int | None, runs: int) -> int:
    """The worker processes a local sweep of ``runs`` runs starts: ``workers`` (default one
    per core), never more than there are runs."""
    return max(1, min(workers or os.cpu_count() or 1, runs))


def _checked(spec, workers, address, progress, flyer):
    """The arguments of ``run_sweep``, checked before anything runs."""
    checks.instance(spec, Spec, "spec")
    for i, run in enumerate(spec.runs):
        if not isinstance(run, Run) or run.index != i:
            raise Kss747ArgumentError(f"spec.runs[{i}] must be a Run of index {i}")
    workers = checks.optional(workers, checks.integer, "workers", 1, MAX_WORKERS)
    if address is not None:
        checks.text(address, "address")
        if not address.strip():        # ("" is no address: refused, not a local run)
            raise SweepError("no Dask scheduler address given (e.g. tcp://127.0.0.1:8786)")
        if workers is not None:
            raise Kss747ArgumentError("workers is for local runs; a Dask cluster has its own")
    checks.optional(progress, checks.callable_, "progress")
    flyer = checks.callable_(fly_run if flyer is None else flyer, "flyer")
    if address is None:
        try:
            pickle.dumps(flyer)
        except Exception as exc:            # pickle raises several kinds
            raise Kss747ArgumentTypeError(f"flyer must be picklable to reach the worker "
                                          f"processes (a module-level function): {exc}"
                                          ) from None
    return workers, flyer


def run_sweep(spec: Spec, *, workers: int | None = None, address: str | None = None,
              progress: Callable[[int], None] | None = None,
              flyer: Callable[[Run], dict] | None = None) -> Result:
    """Fly every run of ``spec``: in ``workers`` local processes (1..MAX_WORKERS; default one
    per core, never more than there are runs), or on the Dask scheduler at ``address``
    (``cluster``); ``progress(1)`` after each finished run; ``flyer`` (default ``fly_run``)
    flies one run in a worker. Ctrl-C: ``SweepInterrupted`` (module docstring)."""
    workers, flyer = _checked(spec, workers, address, progress, flyer)
    results: dict[int, dict] = {}
    used: set[str] = set()
    start = time.perf_counter()
    if not spec.runs:
        return _result(spec, results, used, start, False)
    job = functools.partial(flown, flyer)
    if address is not None:
        done = cluster.results(address, spec.runs, job)
    else:
        done = _local(spec.runs, local_workers(workers, len(spec.runs)), job)
    try:
        with contextlib.closing(done):
            for index, row, who in done:
                results[index] = row
                used.update([who] if who else [])
                if progress:
                    progress(1)
    except KeyboardInterrupt:
        raise SweepInterrupted(_result(spec, results, used, start, True)) from None
    return _result(spec, results, used, start, False)


def _result(spec: Spec, results: dict, used: set, start: float, interrupted: bool) -> Result:
    table = make_table(spec, results)
    flown_s = FRAME_S * sum(r["frames"] for r in results.values() if r["status"] == "ok")
    return Result(table, time.perf_counter() - start, flown_s, len(used), interrupted)
