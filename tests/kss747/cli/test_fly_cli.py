"""``kss747 fly``: the summary, the saved files (exact names, units, metadata), the figure, and
one clear message with a non-zero exit for every bad option (docs/reliability.md#cli-errors)."""
from __future__ import annotations

import json

import numpy as np
import pytest
from click.testing import CliRunner

from kss747 import catalog
from kss747 import kinematic_scenarios as KS
from kss747 import variables as V
from kss747.cli import cli


def kss747(*args):
    return CliRunner().invoke(cli, ["fly", *args])


def test_default_is_the_flown_takeoff_and_the_summary_names_everything():
    result = kss747("--seconds", "2")
    assert result.exit_code == 0, result.output
    assert catalog.DEFAULT == "takeoff"
    out = result.output
    assert "scenario takeoff (JSBSim" in out and "trim" in out
    for word in ("frames          : 40 x 50 ms", "peak commands", "MPITCHC", "leg stroke used",
                 "limits", "saturated       : none", "CPU time/frame", "MAINMN1", "LOOKY"):
        assert word in out, word


def test_list_names_every_scenario():
    result = kss747("--list")
    assert result.exit_code == 0
    for name in catalog.scenario_names():
        assert name in result.output


def test_out_and_csv_hold_every_column_with_units_and_the_scenario(tmp_path):
    npz, csv = tmp_path / "run", tmp_path / "run.csv"
    result = kss747("--scenario", "aileron-step", "--seconds", "1", "--out", str(npz),
                    "--csv", str(csv))
    assert result.exit_code == 0, result.output
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run", "run.csv"]   # exact names
    z = np.load(npz)
    meta = json.loads(str(z["meta"]))
    assert meta["scenario"] == "aileron-step" and meta["frames"] == 20
    for symbol in V.RECORDED:
        assert z[symbol].shape == (20,) and meta["units"][symbol] == V.variable(symbol).unit
        np.testing.assert_array_equal(V.to_si(symbol, z[f"words_{symbol}"]), z[symbol])
    for symbol in V.INPUTS:
        if V.variable(symbol).kind == "fraction":
            assert f"in_{symbol}" in z.files
    assert z["input_words"].shape == (20, len(V.INPUTS))
    assert {f"leg{i}" for i in range(1, 7)} <= set(z.files)
    lines = csv.read_text().splitlines()
    assert lines[0].startswith("# kss747 fly ")
    assert json.loads(lines[0][len("# kss747 fly "):])["scenario"] == "aileron-step"
    header = lines[2].split(",")
    units = lines[1].split(",")[1:]
    assert units[header.index("MZC")] == "m" and len(lines) == 3 + 20
    np.testing.assert_allclose([float(r.split(",")[header.index("MXC")]) for r in lines[3:]],
                               z["MXC"])


def test_plot_draws_the_fig_1_figure(tmp_path):
    png = tmp_path / "fly.png"
    result = kss747("--scenario", "aileron-step", "--seconds", "2", "--plot", str(png))
    assert result.exit_code == 0, result.output
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("value, message", [
    ("nan", "'nan' is not a decimal number"), ("inf", "'inf' is not a decimal number"),
    ("1_0", "'1_0' is not a decimal number"), ("١٠", "'١٠' is not a decimal number"),
    ("0", "'0' is not in the range 0.05..3600 s"),
    ("3600.5", "'3600.5' is not in the range 0.05..3600 s")])
def test_a_seconds_value_that_is_no_number_in_range_is_a_usage_error(tmp_path, monkeypatch,
                                                                      value, message):
    """The number rule (docs/reliability.md#numbers): `--seconds 1_0` flew 10 s and Arabic-Indic
    digits were taken too; every numeric option takes ASCII decimal notation only (sigma2.options,
    the one number rule)."""
    monkeypatch.chdir(tmp_path)
    result = kss747("--scenario", "rest", "--seconds", value)
    assert result.exit_code == 2 and message in result.output, result.output
    assert "Traceback" not in result.output and list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("args, message", [
    (["--scenario", "nope"], "unknown scenario 'nope'"),
    (["--scenario", ""], "unknown scenario ''"),
    (["--plot", "x.txt"], "unknown image format 'txt'"),
    (["--out", "nodir/x.npz"], "nodir/x.npz: cannot write: directory"),
    (["--out", "same", "--csv", "same"], "names the same file for another output"),
])
def test_bad_options_get_one_message_and_exit_1(tmp_path, monkeypatch, args, message):
    monkeypatch.chdir(tmp_path)
    result = kss747("--scenario", "rest", *args) if "--scenario" not in args else kss747(*args)
    assert result.exit_code == 1 and isinstance(result.exception, SystemExit)
    assert message in result.output and "Traceback" not in result.output
    assert "peak commands" not in result.output                  # nothing ran
    assert list(tmp_path.iterdir()) == []


