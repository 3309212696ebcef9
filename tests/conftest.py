"""Shared fixtures: the run's own caches (never the user's), a machine factory that runs
programs on each engine: the reference interpreter, the compiled interpreter, and the translated
code (machines whose tier policy, ``Machine(translate_after=0)``, translates from the first
instruction)."""
from __future__ import annotations

import os
import signal

import pytest
from hypothesis import HealthCheck, settings

from sigma2 import Machine, isa
from sigma2.isa import register_number
from sigma2.machine import DEFAULT_TRANSLATE_AFTER

# No hypothesis outcome depends on how fast the machine is: no per-example deadline and no
# too-slow health check (CI runs on busy machines and quiet ones alike).
settings.register_profile("any-machine", deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("any-machine")

# Nor on how the suite was started: a background job of a shell without job control (or
# nohup) starts with SIGINT ignored, and every child would inherit that; the Ctrl-C tests need
# Python's own handler here and the default one in the children (an exec resets a handler).
if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)


CACHE_SETTINGS = {"KSS747_CACHE": "kss747", "SIGMA2_TRANSLATE_DIR": "translated",
                  "KSS747_CACHE_LIMIT": None, "SIGMA2_TRANSLATE_LIMIT": None}
"""The caches' settings for the whole run: a directory under the run's temporary directory
(None: unset, the default limits)."""


@pytest.fixture(autouse=True, scope="session")
def run_caches(tmp_path_factory):
    """The flight cache and the translation cache of this run: empty at its start, shared by
    all its tests (each flight is flown once per run) and by every child process they start
    (set in ``os.environ``, which children inherit; a test that builds its own environment
    names its caches itself). The user's caches (``~/.cache/kss747``,
    ``~/.cache/sigma2``) are never read or written (``test_private_caches``). Tests that
    plant or damage entries still point these at their own ``tmp_path``."""
    root = tmp_path_factory.mktemp("caches")
    saved = {name: os.environ.get(name) for name in CACHE_SETTINGS}
    for name, where in CACHE_SETTINGS.items():
        if where is None:
            os.environ.pop(name, None)
        else:
            os.environ[name] = str(root / where)
    yield root
    for name, value in saved.items():
        if value is None:
            os.environ.pop(name, None)
        else:
            os.environ[name] = value


class Bench:
    """Set up a machine, put words in memory, execute on the interpreter under test."""

    def __init__(self, fast: bool, translate_after: int = DEFAULT_TRANSLATE_AFTER):
        self.fast, self.translate_after = fast, translate_after

    def machine(self, program=(), at=0x0400, memory=None, ov=0, c=0, memory_words=65536,
                **registers) -> Machine:
        m = Machine(memory_words=memory_words, translate_after=self.translate_after)
        m.load_words(at, list(program))
        for address, word in (memory or {}).items():
            m.mem[address] = word & isa.WORD_MASK
        m.p = at
        for name, value in registers.items():
            m.regs[register_number(name)] = value & isa.WORD_MASK
        m.ov, m.c = ov, c
        return m

    def run(self, program, steps=1, **kw) -> Machine:
        m = self.machine(program, **kw)
        m.run(max_instructions=steps, fast=self.fast)
        return m


@pytest.fixture(params=["cpu", "fast", "translated"])
def bench(request, monkeypatch, tmp_path) -> Bench:
    if request.param == "translated":
        monkeypatch.setenv("SIGMA2_TRANSLATE_DIR", str(tmp_path))
        return Bench(True, translate_after=0)
    return Bench(request.param != "cpu")


@pytest.fixture
def flight_cache(tmp_path, monkeypatch):
    """A private, not yet existing flight cache directory (``KSS747_CACHE``): the flights of
    the test are flown afresh and stored there, never in the user's cache."""
    directory = tmp_path / "kss747"
    monkeypatch.setenv("KSS747_CACHE", str(directory))
    return directory


@pytest.fixture
def scenario_csv(tmp_path):
    """``scenario_csv(name)``: writes a valid scenario file ``tmp_path/name`` (the ``rest``
    scenario's required columns, 0.5 s) and returns its path."""
    def write(name: str = "good.csv"):
        import numpy as np

        from kss747 import kinematic_scenarios, scenario_files
        history = kinematic_scenarios.rest(0.5)
        columns = {k: history.si[k] for k in scenario_files.REQUIRED_COLUMNS}
        np.savetxt(tmp_path / name, np.column_stack(list(columns.values())), delimiter=",",
                   header=",".join(columns), comments="")
        return tmp_path / name
    return write
