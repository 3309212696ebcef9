"""Batch sweeps (docs/sweeps.md): the spec, constants patched by symbol as their DEC words,
failing runs recorded, local and Dask runs giving one table, the CSV / Parquet round trip."""
from __future__ import annotations

import json
import math
import re
import sys
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from kss747 import cues, harness, sweep
from kss747.cli import cli
from sigma2.asm.dec import dec_word
from sigma2.isa import signed

ROOT = Path(__file__).resolve().parents[3]
EXAMPLE = ROOT / "docs" / "sweep-example.toml"

SMALL = """
seconds = 3
scenarios = ["aileron-step", "surge-step"]

[[variants]]
name = "as-1975"

[[variants]]
name = "KX1"
constants = { KX1 = [-0.015, -0.06] }

[[variants]]
name = "rates"
scale = { rates = 1.5 }
"""


def write(tmp_path, text: str, name: str = "spec.toml") -> str:
    path = tmp_path / name
    path.write_text(text)
    return str(path)


# ---- the spec -----------------------------------------------------------------------------------

BAD_SPECS = [
    ("scenarios = [", "spec.toml: bad TOML"),
    ('scenarios = ["rest"]\ncolour = 1', "spec.toml: colour: unknown key"),
    ("seconds = 3", "spec.toml: scenarios: missing"),
    ('scenarios = ["no-such"]', "spec.toml: scenarios[0]: unknown scenario 'no-such'"),
    ('scenarios = ["rest"]\nseconds = -1',
     "spec.toml: seconds: must be finite, at least one frame"),
    ('scenarios = ["rest"]\nseconds = [3, "x"]', "spec.toml: seconds[1]: expected a finite"),
    ('scenarios = ["turbulence"]\n[turbulence]\nseverity = 9',
     "spec.toml: turbulence.severity: turbulence severity must be 1..7, not 9"),
    ('scenarios = ["turbulence"]\n[turbulence]\nseed = [1, 2.5]',
     "spec.toml: turbulence.seed[1]: expected an integer"),
    ('scenarios = ["rest"]\n[[variants]]\nconstants = { NOSUCH = 0.1 }',
     "spec.toml: variants[0].constants.NOSUCH: NOSUCH: no symbol of the image"),
    ('scenarios = ["rest"]\n[[variants]]\nconstants = { TIMER = 0.1 }',     # DATA, not DEC
     "spec.toml: variants[0].constants.TIMER: TIMER: at X'"),
    ('scenarios = ["rest"]\n[[variants]]\nconstants = { KX1 = [0.1, 0.125] }',  # B3: < 1/8
     "spec.toml: variants[0].constants.KX1[1]: DEC constant '0.125B3' does not fit"),
    ('scenarios = ["rest"]\n[[variants]]\nconstants = { KX1 = 1e300 }',
     "variants[0].constants.KX1: DEC constant '1e+300B3' does not fit"),
    ('scenarios = ["rest"]\n[[variants]]\nconstants = { KX1 = nan }',
     "variants[0].constants.KX1: expected a finite number"),
    ('scenarios = ["rest"]\n[[variants]]\nscale = { VCSAB = 2 }',
     "spec.toml: variants[0].scale.VCSAB: unknown key"),
    ('scenarios = ["rest"]\n[[variants]]\nscale = { rates = 2, VPR = 1 }',
     "spec.toml: variants[0].scale.VPR: VPR is scaled twice (also by rates)"),
    ('scenarios = ["rest"]\n[[variants]]\nscale = { force = true }',
     "spec.toml: variants[0].scale.force: expected a finite number"),
    ('scenarios = ["rest"]\nvariants = []', "spec.toml: variants: expected a non-empty"),
    ('scenarios = ["rest"]\n[turbulence]\nseed = 2',
     "spec.toml: turbulence: parameters given, but no scenario is 'turbulence'"),
    ('scenarios = ["rest"]\n[[variants]]\nscale = { '                     # 18^4 runs
     + ", ".join(f"{g} = {list(range(1, 19))}" for g in sweep.INPUT_GROUPS) + " }",
     "spec.toml: variants[0]: the spec expands to 104976 runs, more than 100000"),
    ('scenarios = ["rest"]\n[[variants]]\nname = 3', "spec.toml: variants[0].name:"),
]