def test_out_of_range_input_is_refused_or_saturated_with_the_frames(tmp_path):
    """Input ranges, refused not wrapped (docs/kss-system.md#input-ranges): an input beyond its
    range stops the run with one message naming it;
    --saturate clips it and the summary lists the frames."""
    from kss747 import scenario_files as SF
    h = KS.rest(1.0)
    cols = {k: h.si[k].copy() for k in SF.REQUIRED_COLUMNS}
    cols["VRRD"][[3, 4]] = 5.0                                  # VRRD holds +-4 rad/s^2
    path = tmp_path / "hard.npz"
    np.savez(path, **cols)
    refused = kss747("--scenario", str(path), "--seconds", "1")
    assert refused.exit_code == 1
    assert "VRRD: frame 3" in refused.output and "--saturate" in refused.output
    clipped = kss747("--scenario", str(path), "--seconds", "1", "--saturate")
    assert clipped.exit_code == 0, clipped.output
    assert "saturated       : VRRD 2 frame(s) from frame 3" in clipped.output


def test_reference_interpreter_prints_the_same_commands():
    fast = kss747("--scenario", "liftoff", "--seconds", "1")
    ref = kss747("--scenario", "liftoff", "--seconds", "1", "--reference")
    assert ref.exit_code == 0 and "reference interpreter" in ref.output
    assert fast.output.split("peak")[1] == ref.output.split("peak")[1]


def test_readme_shows_what_fly_prints_and_the_variable_table():
    """The README's excerpt is the real output (every line up to the timing model) and the
    variables table of docs/variables.md is ``variables.describe_table()``."""
    from pathlib import Path
    root = Path(__file__).resolve().parents[3]
    readme = (root / "README.md").read_text(encoding="utf-8")
    printed = kss747("--scenario", "aileron-step").output
    for line in printed.splitlines():
        assert line in readme, line
    assert V.describe_table() in (root / "docs" / "variables.md").read_text(encoding="utf-8")
    assert (Path(__file__).resolve().parents[3] / "docs" / "fly-aileron-step.png").is_file()


def test_the_scenario_file_is_never_an_output(tmp_path):
    """Inputs refused as outputs (docs/reliability.md#outputs), for fly: a file read is refused as
    an output, before anything runs."""
    from kss747 import scenario_files as SF
    h = KS.rest(1.0)
    path = tmp_path / "in.npz"
    np.savez(path, **{k: h.si[k] for k in SF.REQUIRED_COLUMNS})
    before = path.read_bytes()
    result = kss747("--scenario", str(path), "--seconds", "1", "--out", str(path))
    assert result.exit_code == 1 and "input" in result.output
    assert path.read_bytes() == before


def test_a_scenario_file_flies_its_whole_length_by_default(tmp_path):
    from kss747 import scenario_files as SF
    h = KS.liftoff(3.0)
    path = tmp_path / "liftoff.npz"
    np.savez(path, **{k: h.si[k] for k in SF.REQUIRED_COLUMNS},
             on_ground=h.discretes["on_ground"])
    result = kss747("--scenario", str(path))
    assert result.exit_code == 0, result.output
    assert "frames          : 60 x 50 ms = 3 s" in result.output
    # the summary says where the inputs came from: the file, not "kinematic motion"
    assert result.output.startswith(f"kss747 fly: scenario {path} (scenario file)\n")


