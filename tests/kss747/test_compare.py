"""The regression (kss747.compare): derived bounds asserted per scenario and variable, the
gains computed from the program's coefficients, the JSON object and the command line."""
from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest
from click.testing import CliRunner

from kss747 import catalog, compare, compare_bounds, cues, dec_constants, departures
from kss747 import reference as ref
from kss747.cli import cli
from kss747.harness import build_image

SECONDS = 30.0


@pytest.fixture(scope="module")
def k():
    image = build_image()
    return dec_constants.program_constants(image.memory, image.symbols)


@pytest.fixture(scope="module", params=catalog.scenario_names())
def result(request):
    return compare.compare_scenario(catalog.get(request.param), SECONDS)


def test_every_variable_within_its_bound(result):
    """Derived bounds (docs/regression.md#bounds), per scenario and variable: |emulator -
    as-programmed| <= the bound derived from the quantisation nodes (MUL high halves, M/S words,
    SARS, DIV, LOOKY) and the gains."""
    bad = {n: (r.max_lsb, r.bound_lsb) for n, r in result.rows.items() if not r.within}
    assert not bad, bad
    assert set(ref.OUTPUTS) <= set(result.rows)
    for n in ref.CONTROL:                          # TIMER, STOPFLAG, LTCNDT: identical
        assert result.rows[n].max_lsb == 0


def test_high_pass_dc_gain_is_one_over_kr2(k):
    """Floored-MUL bias (docs/kss-system.md#fixed-vs-float): a constant bias in the roll high-pass
    (a floored MUL at Part 1 line 220) reaches MROLLM with the DC gain 1 / KR2 ~ 72 - computed from
    the coefficients."""
    g = compare_bounds.gains(k)
    gain = g.at(10**9)[1][g.rows.index("MROLLM"), g.cols.index("MROLLDD.2")]
    assert abs(gain) == pytest.approx(1 / (k["KR2"] / 2), rel=1e-3)
    assert 70 < abs(gain) < 74


def test_tail_of_the_slow_washout_is_summed_right(k):
    """compare_bounds.FAST_FRAMES + the signed tail against the impulse response summed term by term
    over 40,000 frames (2000 s, ten 200-s washout time constants) for the slowest modes."""
    g = compare_bounds.gains(k)
    (a, b, c, d), nodes, rows, _ = compare_bounds._linearise(k)
    cols = [list(nodes).index(n) for n in ("MPITCHSD.1", "MROLLSM", "MYAWSD.1")]
    r = [rows.index(n) for n in ("MPITCHSM", "MROLLC", "MYAWC")]
    m, l1 = b[:, cols], np.abs(d[np.ix_(r, cols)])
    for _ in range(40000):
        l1 += np.abs(c[r] @ m)
        m = a @ m
    full = g.at(10**9)[0][np.ix_(r, cols)]
    assert np.allclose(full, l1, rtol=1e-3)


def test_a_wrong_constant_is_caught(k):
    """The bounds are not vacuous: an image whose KXU1 word is 10 LSB off (Part 1 line 321)
    puts UWD outside its 1-LSB bound in surge-step."""
    image = build_image()
    memory = image.memory.copy()
    memory[image.symbols["KXU1"]] += 10
    bad = dataclasses.replace(image, memory=memory)
    words = compare.scenario_words(catalog.get("surge-step"), SECONDS)
    run = ref.run_as_programmed(words, k)
    machine = compare.emulate(words, bad)
    bound = compare.bounds(run, k, compare.looky_error_lsb())
    assert np.max(np.abs(machine["UWD"] - run.lsb("UWD"))) > bound["UWD"]


def test_json_object():
    """``compare --json`` (docs/regression.md#compare): exactly {"ok", "scenarios": {NAME:
    {"outputs", "states", ...}}} with the seven keys per variable; docs/cues.md#perceived-motion
    adds each scenario's "perceived_motion" block (of the achieved cab motion,
    docs/motion-base.md#achieved), and its "cue_errors": of the achieved cab motion and, prefixed
    cmd_, of the commanded one (cues.cue_errors); docs/fly.md#scenario-parameters the scenarios'
    "params"."""
    r = CliRunner().invoke(cli, ["compare", "--scenario", "surge-step", "--seconds", "5",
                                  "--json"])
    assert r.exit_code == 0, r.output
    doc = json.loads(r.stdout)                 # (stderr: a progress line per scenario)
    assert set(doc) == {"ok", "scenarios", "params"} and doc["ok"] is True
    assert doc["params"] == {"surge-step": {}}                 # (none to set)
    groups = doc["scenarios"]["surge-step"]
    assert set(groups) == {"outputs", "states", "perceived_motion", "cue_errors"}
    perceived = groups.pop("perceived_motion")
    assert set(perceived) == {"vestibular_set", "simulator_cues", "axes", "false_cues"}
    assert perceived["simulator_cues"] == "achieved"
    cue_errors = groups.pop("cue_errors")
    assert set(cue_errors) == {f"{p}{stem}_{kind}_{unit}" for p in ("", "cmd_")
                               for stem, _, unit in cues.CUES for kind in ("rms", "peak")}
    assert set(groups["outputs"]) == set(ref.OUTPUTS)
    keys = {"max_lsb", "rms_lsb", "bound_lsb", "max_si", "unit", "within", "written_max_si"}
    for g in groups.values():
        for row in g.values():
            assert set(row) == keys