@pytest.mark.parametrize("text, message", BAD_SPECS)
def test_a_bad_spec_gets_one_located_message(tmp_path, text, message):
    """A bad spec is refused with the file and the key (docs/reliability.md#errors: a clear, located
    error; never a traceback at the CLI)."""
    path = write(tmp_path, text)
    with pytest.raises(sweep.SpecError) as info:
        sweep.load_spec(path)
    assert str(info.value).startswith(str(tmp_path)), info.value
    assert message in str(info.value), info.value
    result = CliRunner().invoke(cli, ["sweep", path])
    assert result.exit_code == 1
    assert message in result.output and "Traceback" not in result.output
    assert len(result.output.strip().splitlines()) == 1


def test_bad_json_names_line_and_column(tmp_path):
    path = write(tmp_path, '{"scenarios": ["rest"],\n "seconds": }', "spec.json")
    with pytest.raises(sweep.SpecError, match=r"spec\.json:2:13: bad JSON"):
        sweep.load_spec(path)


def test_a_spec_is_toml_or_json(tmp_path):
    with pytest.raises(sweep.SpecError, match=r"spec\.yaml: a spec is a \.toml or \.json"):
        sweep.load_spec(write(tmp_path, "scenarios: [rest]", "spec.yaml"))
    with pytest.raises(sweep.SpecError, match="cannot read the spec"):
        sweep.load_spec(tmp_path / "absent.toml")


def test_runs_are_scenarios_times_variants(tmp_path):
    """Lists in a variant are axes (their product); the turbulence scenario is flown once per
    severity x seed; JSON says the same as TOML."""
    text = ('seconds = [2, 4]\nscenarios = ["rest", "turbulence"]\n'
            '[turbulence]\nseverity = [3, 4]\nseed = [1, 2, 3]\n'
            '[[variants]]\nname = "a"\n'
            '[[variants]]\nname = "b"\nconstants = { KX1 = [-0.01, -0.02], KY1 = 0.2 }\n'
            'scale = { force = [1.0, 0.5] }\nseconds = 1\n')
    spec = sweep.load_spec(write(tmp_path, text))
    per_scenario = 2 + 2 * 2          # variant a at 2 durations, b: 2 KX1 x 2 force factors
    assert len(spec.runs) == per_scenario * (1 + 2 * 3)
    assert [r.index for r in spec.runs] == list(range(len(spec.runs)))
    turbulent = [r for r in spec.runs if r.scenario == "turbulence"]
    assert {dict(r.params)["seed"] for r in turbulent} == {1, 2, 3}
    b = [r for r in spec.runs if r.variant.startswith("b")][:4]
    assert [r.variant for r in b] == ["b [KX1=-0.01, force=1]", "b [KX1=-0.01, force=0.5]",
                                      "b [KX1=-0.02, force=1]", "b [KX1=-0.02, force=0.5]"]
    assert b[0].constants == (("KX1", -0.01), ("KY1", 0.2)) and b[0].seconds == 1.0
    assert spec.constants == ("KX1", "KY1") and spec.scales == ("force",)
    as_json = {"seconds": [2, 4], "scenarios": ["rest", "turbulence"],
               "turbulence": {"severity": [3, 4], "seed": [1, 2, 3]},
               "variants": [{"name": "a"}, {"name": "b", "constants": {"KX1": [-0.01, -0.02],
                                                                     "KY1": 0.2},
                                            "scale": {"force": [1.0, 0.5]}, "seconds": 1}]}
    spec_json = sweep.load_spec(write(tmp_path, json.dumps(as_json), "spec.json"))
    assert spec_json.runs == spec.runs


# ---- constants patched by symbol ----------------------------------------------------------------