def test_an_output_on_stdout_is_alone_there():
    """docs/reliability.md#outputs: `-` is standard output. `--csv -` held the summary before the
    CSV and 'saved -' after it; now stdout holds the CSV alone (the summary goes to stderr), and two
    outputs on stdout are a usage error."""
    result = kss747("--scenario", "rest", "--seconds", "0.1", "--csv", "-")
    assert result.exit_code == 0, result.output
    assert result.stdout.startswith("# kss747 fly {")
    assert result.stdout.splitlines()[-1].startswith("0.05,")
    assert "kss747 fly: scenario rest" in result.stderr and "saved -" in result.stderr
    both = kss747("--scenario", "rest", "--seconds", "0.1", "--csv", "-", "--out", "-")
    assert both.exit_code == 2
    assert "--out and --csv cannot both be - (standard output)" in both.output


def test_a_full_standard_output_is_a_message_not_a_traceback():
    """`kss747 fly --list > /dev/full` raised OSError through click (a traceback)."""
    import os
    import subprocess
    import sys
    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full here")
    with open("/dev/full", "w") as full:
        proc = subprocess.run([sys.executable, "-c", "from kss747.cli import cli; cli()",
                               "fly", "--list"], stdout=full, stderr=subprocess.PIPE, text=True,
                              timeout=600)    # a hang guard
    assert proc.returncode == 1
    assert proc.stderr == "Error: standard output: No space left on device\n"


@pytest.mark.slow
def test_a_run_over_a_second_shows_a_progress_bar_on_stderr():
    """docs/fly.md#options: beyond 100 frames on the reference path a progress bar on stderr
    (stdout keeps the summary alone)."""
    result = kss747("--scenario", "rest", "--seconds", "5.5", "--reference")
    assert result.exit_code == 0, result.output
    assert result.stderr.startswith("flying")   # (not a terminal: click prints the label)
    assert result.stdout.startswith("kss747 fly: scenario rest")
    quick = kss747("--scenario", "rest", "--seconds", "5", "--reference")
    assert quick.exit_code == 0 and "flying" not in quick.stderr


@pytest.mark.parametrize("args", [["--list", "--scenario", "nope"],
                                  ["--scenario", "nope", "--list", "--seconds", "1"]])
def test_an_unknown_scenario_is_an_error_even_with_list(args):
    """Defect: `kss747 fly --list --scenario nope` listed the scenarios and exited 0 (--list
    returned before the scenario was looked up). Now: exit 1 naming it and every valid name."""
    result = kss747(*args)
    assert result.exit_code == 1, result.output
    assert "unknown scenario 'nope'" in result.output
    for name in catalog.scenario_names():
        assert name in result.output
    assert "Traceback" not in result.output


@pytest.mark.parametrize("args, named", [
    (["--seconds", "2"], "--seconds"), (["--scenario", "rest"], "--scenario"),
    (["--reference", "--out", "x.npz"], "--out, --reference")])
def test_list_takes_no_other_option(tmp_path, monkeypatch, args, named):
    """Defect: --list silently ignored every other option (--out wrote nothing, --seconds was
    unchecked); now a usage error (exit 2) naming the options given with it."""
    monkeypatch.chdir(tmp_path)
    result = kss747("--list", *args)
    assert result.exit_code == 2, result.output
    assert f"--list takes no other option (got {named})" in result.output
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("command", [["fly", "--scenario", "rest"], ["timing", "--scenario",
                                     "rest"], ["compare", "--scenario", "rest"],
                                     ["compare", "--departures", "--scenario", "rest"]])
def test_every_seconds_option_takes_whole_frames_only(command):
    """Defect: `kss747 fly --seconds 0.07` flew one 50 ms frame (FRAME_S) and said nothing; every
    --seconds now refuses a duration that is no whole number of frames before anything runs,
    naming the nearest valid ones."""
    seconds = "0.87" if command[0] == "timing" else "0.07"    # timing: at least 16 frames
    result = CliRunner().invoke(cli, [*command, "--seconds", seconds])
    assert result.exit_code == 1, result.output
    assert f"seconds: {seconds} is not a whole number of 50 ms frames" in result.output
    assert ("nearest: 0.85 s or 0.9 s" if command[0] == "timing" else
            "nearest: 0.05 s or 0.1 s") in result.output
    assert "Traceback" not in result.output and "peak" not in result.output


