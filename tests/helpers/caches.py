"""Cache runs and checks shared by the cache tests (test_caches, test_cache_command,
test_fuzz_files, test_private_caches)."""
from __future__ import annotations

import contextlib
import hashlib
import os
import signal
import stat
from pathlib import Path

import numpy as np

from helpers.frames import CODE, DATA, machine_with, page0
from sigma2 import isa, tiers, translate
from sigma2.frames import run_frames

ROOT = os.geteuid() == 0


OTHER_USER = 12345
PROGRAM = [page0(isa.OP_LDA, DATA), page0(isa.OP_ADD, DATA + 1), page0(isa.OP_STA, DATA + 2)]


def mode_of(path) -> int:
    return stat.S_IMODE(os.lstat(path).st_mode)


@contextlib.contextmanager
def hang_guard(seconds: int = 60):
    """Fail (instead of hanging the suite) if the body blocks for ``seconds``."""
    def hung(signum, frame):
        raise AssertionError(f"blocked for {seconds} s")
    previous = signal.signal(signal.SIGALRM, hung)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)


def translated_run(directory) -> tuple:
    """A small frame program flown translated (from its first instruction), its translation
    compiled or loaded from the disk cache ``directory``; what it leaves."""
    saved = (os.environ.get("SIGMA2_TRANSLATE_DIR"), translate._TRANSLATIONS, translate._LAST)
    os.environ["SIGMA2_TRANSLATE_DIR"] = str(directory)
    translate._TRANSLATIONS, translate._LAST = translate.OrderedDict(), translate.OrderedDict()
    try:
        m = machine_with(PROGRAM, [], translate_after=0)
        run = run_frames(m, CODE, CODE + len(PROGRAM), [DATA], np.arange(5).reshape(5, 1) * 7,
                         [DATA + 2], fast=True)
        assert tiers.ran_translated(m)
        return run.recorded.tolist(), run.counts.tolist()
    finally:
        if saved[0] is None:
            del os.environ["SIGMA2_TRANSLATE_DIR"]
        else:
            os.environ["SIGMA2_TRANSLATE_DIR"] = saved[0]
        translate._TRANSLATIONS, translate._LAST = saved[1:]


def reference_run() -> tuple:
    m = machine_with(PROGRAM, [])
    run = run_frames(m, CODE, CODE + len(PROGRAM), [DATA], np.arange(5).reshape(5, 1) * 7,
                     [DATA + 2], fast=False)
    return run.recorded.tolist(), run.counts.tolist()


def whole_entry(path: Path) -> bool:
    data = path.read_bytes()
    return (stat.S_ISREG(os.lstat(path).st_mode) and mode_of(path) == 0o600 and len(data) > 32
            and hashlib.sha256(data[32:]).digest() == data[:32])


def digest(h) -> str:
    parts = [h.t, *h.si.values(), *h.discretes.values(), *h.aircraft.values()]
    return hashlib.sha256(b"".join(np.ascontiguousarray(x).tobytes() for x in parts)).hexdigest()
