"""docs/fly.md#scenario-parameters: every scenario parameter on the command line. ``kss747 fly
--scenario turbulence --param severity=6 --param seed=3`` (also ``timing`` and ``compare``) flies
the flight ``turbulence(severity=6, seed=3)`` of the Python API; ``fly --list`` shows each
scenario's parameters with their defaults and values; a parameter the scenario does not have,
one given twice or a bad value is a usage error: exit status 2, one ``Error:`` line, nothing
flown. Values follow the number rule (``sigma2.text``: ASCII digits only), held here against a
strict parser of its own (``reference``)."""
from __future__ import annotations

import json

import numpy as np
import pytest
from click.testing import CliRunner
from hypothesis import given
from hypothesis import strategies as st

from kss747 import catalog, harness, kinematic_scenarios, scenario_params
from kss747.aircraft import FLOWN, turbulence
from kss747.aircraft.plans import SEED, SEVERITY, TURBULENCE_PARAMETERS
from kss747.cli import cli
from kss747.errors import Kss747ArgumentError, Kss747ArgumentTypeError, ParameterError

INDENT = " " * 29
"""Where ``fly --list`` puts a parameter's line (under the description)."""


def run(*args: str):
    result = CliRunner().invoke(cli, list(args))
    return result.exit_code, result.stdout, result.stderr


# ------------------------------------------------------------------ fly --list
def test_fly_list_shows_each_scenarios_parameters_with_default_and_values():
    code, out, err = run("fly", "--list")
    assert code == 0, err
    lines = out.splitlines()
    at = next(i for i, line in enumerate(lines) if line.startswith("turbulence "))
    assert lines[at + 1:at + 4] == [
        f"{INDENT}--param severity=4     1..7: the MIL-F-8785C Fig. 7 exceedance curve of the "
        "gust intensity: 3 light, 4 moderate, 6 severe",
        f"{INDENT}--param seed=1         0..2147483647: JSBSim's random seed (another seed: "
        "another gust history of the same statistics)",
        f"{INDENT}--param model=milspec  milspec | tustin: JSBSim's Dryden-spectrum turbulence "
        "(MIL-F-8785C scale lengths and intensities): milspec (turb-type 3) or tustin "
        "(turb-type 4)"]
    assert sum("--param" in line for line in lines) == 3       # no other scenario has any
    names = [line.split()[0] for line in lines if not line.startswith(" ")]
    assert names == catalog.scenario_names()


def test_the_listed_defaults_are_the_ones_flown():
    """The declaration is the one source: the Python defaults, the recorded parameters and
    the cache key's all come from it."""
    sc = FLOWN["turbulence"]
    assert sc.parameters == TURBULENCE_PARAMETERS
    assert sc.values == (("severity", 4), ("seed", 1), ("model", "milspec"))
    assert turbulence().values == sc.values
    h = sc.history(0.5)
    assert h.meta["params"] == {"severity": 4, "seed": 1, "model": "milspec"}


def test_list_takes_no_param():
    code, out, err = run("fly", "--list", "--param", "seed=3")
    assert code == 2 and "--list takes no other option (got --param)" in err


# ------------------------------------------------------------------ the flights flown
def test_fly_param_flies_the_python_apis_flight(tmp_path):
    out = tmp_path / "flight.npz"
    code, text, err = run("fly", "--scenario", "turbulence", "--param", "severity=6",
                          "--param", " seed = 3 ", "--seconds", "1", "--out", str(out))
    assert code == 0, err
    assert "\nparameters      : severity=6, seed=3, model=milspec\n" in text
    z = np.load(out)
    meta = json.loads(str(z["meta"]))["scenario_meta"]
    assert meta["params"] == {"severity": 6, "seed": 3, "model": "milspec"}
    same = harness.fly(turbulence(severity=6, seed=3), 1.0)
    default = harness.fly(FLOWN["turbulence"], 1.0)
    np.testing.assert_array_equal(z["input_words"], same.input_words[1])
    assert not np.array_equal(z["input_words"], default.input_words[1])   # it took effect


