"""The test suite never reads or writes the user's caches (docs/reliability.md#test-caches):
``conftest``'s ``run_caches`` points ``KSS747_CACHE`` and ``SIGMA2_TRANSLATE_DIR`` at the run's
temporary directory for the whole run, child processes included.

``test_a_run_leaves_the_users_caches_alone`` runs pytest in a child whose home directory is
new and empty and whose environment names no cache, on ``test_flights_and_translations_go_to
_the_runs_caches`` (which flies, translates and starts a ``kss747 fly`` child): nothing
appears under that home's ``.cache/kss747`` or ``.cache/sigma2``, and the run's own caches
under its ``--basetemp`` hold the entries.
"""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from helpers.caches import translated_run
from kss747.aircraft import cache, fly
from sigma2 import translate

REPO = Path(__file__).resolve().parents[2]
FLOWN = [cache.path_for(cache.cache_key(name, 10, {})).name for name in ("roll", "touchdown")]
"""The entries of the flights of ``test_flights_and_translations_go_to_the_runs_caches``
(0.5 s: 10 frames; neither takes parameters)."""


def test_flights_and_translations_go_to_the_runs_caches(tmp_path_factory):
    base = tmp_path_factory.getbasetemp()
    flights, translations = cache.cache_dir(), translate.cache_directory()
    assert base in flights.parents and base in translations.parents
    fly("roll", 0.5)
    assert translated_run(translations)
    done = subprocess.run([sys.executable, "-c", "from kss747.cli import cli; cli()", "fly",
                           "--scenario", "touchdown", "--seconds", "0.5"],
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    for name in FLOWN:                                  # roll, and the child's flight
        assert (flights / name).is_file(), name
    assert list(translations.glob("blocks-*.o"))


def test_a_run_leaves_the_users_caches_alone(tmp_path):
    home = tmp_path / "home"
    home.mkdir()
    env = {k: v for k, v in os.environ.items()
           if k not in ("KSS747_CACHE", "SIGMA2_TRANSLATE_DIR", "XDG_CACHE_HOME")}
    env.update(HOME=str(home), PYTHONPATH=str(REPO))
    base = tmp_path / "run"
    here = Path(__file__).resolve().relative_to(REPO / "tests").as_posix()
    test = f"{here}::test_flights_and_translations_go_to_the_runs_caches"
    done = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                           f"--basetemp={base}", test], cwd=REPO / "tests", env=env,
                          capture_output=True, text=True, timeout=1200)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    assert not (home / ".cache" / "kss747").exists()
    assert not (home / ".cache" / "sigma2").exists()
    assert {p.name for p in base.glob("caches*/kss747/flown-*.npz")} == set(FLOWN)  # (+ link)
    assert list(base.glob("caches*/translated/blocks-*.o"))
