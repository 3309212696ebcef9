"""No silent waits: the one-line notice of a first compile (sigma2.notices), given only when a
compile really starts; compare's progress per scenario on stderr; --version."""
from __future__ import annotations

import json
from importlib.metadata import version

import pytest
from click.testing import CliRunner

from kss747 import harness
from kss747.cli import cli
from sigma2 import notices, translate
from sigma2.cli import main as sigma2_main


@pytest.fixture
def heard(monkeypatch):
    """The notices this process gives from now on, as if none had been given yet."""
    monkeypatch.setattr(notices, "_said", [])
    got: list[str] = []
    with notices.listen(got.append):
        yield got


def test_a_real_numba_compile_gives_the_notice_once(heard):
    from numba import njit

    @njit
    def fresh(x):
        return x + 1

    harness.fly("rest", 0.05)          # (a cold cache compiles here, and says so)
    heard.clear()
    notices._said.clear()
    harness.fly("rest", 0.05)          # compiled already: numba raises no compile event
    assert heard == []
    assert fresh(1) == 2               # numba compiles: its numba:compile event
    assert heard == [notices.COMPILING.format(seconds=notices.SECONDS)]
    assert fresh(2.0) == 3.0           # another compile: nothing more said
    assert len(heard) == 1


def test_the_translator_gives_it_when_its_cache_lacks_the_entry(heard, tmp_path, monkeypatch):
    monkeypatch.setenv("SIGMA2_TRANSLATE_DIR", str(tmp_path / "translated"))
    assert translate._kept("probe.o", lambda: b"code") == b"code"
    assert len(heard) == 1
    monkeypatch.setattr(notices, "_said", [])
    assert translate._kept("probe.o", lambda: b"other") == b"code"      # kept: no compile
    assert len(heard) == 1


def test_without_a_listener_the_library_says_nothing(monkeypatch, capsys):
    monkeypatch.setattr(notices, "_said", [])
    notices.compiling()
    assert capsys.readouterr() == ("", "") and notices._said == []


@pytest.mark.parametrize("terminal", [True, False])
def test_the_command_line_shows_it_on_a_terminal_stderr_only(monkeypatch, terminal):
    monkeypatch.setattr(notices, "_said", [])
    monkeypatch.setattr(notices, "is_terminal", lambda: terminal)
    original = harness.fly

    def compiling_fly(*args, **kwargs):
        notices.compiling()
        return original(*args, **kwargs)
    monkeypatch.setattr(harness, "fly", compiling_fly)
    r = CliRunner().invoke(cli, ["fly", "--scenario", "rest", "--seconds", "0.1"])
    assert r.exit_code == 0, r.output
    assert r.stderr.startswith("compiling the emulator, once per machine") is terminal
    assert "compiling" not in r.stdout


def test_compare_reports_each_scenario_on_stderr_and_keeps_stdout_json():
    r = CliRunner().invoke(cli, ["compare", "--scenario", "rest", "--seconds", "0.5",
                                  "--json"])
    assert r.exit_code == 0, r.stderr
    assert "compare: 1 of 1 done: rest (within its bounds)" in r.stderr.splitlines()
    json.loads(r.stdout)


@pytest.mark.parametrize("cli, name", [(cli, "kss747"), (sigma2_main, "sigma2")])
def test_version_from_the_package_metadata(cli, name):
    r = CliRunner().invoke(cli, ["--version"])
    assert r.exit_code == 0 and r.output == f"{name}, version {version('sigma2-kss747')}\n"
