"""docs/reliability.md#dask-peers: ``--dask`` at something that is not a working Dask cluster is one
``Error:`` line within stated bounds (``kss747.sweep.cluster``: HANDSHAKE_TIMEOUT_S,
WORKERS_TIMEOUT_S), never ``Unable to allocate 3.07 EiB``, never a hang; Ctrl-C during a Dask
sweep releases its runs on the cluster and keeps the finished ones.

The bounds are patched to 1 s: the peers here never answer or never get a worker, so the
outcome does not depend on how fast anything is."""
from __future__ import annotations

import http.server
import socketserver
import textwrap
import threading
import time

import pytest
from click.testing import CliRunner

import blocking_flyers
from interrupting import TESTS_ON_PATH, assert_interrupted, interrupt, kss747
from kss747 import sweep
from kss747.cli import cli

SPEC = 'seconds = 0.5\nscenarios = ["rest"]\n[[variants]]\nconstants = { KX1 = [-0.01, -0.02] }\n'


@pytest.fixture
def spec(tmp_path) -> str:
    path = tmp_path / "s.toml"
    path.write_text(SPEC)
    return str(path)


@pytest.fixture
def short(monkeypatch):
    monkeypatch.setattr(sweep.cluster, "HANDSHAKE_TIMEOUT_S", 1.0)
    monkeypatch.setattr(sweep.cluster, "WORKERS_TIMEOUT_S", 1.0)


class _Answer400(socketserver.BaseRequestHandler):
    def handle(self):
        self.request.recv(65536)
        self.request.sendall(b"HTTP/1.1 400 Bad Request\r\nContent-Length: 0\r\n\r\n")


class _Silent(socketserver.BaseRequestHandler):
    def handle(self):
        self.request.recv(65536)
        self.server.stopping.wait(600)           # says nothing until the test ends


def serving(handler):
    """A threaded TCP server on 127.0.0.1 and its tcp:// address (a context manager)."""
    class Server(socketserver.ThreadingTCPServer):
        daemon_threads = True
        allow_reuse_address = True
    server = Server(("127.0.0.1", 0), handler)
    server.stopping = threading.Event()
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server, f"tcp://127.0.0.1:{server.server_address[1]}"


def refused(spec: str, address: str) -> str:
    """The sweep's one Error line at ``address``; nothing flown, nothing written."""
    result = CliRunner().invoke(cli, ["sweep", spec, "--dask", address])
    assert result.exit_code == 1, result.output
    errors = [line for line in result.output.splitlines() if line.startswith("Error:")]
    assert len(errors) == 1 and "Traceback" not in result.output, result.output
    assert "runs (" not in result.output and "run,scenario" not in result.output
    return errors[0]


@pytest.mark.parametrize("handler", [_Answer400, http.server.SimpleHTTPRequestHandler])
def test_an_http_server_is_not_a_scheduler(spec, short, handler):
    """A server answering HTTP 400 (was: 'Unable to allocate 3.07 EiB'), and Python's own
    HTTP server (was: a hang): refused as not a Dask scheduler."""
    server, address = serving(handler)
    try:
        line = refused(spec, address)
    finally:
        server.stopping.set()
        server.shutdown()
    assert line.startswith(f"Error: {address}: ") and "Dask scheduler" in line, line
    assert "EiB" not in line and "allocate" not in line, line


def test_a_peer_that_says_nothing_is_refused_within_the_bound(spec, short):
    server, address = serving(_Silent)
    try:
        line = refused(spec, address)
    finally:
        server.stopping.set()
        server.shutdown()
    assert line == (f"Error: {address}: no Dask scheduler answered within 1 s (a peer there "
                    "accepts connections but says nothing in the Dask protocol)"), line


def test_an_answer_that_is_not_dask_is_refused(spec, short):
    server, address = serving(_Answer400)
    try:
        line = refused(spec, address)
    finally:
        server.shutdown()
    assert line == (f"Error: {address}: not a Dask scheduler: its answer is not the Dask "
                    "protocol"), line


def test_a_scheduler_without_workers_is_refused_within_the_bound(spec, short):
    """Was: a hang. The bound is WORKERS_TIMEOUT_S; nothing is flown or written."""
    from dask.distributed import LocalCluster
    with LocalCluster(n_workers=0, processes=False, dashboard_address=None) as cluster:
        address = cluster.scheduler_address
        line = refused(spec, address)
        assert line == (f"Error: the Dask scheduler at {address} has no worker: none joined "
                        f"within 1 s (start one: dask worker {address})"), line
        with pytest.raises(sweep.SweepError, match="has no worker"):
            sweep.run_sweep(sweep.load_spec(spec), address=address)


def test_runs_left_when_the_workers_go_are_error_rows(spec, short):
    """The only worker leaves while run 1 flies: after WORKERS_TIMEOUT_S with no run
    finished and no worker, the run not finished is an error row; run 0 is kept."""
    from dask.distributed import LocalCluster
    blocking_flyers.reset()
    finished = threading.Event()
    with LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                      dashboard_address=None) as cluster:
        worker = cluster.workers[0]

        def leave():
            if blocking_flyers.STARTED.wait(600) and finished.wait(600):
                cluster.sync(worker.close, executor_wait=False)
        threading.Thread(target=leave, daemon=True).start()
        try:
            result = sweep.run_sweep(sweep.load_spec(spec), address=cluster.scheduler_address,
                                     flyer=blocking_flyers.waiting,
                                     progress=lambda n: finished.set())
        finally:
            blocking_flyers.RELEASE.set()
    assert result.table.column("status") == ["ok", "error"]
    assert result.table.column("error")[1] == (
        f"SweepError: not flown: the Dask cluster at {cluster.scheduler_address} has had no "
        "worker for 1 s")


DASK_CHILD = textwrap.dedent("""
    import sys
    import blocking_flyers
    from kss747 import sweep
    original = sweep.run_sweep

    def run_sweep(plan, progress, **kwargs):
        def tick(n):
            progress(n)
            print("received", flush=True)
        return original(plan, progress=tick, flyer=blocking_flyers.waiting, **kwargs)
    sweep.run_sweep = run_sweep
""")


def test_ctrl_c_during_a_dask_sweep(tmp_path, spec):
    """The child's sweep runs on a LocalCluster of this process; run 1 waits inside its
    worker; Ctrl-C: exit 130, run 0 in the table, and the cluster forgets the run left."""
    from dask.distributed import LocalCluster
    out = tmp_path / "t.csv"
    blocking_flyers.reset()
    with LocalCluster(n_workers=1, threads_per_worker=2, processes=False, protocol="tcp",
                      dashboard_address=None) as cluster:             # (reached from a child)
        try:
            script = DASK_CHILD + kss747("sweep", spec, "--dask", cluster.scheduler_address,
                                         "--out", str(out))
            status, _, err = interrupt(script, env=TESTS_ON_PATH, ready=("received",),
                                       before=lambda: blocking_flyers.STARTED.wait(600))
            deadline = time.monotonic() + 60
            while cluster.scheduler.tasks and time.monotonic() < deadline:
                time.sleep(0.1)
            assert not cluster.scheduler.tasks, cluster.scheduler.tasks
        finally:
            blocking_flyers.RELEASE.set()
    line = assert_interrupted(status, err, "sweep")
    assert "1 of 2 runs finished" in line, line
    assert sweep.read_csv(out.read_text()).column("status") == ["ok", "interrupted"]