def test_constants_are_the_dec_words_of_the_listing():
    """Every DEC constant found is the word in the linked image at its symbol's address, and
    reads back at its own B scale (docs/isa.md#dec: DEC xBn = x * 2^(15+n)); KX1 is Part 1 line 380
    ``KX1 DEC -03E-2B3`` (word E148); KP14 EQU KP13 (line 362) names KP13's word."""
    image = harness.build_image()
    found = sweep.dec_constants()
    assert len(found) >= 40
    for address, c in found.items():
        assert image.memory[address] == c.word == dec_word(c.text)
        assert image.symbols.get(c.label, address) == address
    kx1 = sweep.constant("KX1")
    assert (kx1.text, kx1.bits, kx1.word) == ("-03E-2B3", 3, 0xE148)
    assert kx1.value_of(kx1.word) == signed(0xE148) / 2 ** 18
    assert sweep.constant("KP14") == sweep.constant("KP13")


def test_patching_puts_the_dec_word_at_the_address_and_the_run_follows():
    """KX1 halved: exactly one word of the image changes, to the word ``DEC -015E-3B3``
    assembles to; the x specific-force error MXDD = KX1 * MPITCHM (Part 1 lines 298-301,
    Appendix A section 9) then halves in every frame of aileron-step (which pitches the
    high-pass), to within the MUL's rounding, and the x command MXC differs."""
    kx1 = sweep.constant("KX1")
    image = sweep.patched_image((("KX1", -0.015),))
    base = harness.build_image()
    assert np.flatnonzero(image.memory != base.memory).tolist() == [kx1.address]
    assert image.memory[kx1.address] == dec_word("-015E-3B3") == 0xF0A4
    assert not image.memory.flags.writeable and image.symbols == base.symbols
    flown = harness.fly("aileron-step", 20.0, image=image)
    plain = harness.fly("aileron-step", 20.0)
    half = flown.words["MXDD"].view(np.int16).astype(float)
    full = plain.words["MXDD"].view(np.int16).astype(float)
    moving = np.abs(full) >= 20
    assert moving.sum() > 200
    ratio = signed(0xF0A4) / signed(0xE148)
    assert ratio == 0.5
    assert np.max(np.abs(half[moving] - ratio * full[moving])) <= 1
    assert np.array_equal(flown.words["MPITCHM"], plain.words["MPITCHM"])
    assert not np.array_equal(flown.words["MXC"], plain.words["MXC"])


def test_table_reports_the_patched_word(tmp_path):
    spec = sweep.load_spec(write(tmp_path, SMALL))
    table = sweep.make_table(spec, {r.index: {"status": "error", "error": "not flown"}
                                    for r in spec.runs})
    rows = [dict(zip(table.columns, r)) for r in table.rows]
    assert [(r["KX1"], r["KX1_word"]) for r in rows[:4]] == [
        (None, "X'E148'"), (-0.015, "X'F0A4'"), (-0.06, f"X'{dec_word('-06E-2B3'):04X}'"),
        (None, "X'E148'")]
    assert rows[1]["KX1_value"] == signed(0xF0A4) / 2 ** 18
    assert [r["scale_rates"] for r in rows[:4]] == [1.0, 1.0, 1.0, 1.5]


# ---- running ------------------------------------------------------------------------------------

def test_a_failing_run_is_recorded_and_the_others_go_on(tmp_path):
    """Forces x 10: surge-step's 2 m/s^2 step becomes F_x/W = 2.04 g, beyond the program's own
    range (+-1.019 g: LOOP1's MUL KXU1 / SALD 3 wraps beyond it) and the harness refuses the run
    (docs/kss-system.md#input-ranges: an input that does not fit is reported, never wrapped); that
    row holds the error, the other run is flown."""
    text = ('seconds = 3\nscenarios = ["surge-step"]\n[[variants]]\nname = "as-1975"\n'
            '[[variants]]\nname = "hard"\nscale = { force = 10 }\n')
    result = sweep.run_sweep(sweep.load_spec(write(tmp_path, text)), workers=2)
    status = result.table.column("status")
    errors = result.table.column("error")
    assert status == ["ok", "error"]
    assert errors[0] == "" and errors[1].startswith("InputRangeError: MFXWB: frame 40 ")
    assert result.table.column("frames") == [60, None]
    assert result.failed == 1 and result.flown_s == pytest.approx(3.0)