def test_an_out_of_range_input_from_a_file_names_the_file_column_and_row(tmp_path):
    """Defect: an InputRangeError for a scenario file said "VRRD: frame 3 ..." without the file:
    it now names the file and the column, and for a CSV the line of the frame's row."""
    from kss747 import scenario_files as SF
    h = KS.rest(1.0)
    cols = {k: h.si[k].copy() for k in SF.REQUIRED_COLUMNS}
    cols["VRRD"][[3, 4]] = 5.0                                  # VRRD holds +-4 rad/s^2
    npz, csv = tmp_path / "hard.npz", tmp_path / "hard.csv"
    np.savez(npz, **cols)
    names = list(cols)
    csv.write_text("# a comment line\n" + ",".join(names) + "\n" + "".join(
        ",".join(repr(float(cols[n][k])) for n in names) + "\n" for k in range(20)))
    for path, where in ((npz, f"{npz}: column VRRD"), (csv, f"{csv}:6: column VRRD")):
        result = kss747("--scenario", str(path), "--seconds", "1")
        assert result.exit_code == 1, result.output
        assert f"Error: {where}: frame 3 (t = 0.15 s): 5 rad/s^2 is outside" in result.output


def test_the_progress_threshold_is_the_harness_constant(monkeypatch):
    """Defect: the fast path's progress-bar threshold was a literal 20_000 typed in cli.py; it
    is harness.FAST_SECOND_FRAMES (one source of truth), which the command follows."""
    from kss747 import harness
    monkeypatch.setattr(harness, "FAST_SECOND_FRAMES", 10)
    result = kss747("--scenario", "rest", "--seconds", "1")       # 20 frames, fast path
    assert result.exit_code == 0, result.output
    assert result.stderr.startswith("flying")
    assert harness.shows_progress(11, True) and not harness.shows_progress(10, True)
    assert harness.shows_progress(harness.REFERENCE_CHUNK_FRAMES + 1, False)


def test_a_cold_flight_cache_prints_no_jsbsim_banner_under_clirunner(tmp_path, monkeypatch):
    """Defect: with an empty KSS747_CACHE, JSBSim's start-up banner ("JSBSim Flight Dynamics
    Model ...") came before the summary in CliRunner's output: the module writes it through
    sys.stdout, which is not fd 1 there, and aircraft.model._quiet silenced fd 1 only."""
    monkeypatch.setenv("KSS747_CACHE", str(tmp_path))
    assert list(tmp_path.iterdir()) == []
    result = kss747("--scenario", "roll", "--seconds", "0.05")      # one frame, flown cold
    assert result.exit_code == 0, result.output
    assert result.stdout.startswith("kss747 fly: scenario roll (JSBSim B747")
    assert "JSBSim Flight Dynamics Model" not in result.output and "startup" not in result.output
    assert result.stderr == ""
    assert [p.name.startswith("flown-") for p in tmp_path.iterdir()] == [True]   # it was cold


def test_the_summary_names_the_engines_that_flew():
    """A flight past the machine's default ``translate_after`` instructions
    (``sigma2.machine.DEFAULT_TRANSLATE_AFTER``; 600 s: 28e6) goes on translated, and says
    so, with a per-address profile too; 30 s (1.4e6) stays on the fast interpreter, unless its
    own policy translates it."""
    from kss747 import harness
    from sigma2.machine import DEFAULT_TRANSLATE_AFTER
    short = harness.fly("aileron-step", 30.0)
    assert short.interpreter == "fast" and short.counts[..., 0].sum() < DEFAULT_TRANSLATE_AFTER
    assert harness.fly("aileron-step", 30.0, translate_after=0).interpreter == "translated"
    long = harness.fly("aileron-step", 600.0)
    assert long.interpreter == "translated"
    assert long.counts[..., 0].sum() > DEFAULT_TRANSLATE_AFTER
    assert harness.fly("aileron-step", 600.0, profile=True).interpreter == "translated"
    result = CliRunner().invoke(cli, ["fly", "--scenario", "aileron-step", "--seconds", "600"])
    assert result.exit_code == 0
    assert "12000 x 50 ms = 600 s, fast interpreter, then translated" in result.output
