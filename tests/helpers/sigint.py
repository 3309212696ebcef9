"""A sigma2 command run in a child and stopped with SIGINT (test_sigint, test_commit)."""
from __future__ import annotations

import os
import signal
import subprocess
import time

PATIENCE_S = 120          # start-up (imports, numba cache) on a loaded machine
PROMPT_S = 10             # from SIGINT to exit: the loop returns every 10^7 instructions



def interrupt(args: list[str]) -> tuple[int, str, float]:
    """Start a child, wait for its "running" line (said from inside its run), SIGINT it, then
    let it go on; (exit status, stdout, seconds from the signal to the exit)."""
    child = subprocess.Popen(args, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + PATIENCE_S
        line = child.stdout.readline()
        assert line.strip() == "running" and time.monotonic() < deadline, line
        os.kill(child.pid, signal.SIGINT)
        sent = time.monotonic()
        child.stdin.write("go on\n")
        child.stdin.flush()
        out, err = child.communicate(timeout=PROMPT_S)
        return child.returncode, out + err, time.monotonic() - sent
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