def test_table_and_plot(tmp_path):
    r = CliRunner().invoke(cli, ["compare", "--scenario", "aileron-step", "--seconds", "5",
                                  "--plot", str(tmp_path)])
    assert r.exit_code == 0, r.output
    assert "scenario aileron-step: 100 frames, all within their bounds" in r.output
    assert "MROLLC" in r.output
    assert (tmp_path / "compare-aileron-step.png").stat().st_size > 10000


def test_bad_arguments_are_one_message(tmp_path):
    runner = CliRunner()
    r = runner.invoke(cli, ["compare", "--scenario", "no-such"])
    assert r.exit_code == 1 and "unknown scenario" in r.output and "Traceback" not in r.output
    r = runner.invoke(cli, ["compare", "--scenario", "rest", "--plot", str(tmp_path / "x")])
    assert r.exit_code == 1 and "no such directory" in r.output


def test_an_input_beyond_the_rescale_wraps():
    """docs/kss-system.md#input-ranges, Part 1 lines 42-46: F_x/W fits MFXWB's word up to 1.748 g,
    but MUL KXU1 / SALD 3 holds UWD = 1.715 MFXWB only up to 1.02 g. The harness refuses such
    an input; fed as words anyway, the emulated UWD wraps (a jump of 2^16 LSB) where the model
    goes on, and the comparison says so instead of calling it within a bound."""
    from kss747 import variables
    image = build_image()
    limits = variables.program_limits(image.memory, image.symbols)
    with pytest.raises(variables.InputRangeError, match="MFXWB"):
        variables.to_words("MFXWB", [departures.WRAP_PEAK_G], limit=limits["MFXWB"])
    c = departures.wrap_demo(20.0)
    model, machine = c.programmed.lsb("UWD"), c.emulator["UWD"]
    first = int(np.argmax(model > 32767))
    assert first > 0 and np.all(np.abs(machine[:first] - model[:first]) <= 1)
    assert machine[first] < 0 < model[first]
    assert abs(machine[first] - model[first] + 65536) <= 1
    row = c.rows["UWD"]
    assert row.wrapped and not row.within and not c.ok
    assert c.rows["MPITCHC"].wrapped                        # the tilt follows the wrapped cue


@pytest.mark.parametrize("name", ["aileron-step", "liftoff", "turn"])
def test_departures_account_for_the_difference(name):
    """docs/DEVIATIONS.md: the as-written model with every departure of departures.DEPARTURES
    set to the program's choice (from the constants) reproduces the as-programmed model with
    Table 2 constants to within 1% of each command's peak: what remains is the integration
    order alone, so the list of departures is complete."""
    from kss747 import variables, washout
    image = build_image()
    k2 = dec_constants.table2_constants(image.memory, image.symbols)
    words = compare.scenario_words(catalog.get(name), SECONDS)
    written = washout.run_as_written(*compare.written_inputs(words), departures.program_choices(k2))
    programmed = ref.run_as_programmed(words, k2)
    for c in departures.COMMANDS:
        p = programmed.values[c] * variables.VARIABLES[c].scale
        if np.max(np.abs(p)) > 0:
            assert np.max(np.abs(p - written[c])) <= 0.01 * np.max(np.abs(p)), c


def test_departures_table():
    """kss747 compare --departures: a Markdown row per departure and residual; in liftoff (a
    rotation, no roll) KX1 moves the surge command and nothing moves the roll command."""
    r = CliRunner().invoke(cli, ["compare", "--departures", "--scenario", "liftoff",
                                  "--seconds", "20"])
    assert r.exit_code == 0, r.output
    lines = r.output.strip().splitlines()
    assert len(lines) == 2 + len(departures.DEPARTURES) + len(departures.RESIDUALS)
    kx1 = next(line for line in lines if line.startswith("| KX1"))
    cells = [c.strip() for c in kx1.strip("|").split("|")]
    assert cells[1].endswith("(liftoff)") and float(cells[1].split()[0]) > 0.01
    assert cells[6] == "0"
