"""docs/reliability.md#outputs: no output may replace a file that any run reads. Every output of
every command is resolved (symbolic links, ``..``, hard links) and refused when it is, or points to,
an input: the program's assembly sources and X-REF files, its packages, the scenario and spec
files, the caches' files and directories, or another output (``sigma2.outputs``,
"Files").

The reproducers that aim at the program's own ``asm/`` run in a child process on a copy of the
packages, so that a broken rule could only damage the copy: they assert the refusal and that
every file of the copy is byte-identical after."""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from kss747 import cli as kcli
from kss747.errors import OutputError

REPO = Path(__file__).resolve().parents[3]

CHILD = """
import json, sys
from click.testing import CliRunner
from kss747.cli import cli as kss747
from sigma2.cli import main as sigma2
runs = []
for tool, args in json.loads(sys.argv[1]):
    result = CliRunner().invoke(kss747 if tool == "kss747" else sigma2, args)
    runs.append([result.exit_code, result.output])
print(json.dumps(runs))
"""


@pytest.fixture(scope="module")
def program(tmp_path_factory):
    """A copy of the packages (sigma2/, kss747/ with its asm link, asm/) and a runner of CLI
    commands in one child process with the copy on its path, its caches in the copy."""
    root = tmp_path_factory.mktemp("program")
    for name in ("sigma2", "kss747", "asm"):
        shutil.copytree(REPO / name, root / name, symlinks=True,
                        ignore=shutil.ignore_patterns("__pycache__", "original"))
    env = {**os.environ, "PYTHONPATH": str(root), "KSS747_CACHE": str(root / "cache"),
           "SIGMA2_TRANSLATE_DIR": str(root / "translated")}

    def run(*commands: tuple[str, list[str]]) -> list[tuple[int, str]]:
        proc = subprocess.run([sys.executable, "-c", CHILD, json.dumps(commands)], cwd=root,
                              env=env, capture_output=True, text=True, timeout=600)
        assert proc.returncode == 0, proc.stderr
        return [tuple(r) for r in json.loads(proc.stdout)]
    run.root = root
    return run


def snapshot(root: Path) -> dict:
    return {p: p.read_bytes() for d in ("asm", "kss747", "sigma2")
            for p in sorted((root / d).rglob("*")) if p.is_file() and "__pycache__" not in p.parts}


def test_no_output_reaches_the_programs_sources_however_it_is_spelled(program):
    """Reproducers 1-3: `fly --out/--csv asm/MAINMN1.asm`, `timing --listing asm/MAINMN1.asm`,
    a link l.npz -> asm/MAINMN1.asm for `fly --out` and `--plot`, `platform --plot` through a
    link to asm/reconstructed/EXEC.asm; also `..`, a hard link and the package's data and code
    (kss747's and sigma2's)."""
    root = program.root
    (root / "l.npz").symlink_to("asm/MAINMN1.asm")
    (root / "l.png").symlink_to(root / "asm" / "MAINMN1.asm")
    (root / "exec.png").symlink_to("asm/reconstructed/EXEC.asm")
    os.link(root / "asm" / "reconstructed" / "FLTXREF.asm", root / "hard.csv")
    (root / "ok.asm").write_text("         LDA  1\n         END\n")
    fly = ["fly", "--scenario", "aileron-step", "--seconds", "1"]
    cases = [
        (["kss747", [*fly, "--out", "asm/MAINMN1.asm"]], "the program's assembly sources"),
        (["kss747", [*fly, "--csv", "asm/MAINMN1.asm"]], "the program's assembly sources"),
        (["kss747", ["timing", "--scenario", "aileron-step", "--seconds", "1", "--listing",
                     "asm/MAINMN1.asm"]], "the program's assembly sources"),
        (["kss747", [*fly, "--out", "l.npz"]], "the program's assembly sources"),
        (["kss747", [*fly, "--plot", "l.png"]], "the program's assembly sources"),
        (["kss747", ["platform", "--plot", "exec.png"]], "the program's assembly sources"),
        (["kss747", [*fly, "--out", "asm/reconstructed/../MOTXREF.asm"]], "assembly sources"),
        (["kss747", [*fly, "--csv", "hard.csv"]], "a hard link of a file in the program's"),
        (["kss747", [*fly, "--csv", "kss747/data/table1.json"]], "the kss747 package"),
        (["kss747", ["platform", "--plot", "kss747/cli/__init__.py"]], "the kss747 package"),
        (["kss747", [*fly, "--plot", "kss747/new.png"]], "the kss747 package"),  # a new name too
        (["kss747", [*fly, "--out", "sigma2/isa.py"]], "the sigma2 package"),
        (["sigma2", ["asm", "ok.asm", "-o", "sigma2/cli.py"]], "the sigma2 package"),
    ]
    before = snapshot(root)
    for ((tool, args), what), (status, output) in zip(cases, program(*[c for c, _ in cases])):
        assert status == 1, (args, output)
        assert "cannot write: " in output and what in output, (args, output)
        assert str(root) in output and "Traceback" not in output, output
        assert "peak commands" not in output and "written" not in output     # nothing ran
    assert snapshot(root) == before
    assert not (root / "kss747" / "new.png").exists()


