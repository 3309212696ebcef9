"""The commit (docs/reliability.md#outputs): a failing or interrupted run leaves earlier outputs as
they were. All outputs of one command are rendered first (temporary files beside their targets;
standard output and special files written before any rename) and put in place together at the end,
with SIGINT held during the renames (``sigma2.outputs.OutputSet``, docs/reliability.md#outputs)."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap

import pytest
from click.testing import CliRunner

from kss747.cli import cli as kss747_main
from sigma2 import outputs
from sigma2.cli import main as sigma2_main
from sigma2.errors import SourceError
from sigma2.outputs import OutputSet

OK = "         LDA  1\n         END\n"
FULL = "/dev/full"
needs_full = pytest.mark.skipif(not os.path.exists(FULL), reason="no /dev/full here")


def olds(directory, *names: str) -> dict:
    """Write 'old NAME' into each file; the expected contents."""
    for name in names:
        (directory / name).write_text(f"old {name}")
    return {name: f"old {name}" for name in names}


def contents(directory) -> dict:
    return {p.name: p.read_text(errors="replace") for p in directory.iterdir()
            if p.is_file() and not p.is_symlink()}


# --- the set itself --------------------------------------------------------------------------

def test_nothing_is_replaced_before_the_commit_and_nothing_is_left_without_it(tmp_path):
    old = olds(tmp_path, "a.txt", "b.txt")
    with OutputSet({"--a": str(tmp_path / "a.txt"), "--b": str(tmp_path / "b.txt")}) as out:
        out.write(str(tmp_path / "a.txt"), "new a")
        out.write(str(tmp_path / "b.txt"), b"new b")
        now = contents(tmp_path)                                 # rendered, not in place
        assert {k: now[k] for k in old} == old and len(now) == 4   # (two temporary files)
    assert sorted(os.listdir(tmp_path)) == ["a.txt", "b.txt"] and contents(tmp_path) == old
    with OutputSet({"--a": str(tmp_path / "a.txt"), "--b": str(tmp_path / "b.txt")}) as out:
        out.write(str(tmp_path / "a.txt"), "new a")
        out.write(str(tmp_path / "b.txt"), b"new b")
        out.commit()
    assert contents(tmp_path) == {"a.txt": "new a", "b.txt": "new b"}
    assert sorted(os.listdir(tmp_path)) == ["a.txt", "b.txt"]


def test_an_undeclared_path_is_refused(tmp_path):
    from sigma2.errors import ArgumentError
    with OutputSet({"--a": str(tmp_path / "a")}) as out, pytest.raises(ArgumentError):
        out.write(str(tmp_path / "b"), "x")


@needs_full
def test_a_special_file_that_fails_comes_before_any_rename(tmp_path):
    old = olds(tmp_path, "a.txt")
    (tmp_path / "full.png").symlink_to(FULL)
    paths = {"--a": str(tmp_path / "a.txt"), "--plot": str(tmp_path / "full.png")}
    with pytest.raises(SourceError, match="full.png: cannot write: No space left on device"):
        with OutputSet(paths) as out:
            out.write(paths["--a"], "new")
            out.write(paths["--plot"], b"png")
            out.commit()
    assert contents(tmp_path) == old and sorted(os.listdir(tmp_path)) == ["a.txt", "full.png"]


def test_a_rename_that_fails_puts_back_the_files_renamed_before_it(tmp_path, monkeypatch):
    old = olds(tmp_path, "a.txt", "b.txt")
    paths = {"--a": str(tmp_path / "a.txt"), "--new": str(tmp_path / "new.txt"),
             "--b": str(tmp_path / "b.txt")}
    real, calls = os.replace, []

    def third_fails(src, dst):
        calls.append(dst)
        if len(calls) == 3:
            raise OSError(5, "Input/output error")
        real(src, dst)
    monkeypatch.setattr(outputs.os, "replace", third_fails)
    with pytest.raises(SourceError, match="b.txt: cannot write: Input/output error"):
        with OutputSet(paths) as out:
            for path in paths.values():
                out.write(path, "new")
            out.commit()
    monkeypatch.undo()
    assert contents(tmp_path) == old and sorted(os.listdir(tmp_path)) == ["a.txt", "b.txt"]


def test_ctrl_c_during_the_renames_is_held_until_every_file_is_in_place(tmp_path, monkeypatch):
    old = olds(tmp_path, "a.txt", "b.txt")
    paths = {"--a": str(tmp_path / "a.txt"), "--b": str(tmp_path / "b.txt")}
    real = os.replace

    def interrupted(src, dst):
        os.kill(os.getpid(), signal.SIGINT)          # Python would raise right here
        real(src, dst)
    with pytest.raises(KeyboardInterrupt):
        with OutputSet(paths) as out:
            for path in paths.values():
                out.write(path, "new")
            monkeypatch.setattr(outputs.os, "replace", interrupted)
            out.commit()
    monkeypatch.undo()
    assert old and contents(tmp_path) == {"a.txt": "new", "b.txt": "new"}
    assert sorted(os.listdir(tmp_path)) == ["a.txt", "b.txt"]


# --- the commands ----------------------------------------------------------------------------

@needs_full
def test_fly_with_a_plot_that_cannot_be_written_leaves_the_earlier_files(tmp_path):
    """Reproducer: `fly --out prev.npz --csv prev.csv --plot full.png` (full.png -> /dev/full)
    exited 1 after replacing prev.npz and prev.csv."""
    old = olds(tmp_path, "prev.npz", "prev.csv")
    (tmp_path / "full.png").symlink_to(FULL)
    result = CliRunner().invoke(kss747_main, [
        "fly", "--scenario", "rest", "--seconds", "0.5", "--out", str(tmp_path / "prev.npz"),
        "--csv", str(tmp_path / "prev.csv"), "--plot", str(tmp_path / "full.png")])
    assert result.exit_code == 1, result.output
    assert "full.png: cannot write: No space left on device" in result.output
    assert contents(tmp_path) == old and len(os.listdir(tmp_path)) == 3


def run_with_stdout_full(args: list[str], cwd) -> subprocess.CompletedProcess:
    with open(FULL, "w") as full:
        return subprocess.run([sys.executable, "-c", "import sys; from kss747.cli import cli; "
                               "cli(sys.argv[1:])", *args], stdout=full, stderr=subprocess.PIPE,
                              text=True, cwd=cwd, timeout=600)      # a hang guard


@needs_full
def test_timing_with_a_full_standard_output_leaves_the_earlier_listing(tmp_path):
    """Reproducer: `timing --listing prev.txt --json > /dev/full` replaced prev.txt: standard
    output is written before any file is put in place."""
    old = olds(tmp_path, "prev.txt")
    proc = run_with_stdout_full(["timing", "--scenario", "rest", "--seconds", "0.8",
                                 "--listing", "prev.txt", "--json"], tmp_path)
    assert proc.returncode == 1 and proc.stderr.endswith(
        "Error: standard output: No space left on device\n"), proc.stderr
    assert contents(tmp_path) == old and os.listdir(tmp_path) == ["prev.txt"]


@needs_full
def test_platform_with_a_full_standard_output_leaves_the_earlier_plot(tmp_path):
    old = olds(tmp_path, "base.png")
    proc = run_with_stdout_full(["platform", "--plot", "base.png"], tmp_path)
    assert proc.returncode == 1 and "standard output: No space left" in proc.stderr
    assert contents(tmp_path) == old and os.listdir(tmp_path) == ["base.png"]


@needs_full
def test_compare_puts_no_plot_in_place_when_one_cannot_be_written(tmp_path, monkeypatch):
    """`compare --plot DIR` of two scenarios (all, here two kinematic ones): the second plot goes
    to /dev/full, so the first is not replaced either."""
    from kss747 import catalog
    monkeypatch.setattr(catalog, "scenario_names", lambda: ["rest", "heave-step"])
    old = olds(tmp_path, "compare-rest.png")
    (tmp_path / "compare-heave-step.png").symlink_to(FULL)
    result = CliRunner().invoke(kss747_main, ["compare", "--seconds", "0.5", "--plot",
                                              str(tmp_path)])
    assert result.exit_code == 1, result.output
    assert "compare-heave-step.png: cannot write: No space left" in result.output
    assert contents(tmp_path) == old and len(os.listdir(tmp_path)) == 2


@needs_full
@pytest.mark.parametrize("command", [["asm", "SRC", "--listing", "OLD", "--words", "FULL",
                                      "-o", "OLD2"],
                                     ["link", "OBJ", "--place", "OK=100", "-o", "OLD",
                                      "--map", "FULL"]])
def test_sigma2_multi_output_commands_put_their_files_in_place_together(tmp_path, command):
    src = tmp_path / "ok.asm"
    src.write_text(OK)
    obj = tmp_path / "ok.obj"
    assert CliRunner().invoke(sigma2_main, ["asm", str(src), "-o", str(obj)]).exit_code == 0
    old = olds(tmp_path, "old.txt", "old2.txt")
    (tmp_path / "full.txt").symlink_to(FULL)
    names = {"SRC": src, "OBJ": obj, "OLD": tmp_path / "old.txt", "OLD2": tmp_path / "old2.txt",
             "FULL": tmp_path / "full.txt"}
    result = CliRunner().invoke(sigma2_main, [str(names.get(a, a)) for a in command])
    assert result.exit_code == 1 and "full.txt: cannot write: No space left" in result.output
    assert {k: v for k, v in contents(tmp_path).items() if k in old} == old
    assert sorted(os.listdir(tmp_path)) == ["full.txt", "ok.asm", "ok.obj", "old.txt", "old2.txt"]


def test_a_sweep_that_fails_leaves_the_earlier_table(tmp_path, monkeypatch):
    from kss747 import sweep
    old = olds(tmp_path, "prev.csv")
    (tmp_path / "s.toml").write_text('scenarios = ["rest"]\nseconds = 0.5\n')

    def fails(*args, **kwargs):
        raise sweep.SweepError("the cluster went away")
    monkeypatch.setattr(sweep, "run_sweep", fails)
    monkeypatch.chdir(tmp_path)
    result = CliRunner().invoke(kss747_main, ["sweep", "s.toml", "--out", "prev.csv"])
    assert result.exit_code == 1 and "the cluster went away" in result.output
    assert contents(tmp_path) == {**old, "s.toml": 'scenarios = ["rest"]\nseconds = 0.5\n'}
    assert sorted(os.listdir(tmp_path)) == ["prev.csv", "s.toml"]


# --- Ctrl-C during a fly with three outputs ---------------------------------------------------

def hold_at(module: str, name: str, only: str = "") -> str:
    """Child code: patch module.name so that its first call (whose first arguments contain
    ``only``) says "running" on the real standard output (the command's own goes to stderr)
    and waits for the parent's line, sent after its SIGINT."""
    return textwrap.dedent(f"""
        import sys, {module} as _m
        _original, _first = _m.{name}, [True]
        def _held(*args, **kwargs):
            if _first[0] and {only!r} in str(args[:2]):
                _first[0] = False
                print("running", file=sys.__stdout__, flush=True)
                sys.stdin.readline()
            return _original(*args, **kwargs)
        _m.{name} = _held
    """)


@pytest.mark.parametrize("where, replaced", [
    (("kss747.harness", "csv_text"), False),          # after --out was rendered: all old
    (("kss747.plots", "_save"), False),               # while the plot is drawn: all old
    (("os", "replace", "prev"), True),                # in the commit: all new
])
def test_ctrl_c_leaves_every_old_file_or_every_new_one_and_no_temporary(tmp_path, where,
                                                                       replaced):
    """Reproducer: Ctrl-C during a long `fly --out --csv --plot` left a mix of new and old
    files. The child says "running" from inside the run (a handshake, never a sleep) and waits
    for the parent's SIGINT."""
    from helpers.sigint import interrupt
    old = olds(tmp_path, "prev.npz", "prev.csv", "prev.png")
    script = hold_at(*where) + textwrap.dedent("""
        import contextlib
        from kss747.cli import cli
        with contextlib.redirect_stdout(sys.stderr):
            cli(['fly', '--scenario', 'rest', '--seconds', '0.5', '--out', 'prev.npz',
                  '--csv', 'prev.csv', '--plot', 'prev.png'])
    """)
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        status, out, _ = interrupt([sys.executable, "-c", script])
    finally:
        os.chdir(cwd)
    assert status != 0 and "Traceback" not in out, out
    assert sorted(os.listdir(tmp_path)) == ["prev.csv", "prev.npz", "prev.png"]   # no temporary
    now = {name: (tmp_path / name).read_bytes() for name in old}
    if replaced:
        assert now["prev.npz"][:2] == b"PK" and now["prev.png"][:4] == b"\x89PNG"
        assert now["prev.csv"].startswith(b"# kss747 fly")
    else:
        assert now == {name: text.encode() for name, text in old.items()}
