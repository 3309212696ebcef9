"""Sweep flyers for the interrupt and Dask tests, found by reference (``module.function``) in
the worker processes and in this process's Dask workers (tests' directory on PYTHONPATH).

- ``printing``: runs below ``FINISHED`` are flown; every other run says "running N" on stdout
  and waits until its worker process is ended;
- ``waiting``: run 0 is flown; every other run sets ``STARTED`` and waits for ``RELEASE``
  (both ``threading.Event``s of this process: a Dask worker thread of the test's cluster).
"""
from __future__ import annotations

import os
import threading
import time

from kss747.sweep import fly_run

FINISHED = 2
STARTED, RELEASE = threading.Event(), threading.Event()
WAIT_S = 600                   # a hang guard: the test ends the wait long before


def printing(run):
    if run.index < FINISHED:
        return fly_run(run)
    os.write(1, f"running {run.index}\n".encode())   # one write: lines of processes never mix
    time.sleep(WAIT_S)
    raise RuntimeError("the sweep never ended this worker")


def waiting(run):
    if run.index > 0:
        STARTED.set()
        RELEASE.wait(WAIT_S)
    return fly_run(run)


def reset() -> None:
    STARTED.clear()
    RELEASE.clear()