def test_every_file_the_image_build_reads_is_refused_as_an_output(monkeypatch):
    """Whatever ``harness.build_image`` reads (the sources and every X-REF file their ``*#XREF``
    lines name, found by recording the one reader) is in the program's files; the check only
    makes the set, it writes nothing."""
    from kss747 import harness
    from sigma2.asm import xref
    read, original = [], xref.read_input
    monkeypatch.setattr(xref, "read_input", lambda path, *a: read.append(path) or original(
        path, *a))
    harness.link_sources(harness.source_files())
    assert len(set(read)) >= 7 and any("XREF" in p for p in read)
    for path in set(read):
        with pytest.raises(OutputError, match="cannot write: it is in the program's assembly"):
            kcli.outputs({"--out": path})


def kss747(*args: str):
    return CliRunner().invoke(kcli.cli, list(args))


def test_a_sweep_never_writes_over_a_scenario_file_its_spec_names(tmp_path, scenario_csv,
                                                                  monkeypatch):
    """Reproducer 4: `kss747 sweep s.toml --out good.csv` where s.toml flies good.csv."""
    monkeypatch.chdir(tmp_path)
    good = scenario_csv("good.csv")
    before = good.read_bytes()
    (tmp_path / "s.toml").write_text('scenarios = ["good.csv"]\nseconds = 0.5\n')
    (tmp_path / "alias.csv").symlink_to("good.csv")
    for out in ("good.csv", "alias.csv", "./sub/../good.csv"):
        (tmp_path / "sub").mkdir(exist_ok=True)
        result = kss747("sweep", "s.toml", "--out", out)
        assert result.exit_code == 1, result.output
        assert f"{out}: cannot write: it is one of the input files" in result.output
        assert "runs of" not in result.output                             # nothing flew
    assert good.read_bytes() == before


def test_compare_plots_never_replace_the_scenario_file(tmp_path, scenario_csv):
    """Reproducer 5: `kss747 compare --scenario good.csv --plot DIR` where DIR/compare-good.png
    links to good.csv."""
    good = scenario_csv("good.csv")
    before = good.read_bytes()
    plots = tmp_path / "plots"
    plots.mkdir()
    (plots / "compare-good.png").symlink_to(good)
    result = kss747("compare", "--scenario", str(good), "--seconds", "0.5", "--plot", str(plots))
    assert result.exit_code == 1 and "cannot write: it is one of the input files" in result.output
    assert "scenario(s)" not in result.output and good.read_bytes() == before


def test_no_output_reaches_the_caches(tmp_path, monkeypatch):
    """Reproducer 6: a flight-cache entry (or the translation cache) as an output, by its path,
    through a link, or the cache directory itself not made yet."""
    flights, translated = tmp_path / "flights", tmp_path / "translated"
    monkeypatch.setenv("KSS747_CACHE", str(flights))
    monkeypatch.setenv("SIGMA2_TRANSLATE_DIR", str(translated))
    for directory in (flights, translated):
        directory.mkdir()
    entry = flights / "flown-0123456789abcdef0123456789abcdef.npz"
    entry.write_bytes(b"a cached flight")
    obj = translated / "blocks-0123.o"
    obj.write_bytes(b"machine code")
    (tmp_path / "link.npz").symlink_to(entry)
    cases = [(str(entry), "the flight cache"), (str(tmp_path / "link.npz"), "the flight cache"),
             (str(flights / "new.npz"), "the flight cache"),
             (str(obj), "the translation cache")]
    for out, what in cases:
        result = kss747("fly", "--scenario", "rest", "--seconds", "0.1", "--out", out)
        assert result.exit_code == 1 and f"cannot write: it is in {what}" in result.output, out
    entry.parent.rename(tmp_path / "elsewhere")                 # the cache not made yet
    result = kss747("fly", "--scenario", "rest", "--seconds", "0.1", "--csv", str(flights))
    assert result.exit_code == 1 and "it is in the flight cache" in result.output
    assert (tmp_path / "elsewhere" / entry.name).read_bytes() == b"a cached flight"
    assert obj.read_bytes() == b"machine code" and not flights.exists()