def test_metrics_of_a_run(tmp_path):
    """A row's numbers are the flight's own: peak commands, the limit report's violations, the
    modelled CPU time of the counters (sigma2.timing), and the cue errors of ``cue_errors``:
    of the achieved cab motion, and prefixed cmd_ of the commanded one."""
    spec = sweep.load_spec(write(tmp_path, 'seconds = 6\nscenarios = ["aileron-step"]'))
    row = sweep.fly_run(spec.runs[0])
    flight = harness.fly("aileron-step", 6.0)
    assert row["status"] == "ok" and row["frames"] == flight.frames == 120
    assert row["peak_MROLLC_rad"] == np.max(np.abs(flight.si["MROLLC"])) > 0
    assert row["limit_violations"] == len(flight.limits.violations)
    assert row["cpu_mean_us"] == np.mean(flight.frame_us())
    d = cues.cab(flight.si).rates[:, 0] - flight.history.aircraft["p"]
    assert row["cmd_p_rms_rad_s"] == pytest.approx(math.sqrt(np.mean(d * d)), rel=1e-12)
    assert row["cmd_p_peak_rad_s"] == np.max(np.abs(d))
    d = flight.achieved.rates[:, 0] - flight.history.aircraft["p"]
    assert row["p_rms_rad_s"] == pytest.approx(math.sqrt(np.mean(d * d)), rel=1e-12)
    d = flight.achieved.specific_force[:, 1] - flight.history.aircraft["fy_pilot"]
    assert row["fy_peak_m_s2"] == np.max(np.abs(d))
    assert row["achieved_stroke_used_pct"] < 100 and row["stroke_used_pct"] > 0


def test_local_and_local_cluster_give_identical_tables(tmp_path):
    """The same spec in local processes and on a Dask LocalCluster (docs/sweeps.md, ``--dask``
    tested in CI against a LocalCluster): the same table, cell for cell."""
    from dask.distributed import LocalCluster
    spec = sweep.load_spec(write(tmp_path, SMALL))
    local = sweep.run_sweep(spec, workers=2)
    done = []
    with LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                      dashboard_address=None) as cluster:
        on_dask = sweep.run_sweep(spec, address=cluster.scheduler_address,
                                  progress=done.append)
    assert len(done) == len(spec.runs) == 8
    assert local.table == on_dask.table
    assert set(local.table.column("status")) == {"ok"}


@pytest.mark.slow
def test_cli_runs_the_readme_example_locally_and_on_a_local_cluster(tmp_path):
    """``kss747 sweep docs/sweep-example.toml`` (docs/sweeps.md) writes one table, locally
    and with --dask on a LocalCluster, and the two files are the same bytes."""
    from dask.distributed import LocalCluster
    local, remote = tmp_path / "local.csv", tmp_path / "dask.csv"
    result = CliRunner().invoke(cli, ["sweep", str(EXAMPLE), "--out", str(local),
                                       "--workers", "2"])
    assert result.exit_code == 0, result.output
    assert "flight-hours per wall-hour" in result.output
    with LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                      dashboard_address=None) as cluster:
        result = CliRunner().invoke(cli, ["sweep", str(EXAMPLE), "--out", str(remote),
                                           "--dask", cluster.scheduler_address])
    assert result.exit_code == 0, result.output
    assert local.read_bytes() == remote.read_bytes()
    table = sweep.read_csv(local.read_text())
    assert len(table.rows) == len(sweep.load_spec(EXAMPLE).runs)
    assert set(table.column("status")) == {"ok"}


def test_spec_durations_are_whole_frames_a_fly_takes(tmp_path):
    """Defect: a spec's seconds were checked against a 24 h bound of their own and not as whole
    frames, so `seconds = 0.07` and `seconds = 7200` passed and every run then failed: now the
    spec is refused at the key (scenarios.check_seconds: whole frames, at most 3600 s)."""
    for value, message in (("0.07", "seconds: 0.07 is not a whole number of 50 ms frames"),
                           ("[1, 7200]", "seconds[1]: must be finite, at least one frame"),
                           ("true", "seconds: expected a finite number")):
        spec = tmp_path / "s.toml"
        spec.write_text(f'scenarios = ["rest"]\nseconds = {value}\n')
        with pytest.raises(sweep.SpecError, match=re.escape(f"{spec}: {message}")):
            sweep.load_spec(str(spec))


