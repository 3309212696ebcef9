"""A sweep on a ``dask.distributed`` cluster (``kss747 sweep --dask ADDRESS``), every wait
bounded and every failure one ``SweepError`` naming the address:

- the handshake: before a client connects, ``handshake`` opens one connection with
  distributed's own comm: at most ``HANDSHAKE_TIMEOUT_S`` to reach the address, as long again
  for the scheduler's greeting (distributed alone waits for it forever, and reads an HTTP
  server's answer as the length of a message: "Unable to allocate 3.07 EiB"). Nothing
  listening, a peer that says nothing, or an answer that is not the Dask protocol is refused
  before any run is sent;
- the workers: the sweep waits at most ``WORKERS_TIMEOUT_S`` for a first worker (SweepError),
  and when no run has finished for that long and the cluster has no worker (or its scheduler
  does not answer), the runs not finished become rows of status ``error``: finished rows are
  never lost;
- the end (also by Ctrl-C): the client is closed within ``CLOSE_TIMEOUT_S``, which releases
  every run not finished (the scheduler forgets them).
"""
from __future__ import annotations

import asyncio
import threading
import time
from typing import Callable, Iterator

from kss747.errors import Kss747ArgumentTypeError, SweepError
from kss747.interrupts import held
from kss747.sweep.metrics import error_row

HANDSHAKE_TIMEOUT_S = 10.0
"""s: the longest wait to reach the scheduler, and then to read its greeting."""
WORKERS_TIMEOUT_S = 30.0
"""s: the longest wait for a first worker, and the longest a sweep waits with no worker."""
CLOSE_TIMEOUT_S = 2.0
"""s: the longest wait to close the client."""
POLL_S = 0.1
"""s: how often the sweep looks for finished runs (Ctrl-C is seen at once all the same)."""


def _distributed():
    try:
        import dask.distributed as distributed  # deferred: optional extra [dask]
    except ImportError:
        raise SweepError("--dask needs dask.distributed: pip install 'sigma2-kss747[dask]'"
                         ) from None
    return distributed


def handshake(address: str) -> None:
    """Refuse (SweepError) an address where nothing can be reached within
    ``HANDSHAKE_TIMEOUT_S`` (distributed retries a refused connection that long), or where no
    Dask scheduler greets the connection within as long again; the wait runs in a daemon
    thread, so Ctrl-C ends it at once."""
    from distributed.comm import connect  # deferred: optional extra [dask]

    async def greet() -> None:                   # (connect: OSError after the first bound)
        comm = await asyncio.wait_for(connect(address, timeout=HANDSHAKE_TIMEOUT_S),
                                      2 * HANDSHAKE_TIMEOUT_S)
        await comm.close()

    outcome: list[BaseException | None] = []

    def probe() -> None:
        try:
            asyncio.run(greet())
            outcome.append(None)
        except BaseException as exc:             # reported by the caller's thread
            outcome.append(exc)

    thread = threading.Thread(target=probe, name="kss747 Dask handshake", daemon=True)
    thread.start()
    thread.join(2 * HANDSHAKE_TIMEOUT_S + CLOSE_TIMEOUT_S)
    exc = outcome[0] if outcome else TimeoutError()
    if exc is None:
        return
    if isinstance(exc, (TimeoutError, asyncio.TimeoutError)):
        raise SweepError(f"{address}: no Dask scheduler answered within "
                         f"{HANDSHAKE_TIMEOUT_S:g} s (a peer there accepts connections but says "
                         "nothing in the Dask protocol)")
    if isinstance(exc, OSError):
        raise SweepError(f"cannot reach the Dask scheduler at {address}: {exc}")
    if isinstance(exc, ValueError):
        raise SweepError(f"{address}: not a Dask scheduler address: {exc}")
    raise SweepError(f"{address}: not a Dask scheduler: its answer is not the Dask protocol")


def client(address: str):
    """A client of the Dask scheduler at ``address``, after ``handshake``."""
    distributed = _distributed()
    handshake(address)
    try:
        return distributed.Client(address, timeout=HANDSHAKE_TIMEOUT_S, set_as_default=False)
    except Exception as exc:                     # whatever the client met: one message
        raise SweepError(f"cannot reach the Dask scheduler at {address}: {exc}") from None


def _has_workers(dask_client) -> bool:
    try:
        return bool(dask_client.nthreads(callback_timeout=HANDSHAKE_TIMEOUT_S))
    except Exception:                            # the scheduler does not answer: none either
        return False


def results(address: str, runs, job: Callable) -> Iterator[tuple[int, dict, str | None]]:
    """(run index, row, worker) of each run as it finishes, ``job(run)`` on the cluster at
    ``address`` (module docstring: the bounds)."""
    distributed = _distributed()
    dask_client = client(address)
    try:
        try:
            dask_client.wait_for_workers(1, timeout=WORKERS_TIMEOUT_S)
        except (TimeoutError, asyncio.TimeoutError):
            raise SweepError(f"the Dask scheduler at {address} has no worker: none joined "
                             f"within {WORKERS_TIMEOUT_S:g} s (start one: dask worker "
                             f"{address})") from None
        try:
            futures = dask_client.map(job, list(runs), pure=False)
        except TypeError as exc:                 # distributed could not serialize the job
            raise Kss747ArgumentTypeError(f"flyer cannot be sent to the Dask workers: "
                                          f"{exc.args[0]}") from None
        index = {f.key: run.index for f, run in zip(futures, runs)}
        done = distributed.as_completed(futures, loop=dask_client.loop, with_results=True,
                                        raise_errors=False)
        left, last = set(index), time.monotonic()
        while left:
            batch = done.next_batch(block=False)
            for f, outcome in batch:
                left.discard(f.key)
                if isinstance(outcome, BaseException):   # lost worker, unpicklable result
                    yield index[f.key], error_row(outcome), None
                else:
                    yield (index[f.key], *outcome)
            if batch:
                last = time.monotonic()
            elif time.monotonic() - last > WORKERS_TIMEOUT_S:
                if not _has_workers(dask_client):
                    for key in sorted(left, key=index.get):
                        yield index[key], error_row(SweepError(
                            f"not flown: the Dask cluster at {address} has had no worker for "
                            f"{WORKERS_TIMEOUT_S:g} s")), None
                    return
                last = time.monotonic()
            time.sleep(POLL_S)
    finally:
        with held():
            dask_client.close(timeout=CLOSE_TIMEOUT_S)