def test_timing_param_flies_and_names_the_configured_flight():
    args = ("timing", "--scenario", "turbulence", "--param", "model=tustin", "--seconds", "0.8")
    code, out, err = run(*args, "--json")
    assert code == 0, err
    doc = json.loads(out)
    assert doc["scenario"] == "turbulence"
    assert doc["params"] == {"severity": 4, "seed": 1, "model": "tustin"}
    code, out, err = run(*args)
    assert code == 0, err
    assert out.startswith("kss747 timing: scenario turbulence (severity=4, seed=1, "
                          "model=tustin), 16 frames of 50 ms;")
    code, out, err = run("timing", "--scenario", "rest", "--seconds", "0.8", "--json")
    assert code == 0 and json.loads(out)["params"] == {}


def test_compare_param_flies_and_names_the_configured_flight():
    args = ("compare", "--scenario", "turbulence", "--param", "seed=5", "--seconds", "1")
    code, out, err = run(*args, "--json")
    assert code == 0, err
    doc = json.loads(out)
    assert doc["params"] == {"turbulence": {"severity": 4, "seed": 5, "model": "milspec"}}
    code, out, err = run(*args)
    assert code == 0, err
    assert out.startswith("scenario turbulence (severity=4, seed=5, model=milspec): 20 frames")
    code, out, err = run("compare", "--departures", "--scenario", "turbulence", "--param",
                         "seed=5", "--seconds", "1")
    assert code == 0, err
    assert "(turbulence)" in out


# ------------------------------------------------------------------ refusals
def scenario_file(tmp_path) -> str:
    from kss747 import scenario_files
    h = kinematic_scenarios.rest(1.0)
    names = list(scenario_files.REQUIRED_COLUMNS)
    path = tmp_path / "rest.csv"
    path.write_text(",".join(names) + "\n" + "".join(
        ",".join(repr(float(h.si[n][k])) for n in names) + "\n" for k in range(20)))
    return str(path)


LONG = "9" * 5000
REFUSED = [
    (["severity"], "'severity' is not NAME=VALUE"),
    (["=4"], "'=4' is not NAME=VALUE"),
    (["sev=4"], "scenario 'turbulence' has no parameter 'sev' (its parameters: severity, seed, "
                "model)"),
    (["Severity=4"], "scenario 'turbulence' has no parameter 'Severity'"),
    (["severity=0"], "turbulence severity must be 1..7, not '0'"),
    (["severity=8"], "turbulence severity must be 1..7, not '8'"),
    (["seed=2147483648"], "turbulence seed must be 0..2147483647, not '2147483648'"),
    ([f"seed={LONG}"], "turbulence seed must be 0..2147483647, not '99999999999999999999'... "
                       "(5000 characters)"),
    (["seed=1_0"], "turbulence seed: '1_0' is not a decimal number (digits 0-9)"),
    (["seed=٣"], "turbulence seed: '٣' is not a decimal number (digits 0-9)"),
    (["seed=-1"], "turbulence seed: '-1' is not a decimal number (digits 0-9)"),
    (["seed=+3"], "turbulence seed: '+3' is not a decimal number (digits 0-9)"),
    (["seed=3.0"], "turbulence seed: '3.0' is not a decimal number (digits 0-9)"),
    (["seed="], "turbulence seed: '' is not a decimal number (digits 0-9)"),
    (["model=Tustin"], "turbulence model must be one of milspec, tustin, not 'Tustin'"),
    (["model=dryden"], "turbulence model must be one of milspec, tustin, not 'dryden'"),
    (["seed=1", "seed=2"], "turbulence seed given twice"),
]