def test_cli_refuses_bad_outputs_and_schedulers(tmp_path, monkeypatch):
    spec = write(tmp_path, SMALL)
    for out, message in ((tmp_path / "t.xlsx", "written as .csv or .parquet"),
                         (tmp_path / "no" / "t.csv", "t.csv"), (spec, "")):
        result = CliRunner().invoke(cli, ["sweep", spec, "--out", str(out)])
        assert result.exit_code == 1 and "Traceback" not in result.output
        assert result.output.startswith("Error:") and message in result.output
    result = CliRunner().invoke(cli, ["sweep", spec, "--dask", "x:1", "--workers", "2"])
    assert result.exit_code == 2 and "--workers is for local runs" in result.output
    # defect: an empty --dask address was falsy, so the sweep ran locally (and --workers with
    # it was accepted): the option was silently ignored
    for args in (["--dask", ""], ["--dask", " ", "--workers", "2"]):
        result = CliRunner().invoke(cli, ["sweep", spec, *args])
        assert result.exit_code == 2 and "--dask: no address given" in result.output, args
    # defect: `--out -` (docs/reliability.md#outputs: standard output) was refused as "a file
    # without suffix"
    dash = CliRunner().invoke(cli, ["sweep", spec, "--out", "-", "--workers", "1"])
    assert dash.exit_code == 0 and dash.stdout.startswith("run,scenario,"), dash.output
    with pytest.raises(sweep.SweepError, match="no Dask scheduler address"):
        sweep.run_sweep(sweep.load_spec(spec), address="")
    monkeypatch.setattr(sweep.cluster, "HANDSHAKE_TIMEOUT_S", 1.0)
    result = CliRunner().invoke(cli, ["sweep", spec, "--dask", "tcp://127.0.0.1:9"])
    assert result.exit_code == 1 and "cannot reach the Dask scheduler" in result.output


def test_missing_optional_packages_get_a_message(tmp_path, monkeypatch):
    """Without pyarrow a .parquet table, without dask.distributed --dask, is refused with the
    package to install (pyproject extras [parquet], [dask]), before any run."""
    spec = write(tmp_path, SMALL)
    for module in ("pyarrow", "pyarrow.parquet", "dask.distributed"):
        monkeypatch.setitem(sys.modules, module, None)      # import raises ImportError
    for args, message in ((["--out", str(tmp_path / "t.parquet")], "needs pyarrow"),
                          (["--dask", "tcp://127.0.0.1:9"], "[dask]")):
        result = CliRunner().invoke(cli, ["sweep", spec, *args])
        assert result.exit_code == 1 and message in result.output, result.output
        assert "Traceback" not in result.output and "runs (" not in result.output
    assert not (tmp_path / "t.parquet").exists()


# ---- the table ----------------------------------------------------------------------------------

def test_csv_and_parquet_round_trip(tmp_path):
    """The CSV holds every cell exactly (floats by repr, None as empty) and reads back equal;
    Parquet holds the same columns."""
    spec = sweep.load_spec(write(tmp_path, SMALL))
    results = {r.index: sweep.fly_run(r) for r in spec.runs}
    results[3] = {"status": "error", "error": 'Kss747Error: a "quoted", message\nover lines'}
    table = sweep.make_table(spec, results)
    path = tmp_path / "t.csv"
    sweep.write_table(str(path), table)
    assert sweep.read_csv(path.read_text()) == table
    pq = pytest.importorskip("pyarrow.parquet")
    sweep.write_table(str(tmp_path / "t.parquet"), table)
    back = pq.read_table(tmp_path / "t.parquet").to_pydict()
    assert tuple(back) == table.columns
    assert tuple(zip(*back.values())) == table.rows
