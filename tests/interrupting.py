"""Sending Ctrl-C to a child process, as a terminal does, without racing it: the child says
"running" (or another line) from inside its run and waits; only then does the parent send
SIGINT to the child's process group. Timeouts are hang guards only. Used by the kss747
interrupt tests (tests/kss747/cli/test_kss747_sigint.py, tests/kss747/sweep/test_sweep_dask.py)."""
from __future__ import annotations

import os
import queue
import signal
import subprocess
import sys
import textwrap
import threading
import time

import psutil

from kss747 import cli

TESTS = os.path.dirname(os.path.abspath(__file__))
TESTS_ON_PATH = {"PYTHONPATH": os.pathsep.join(
    [os.path.dirname(TESTS), TESTS, *filter(None, [os.environ.get("PYTHONPATH")])])}
"""A child's environment in which this directory's helper modules (``blocking_flyers``) can be
imported, by the child and by the worker processes it starts; the repository is on it too, or
``tests/kss747`` would be imported as an empty ``kss747`` (tests/test_layout.py)."""
PATIENCE_S = 300          # start-up and the first runs on a loaded machine: a hang guard
EXIT_S = 300              # from SIGINT to the exit: a hang guard only (60 s tripped once at
                          # load 6); how prompt the exit is: tools/bench/ctrl_c.py (< 2 s)

INSIDE = textwrap.dedent("""
    import importlib, sys

    def inside(module, name, nth=1):
        '''Patch module.name (a dotted attribute path): its nth call says "running" and waits
        for the parent's line, then every call runs as before.'''
        owner = importlib.import_module(module)
        *path, last = name.split(".")
        for part in path:
            owner = getattr(owner, part)
        original, calls = getattr(owner, last), [0]

        def patched(*args, **kwargs):
            calls[0] += 1
            if calls[0] == nth:
                print("running", flush=True)
                sys.stdin.readline()
            return original(*args, **kwargs)
        setattr(owner, last, patched)
""")


def session(pid: int) -> list[psutil.Process]:
    """The live (not zombie) processes of the session ``pid`` leads."""
    found = []
    for p in psutil.process_iter():
        try:
            if os.getsid(p.pid) == pid and p.status() != psutil.STATUS_ZOMBIE:
                found.append(p)
        except (OSError, psutil.Error):
            pass
    return found


def _collect(stream, into: list, arrived: queue.Queue) -> None:
    for line in stream:
        into.append(line)
        arrived.put(line)
    arrived.put(None)                      # the end: nothing more can arrive


def interrupt(script: str, env: dict | None = None, ready=("running",), signals: int = 1,
              group: bool = True, before=None) -> tuple[int, str, str]:
    """Run ``script`` in a child leading its own session; when it has printed every line of
    ``ready`` (and ``before()``, if given, has returned True), send SIGINT ``signals`` times
    (to its process group, as a terminal does, or to the child alone); (exit status, stdout,
    stderr). Asserts that nothing of the session is left running afterwards. Both pipes are
    read all along (by threads), so a child never blocks on a full pipe."""
    child = subprocess.Popen([sys.executable, "-c", script], stdin=subprocess.PIPE,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             start_new_session=True, env={**os.environ, **(env or {})})
    out, err, arrived = [], [], queue.Queue()
    readers = [threading.Thread(target=_collect, args=(pipe, into, q), daemon=True)
               for pipe, into, q in ((child.stdout, out, arrived), (child.stderr, err,
                                                                     queue.Queue()))]
    for reader in readers:
        reader.start()
    try:
        deadline, seen = time.monotonic() + PATIENCE_S, set()
        while not set(ready) <= seen:
            try:
                line = arrived.get(timeout=max(0.0, deadline - time.monotonic()))
            except queue.Empty:
                raise AssertionError(f"never ready: {out} {err}") from None
            if line is None:       # its output closed: it cannot get ready (a failed import)
                child.wait(timeout=PATIENCE_S)
                readers[1].join(timeout=PATIENCE_S)
                raise AssertionError(f"ended before it was ready: {out} {err}")
            seen.add(line.strip())
        assert before is None or before(), f"the child never got inside its run: {out} {err}"
        for _ in range(signals):
            (os.killpg if group else os.kill)(child.pid, signal.SIGINT)
        try:
            child.stdin.write("go on\n")
            child.stdin.flush()
        except BrokenPipeError:            # it stopped at once, without reading the line
            pass
        child.wait(timeout=EXIT_S)
        for reader in readers:
            reader.join(timeout=EXIT_S)
        deadline = time.monotonic() + EXIT_S
        while session(child.pid) and time.monotonic() < deadline:
            time.sleep(0.1)
        left = session(child.pid)
        assert not left, [p.as_dict(["pid", "status", "cmdline"]) for p in left]
        return child.returncode, "".join(out), "".join(err)
    finally:
        try:
            os.killpg(child.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        child.wait()


def assert_interrupted(status: int, err: str, command: str) -> str:
    """Exit 130 and exactly one line, the last, saying what was interrupted; the line."""
    assert status == cli.INTERRUPTED == 130, err
    assert "Traceback" not in err and "Aborted!" not in err, err
    said = [line for line in err.splitlines() if line.startswith("interrupted")]
    assert len(said) == 1 and err.splitlines()[-1] == said[0], err
    assert said[0].startswith(f"interrupted (Ctrl-C): kss747 {command} stopped"), said
    return said[0]


def kss747(*args: str) -> str:
    """The script's end: the kss747 program itself (its console script's entry point), with
    this command line."""
    return (f"sys.argv = ['kss747', *{list(args)!r}]\n"
            "from kss747.__main__ import start\nstart()\n")