@pytest.mark.parametrize("command", ["fly", "timing", "compare"])
@pytest.mark.parametrize("given, message", REFUSED)
def test_a_bad_param_is_one_usage_error_and_nothing_is_flown(flight_cache, command, given,
                                                             message):
    args = [a for g in given for a in ("--param", g)]
    code, out, err = run(command, "--scenario", "turbulence", *args)
    assert code == 2, out + err
    errors = [line for line in err.splitlines() if line.startswith("Error:")]
    assert len(errors) == 1 and errors[0].startswith(f"Error: Invalid value for '--param': "
                                                     f"{message}"), err
    assert "Traceback" not in err and out == ""
    assert not flight_cache.exists()                             # nothing flown


@pytest.mark.parametrize("command", ["fly", "timing", "compare"])
def test_a_scenario_without_parameters_takes_none(flight_cache, tmp_path, command):
    for scenario, name in (("takeoff", "'takeoff'"), ("rest", "'rest'"),
                           (scenario_file(tmp_path), None)):
        code, out, err = run(command, "--scenario", scenario, "--param", "seed=3")
        assert code == 2, out + err
        name = name or repr(scenario)
        assert (f"Error: Invalid value for '--param': scenario {name} has no parameters (given "
                "'seed'; kss747 fly --list shows which have)") in err
    assert not flight_cache.exists()


def test_compare_all_takes_no_param(flight_cache):
    code, out, err = run("compare", "--param", "seed=3")
    assert code == 2
    assert ("Error: Invalid value for '--param': a parameter is of one scenario: name it "
            "(--scenario NAME; kss747 fly --list shows each one's)") in err
    assert not flight_cache.exists()


# ------------------------------------------------------------------ the number rule
def reference(text: str, low: int, high: int):
    """The value a strict ASCII parser gives ``text`` for an integer parameter low..high, or
    None where it gives none."""
    s = text.strip(" \t")
    if not s or not set(s) <= set("0123456789"):
        return None
    value = int(s)
    return value if low <= value <= high else None


@given(st.one_of(st.text(alphabet="0123456789 \t+-_.e٣\u00a0x", max_size=14),
                 st.integers(-10, 2**32).map(str)))
def test_an_integer_parameter_takes_exactly_ascii_digits_in_range(text):
    for p in (SEVERITY, SEED):
        expected = reference(text, p.low, p.high)
        if expected is None:
            with pytest.raises(ParameterError):
                p.parse(text, "turbulence")
        else:
            assert p.parse(text, "turbulence") == expected


# ------------------------------------------------------------------ from Python
def test_configure_sets_the_given_and_keeps_the_others():
    sc = FLOWN["turbulence"]
    assert scenario_params.configure(sc, {}) is sc
    once = scenario_params.configure(sc, {"seed": 3})
    twice = scenario_params.configure(once, {"severity": 6})
    assert twice.values == (("severity", 6), ("seed", 3), ("model", "milspec"))
    assert "severity 6" in twice.description and "random seed 3" in twice.description
    assert twice.history(0.5).meta["params"] == {"severity": 6, "seed": 3, "model": "milspec"}


def test_configure_refuses_what_the_scenario_does_not_take():
    with pytest.raises(ParameterError, match="has no parameter 'flaps'"):
        scenario_params.configure(FLOWN["turbulence"], {"flaps": 1})
    with pytest.raises(ParameterError, match="scenario 'roll' has no parameters"):
        scenario_params.configure(FLOWN["roll"], {"seed": 1})
    with pytest.raises(Kss747ArgumentError, match="turbulence severity must be 1..7, not 9"):
        scenario_params.configure(FLOWN["turbulence"], {"severity": 9})
    with pytest.raises(Kss747ArgumentTypeError):
        scenario_params.configure(FLOWN["turbulence"], {"severity": True})
    with pytest.raises(ParameterError, match="must be one of milspec, tustin, not 'von karman'"):
        turbulence(model="von karman")
    assert issubclass(ParameterError, ValueError)
