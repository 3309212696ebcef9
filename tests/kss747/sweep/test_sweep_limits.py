"""docs/reliability.md#sweep-specs: a spec is refused at its file and key before anything is
expanded or flown (``kss747.sweep.spec``: depth, text, integers, run count); the sweep API
raises only documented Kss747Errors, checked before anything runs; a sweep says how many
workers it used; a scenario file without the aircraft channels gives empty cue columns.
A fuzz test feeds arbitrary specs (TOML and JSON) to ``kss747 sweep``."""
from __future__ import annotations

import json
import os

import pytest
from click.testing import CliRunner
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from kss747 import kinematic_scenarios, scenario_files, sweep
from kss747.cli import cli
from kss747.errors import Kss747ArgumentError, Kss747ArgumentTypeError


def write(tmp_path, text: str, name: str = "spec.toml") -> str:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    return str(path)


def refused(path: str, message: str) -> str:
    """load_spec's SpecError and the CLI's one Error line, both naming the file."""
    with pytest.raises(sweep.SpecError) as info:
        sweep.load_spec(path)
    assert str(info.value).startswith(path) and message in str(info.value), info.value
    result = CliRunner().invoke(cli, ["sweep", path])
    assert result.exit_code == 1 and "Traceback" not in result.output, result.output
    assert result.output.strip().splitlines() == [f"Error: {info.value}"], result.output
    return str(info.value)


def nested(depth: int, opening: str, closing: str) -> str:
    return opening * depth + closing * depth


@pytest.mark.parametrize("name, text, message", [
    ("spec.toml", 'scenarios = ["rest"]\nseconds = ' + "9" * 400,
     "spec.toml: seconds: an integer of 1329 bits (a spec's integers are within 64 bits)"),
    ("spec.json", '{"scenarios": ["rest"], "seconds": ' + "9" * 400 + "}",
     "spec.json: seconds: an integer of 1329 bits"),
    ("spec.toml", 'scenarios = ["rest"]\nseconds = ' + "1" * 5000,
     "spec.toml: bad TOML: Exceeds the limit (4300 digits) for integer string conversion"),
    ("spec.json", '{"scenarios": ["rest"], "seconds": ' + "1" * 5000 + "}",
     "spec.json: bad JSON: Exceeds the limit (4300 digits) for integer string conversion"),
    ("spec.toml", 'scenarios = ["rest"]\nx = ' + nested(100_000, "[", "]"),
     "spec.toml: nested deeper than 16 levels of arrays and tables"),
    ("spec.toml", 'scenarios = ["rest"]\nx = ' + "{a = " * 100_000 + "1" + "}" * 100_000,
     "spec.toml: nested deeper than 16 levels of arrays and tables"),
    ("spec.json", '{"scenarios": ["rest"], "x": ' + nested(100_000, "[", "]") + "}",
     "spec.json: nested deeper than 16 levels of arrays and tables"),
    ("spec.json", '{"scenarios": ["rest"], "x": ' + nested(17, "[", "]") + "}",
     "spec.json: x" + "[0]" * 15 + ": nested deeper than 16 levels"),
    ("spec.toml", 'scenarios = ["rest"]\n' + "a." * 20 + "b = 1",
     "spec.toml: " + ".".join("a" * 16) + ": nested deeper than 16 levels"),
    ("spec.json", '{"scenarios": ["rest"], "variants": [{"name": "a\\ud800b"}]}',
     "spec.json: variants[0].name: not Unicode text: a lone surrogate U+D800 at character 2"),
    ("spec.json", '{"scenarios": ["rest"], "variants": [{"na\\udcffme": "a"}]}',
     'spec.json: variants[0]."na\\udcffme": the key is not Unicode text'),
    ("spec.json", '{"scenarios": ["r\\udcffest.csv"]}', "spec.json: scenarios[0]: not Unicode"),
    ("spec.json", '{"scenarios": ["rest"], "scenarios": ["rest"]}',
     "spec.json: scenarios: given twice in one object"),
    ("spec.toml", 'scenarios = ["rest"]\n[[variants]]\nname = "' + "n" * 201 + '"',
     "spec.toml: variants[0].name: expected a string of 1 to 200 characters"),
    ("spec.toml", 'scenarios = ["' + "x" * 5000 + '"]',
     "spec.toml: scenarios[0]: a string of 5000 characters (at most 4096)"),
    ("spec.toml", 'scenarios = ["rest"]\n[[variants]]\nconstants = { "K\\nX1" = 1 }',
     'spec.toml: variants[0].constants."K\\nX1": no symbol of the image'),
    ("spec.toml", 'scenarios = ["rest"]\nseconds = 1\nseconds = 2\n',
     "spec.toml:3:12: bad TOML: Cannot overwrite a value"),
    ("spec.toml", 'scenarios = ["rest"]\nseconds = [1,\n  x]\n',
     "spec.toml:3:3: bad TOML: Invalid value"),
])
def test_a_spec_beyond_its_limits_is_refused_at_its_key(tmp_path, name, text, message):
    """Before: OverflowError, ValueError, RecursionError (JSON and TOML), the lone surrogate
    flown in every run and lost at the write; now one SpecError naming the file and key."""
    refused(write(tmp_path, text, name), message)


def test_runs_are_counted_before_they_are_expanded(tmp_path):
    """3,000 variants of 100,000 runs each (was: 3.8 GB, then MemoryError) is refused from the
    lengths of its lists, before a single run record is made; so are many small variants."""
    axis = str(list(range(1, 11)))
    variant = (f"[[variants]]\nseconds = {axis}\nscale = {{ force = {axis}, rates = {axis}, "
               f"accelerations = {axis}, bumps = {axis} }}\n")
    text = 'scenarios = ["rest"]\n' + variant * 3000
    assert len(text) < sweep.SPEC_LIMIT
    refused(write(tmp_path, text), "spec.toml: variants: the spec expands to 300000000 runs, "
                                   "more than 100000")
    alone = variant.replace("seconds = [1,", "seconds = [0.05, 1,")           # 11 x 10^4
    refused(write(tmp_path, 'scenarios = ["rest"]\n' + alone + variant),
            "spec.toml: variants[0]: the spec expands to 210000 runs, more than 100000")
    many = {"scenarios": ["rest", "rest"], "variants": [{"seconds": [1, 2]}] * 25_001}
    refused(write(tmp_path, json.dumps(many), "spec.json"),
            "spec.json: variants: the spec expands to 100004 runs")


def test_a_spec_at_the_limits_loads(tmp_path):
    """16 levels is allowed (a list of lists is then refused for what it is, not its depth);
    a name of 200 characters and 100,000 runs load."""
    seconds = 1
    for _ in range(14):                   # the innermost list is at level 15, its number 16
        seconds = [seconds]
    deep = write(tmp_path, json.dumps({"scenarios": ["rest"], "seconds": seconds}), "deep.json")
    refused(deep, "deep.json: seconds[0]: expected a finite number")
    spec = sweep.load_spec(write(tmp_path, f'scenarios = ["rest"]\n[[variants]]\nname = '
                                           f'"{"n" * 200}"\nscale = {{ force = '
                                           f'{list(range(1, 1001))}, rates = '
                                           f'{list(range(1, 101))} }}\n'))
    assert len(spec.runs) == sweep.MAX_RUNS and spec.runs[-1].variant.startswith("n" * 200)


@pytest.fixture(scope="module")
def small(tmp_path_factory) -> sweep.Spec:
    path = tmp_path_factory.mktemp("spec") / "s.toml"
    path.write_text('seconds = 0.5\nscenarios = ["rest"]\n')
    return sweep.load_spec(str(path))


@pytest.mark.parametrize("kwargs, error, message", [
    ({"workers": -3}, Kss747ArgumentError, "workers must be 1..1024, not -3"),
    ({"workers": 0}, Kss747ArgumentError, "workers must be 1..1024, not 0"),
    ({"workers": "2"}, Kss747ArgumentTypeError, "workers must be an int, not '2' (str)"),
    ({"workers": 2.5}, Kss747ArgumentTypeError, "workers must be an int, not 2.5 (float)"),
    ({"workers": True}, Kss747ArgumentTypeError, "workers must be an int, not True"),
    ({"address": 5}, Kss747ArgumentTypeError, "address must be a str, not 5 (int)"),
    ({"address": "tcp://x:1", "workers": 2}, Kss747ArgumentError, "workers is for local"),
    ({"progress": 5}, Kss747ArgumentTypeError, "progress must be callable"),
    ({"flyer": "fly"}, Kss747ArgumentTypeError, "flyer must be callable"),
    ({"flyer": lambda run: {}}, Kss747ArgumentTypeError, "flyer must be picklable"),
])
def test_run_sweep_checks_its_arguments_before_anything_runs(small, kwargs, error, message):
    with pytest.raises(error, match=message.replace("(", r"\(").replace(")", r"\)")):
        sweep.run_sweep(small, **kwargs)


def test_run_sweep_of_what_is_not_a_spec(small):
    with pytest.raises(Kss747ArgumentTypeError, match=r"spec must be a Spec, not 'x' \(str\)"):
        sweep.run_sweep("x")
    bad = sweep.Spec(small.path, (small.runs[0], small.runs[0]), (), ())
    with pytest.raises(Kss747ArgumentError, match=r"spec.runs\[1\] must be a Run of index 1"):
        sweep.run_sweep(bad)


def test_write_table_and_read_csv_raise_documented_errors(tmp_path, small):
    table = sweep.make_table(small, {})
    with pytest.raises(Kss747ArgumentTypeError, match="table must be a Table, not 'str'"):
        sweep.write_table(str(tmp_path / "x.csv"), "str")
    with pytest.raises(Kss747ArgumentTypeError, match="path must be a path"):
        sweep.write_table(5, table)
    assert not list(tmp_path.iterdir())
    for text, message in (("", "line 1: no header"),
                          ("run\nabc", "line 2, column run: 'abc' is not an integer"),
                          ("run\n1_0", "line 2, column run: '1_0' is not an integer"),
                          ("run,seconds\n1,٣", "line 2, column seconds: '٣' is not a number"),
                          ("run,seconds\n1", "line 2: 1 cells, but the header names 2"),
                          ("run,run\n1,2", "column 'run' is named twice"),
                          ("run\n" + "9" * 30, "is not an integer")):
        with pytest.raises(sweep.TableError, match=message):
            sweep.read_csv(text)
    with pytest.raises(Kss747ArgumentTypeError, match=r"text must be a str, not 123 \(int\)"):
        sweep.read_csv(123)
    assert sweep.read_csv(sweep.table_csv(table)) == table
    with pytest.raises(sweep.TableError, match=r"row 0, column 'frames': expected an int"):
        sweep.Table(("frames",), (("x",),))


def test_an_interrupted_table_round_trips(small):
    table = sweep.make_table(small, {})
    assert table.column("status") == ["interrupted"] and table.column("frames") == [None]
    assert sweep.read_csv(sweep.table_csv(table)) == table


def test_the_summary_names_the_workers_used(tmp_path):
    """Was: '--workers 1024' for a 1-run sweep said 'on 1024 workers'."""
    spec = write(tmp_path, 'seconds = 0.5\nscenarios = ["rest"]\n')
    result = CliRunner().invoke(cli, ["sweep", spec, "--workers", "1024", "--out",
                                       str(tmp_path / "t.csv")])
    assert result.exit_code == 0, result.output
    assert "on 1 local worker process(es)" in result.output
    assert "on 1 worker process(es):" in result.output and "1024" not in result.output
    assert sweep.local_workers(1024, 1) == 1 and sweep.local_workers(None, 10**6) >= 1


def test_a_scenario_file_without_aircraft_channels(tmp_path):
    """docs/scenarios.md#files calls the aircraft channels optional: a sweep over a file with only
    the required columns flies (was: KeyError 'fx_pilot' in every run); the cue columns that need
    them are empty, every other metric is there."""
    history = kinematic_scenarios.KINEMATIC["aileron-step"].history(2.0)
    lines = [",".join(scenario_files.REQUIRED_COLUMNS)]
    lines += [",".join(repr(float(history.si[c][k])) for c in scenario_files.REQUIRED_COLUMNS)
              for k in range(len(history.t))]
    path = tmp_path / "bare.csv"
    path.write_text("\n".join(lines) + "\n")
    spec = write(tmp_path, f'seconds = 2\nscenarios = [{json.dumps(str(path))}]\n')
    result = sweep.run_sweep(sweep.load_spec(spec), workers=1)
    row = dict(zip(result.table.columns, result.table.rows[0]))
    assert row["status"] == "ok", row["error"]
    assert row["frames"] == 40 and row["peak_MROLLC_rad"] > 0
    cues = [c for c in sweep.METRIC_COLUMNS if c[:3] in ("fx_", "fy_", "fz_", "p_r", "p_p",
                                                          "q_r", "q_p", "r_r", "r_p")]
    assert len(cues) == 12 and all(row[c] is None for c in cues)
    assert sweep.read_csv(sweep.table_csv(result.table)) == result.table


# ---- the fuzz test --------------------------------------------------------------------------

KEYS = ["scenarios", "seconds", "turbulence", "variants", "name", "constants", "scale",
        "severity", "seed", "model", "KX1", "KP1", "force", "rates", "x", ""]
ANY_TEXT = st.text(st.characters(categories=["L", "N", "P", "Zs", "Cc", "Cs"]), max_size=8)
"""Text with control characters and lone surrogates (Cs), which st.text leaves out."""
TEXTS = st.one_of(st.sampled_from(["rest", "turbulence", "aileron-step", "milspec", "nope",
                                   "\ud800", "a\nb", "", "x" * 5000]), ANY_TEXT)
LEAVES = st.one_of(st.none(), st.booleans(), st.integers(), st.just(10**30),
                   st.floats(allow_nan=True), st.sampled_from([0.05, 0.5, 1, -0.02, 3600.05]),
                   TEXTS)
VALUES = st.recursive(LEAVES, lambda inner: st.one_of(
    st.lists(inner, max_size=4),
    st.dictionaries(st.sampled_from(KEYS) | ANY_TEXT, inner, max_size=4)),
    max_leaves=20)
GOOD = st.sampled_from([0.05, 0.1, 1, 2, -0.02, 0.3, -0.015])
NUMBERS = st.one_of(GOOD, GOOD, st.sampled_from([1e3, 1e4, 0.07, -1, 0, 10**30, 2**63]), LEAVES)
NAMES = st.one_of(st.sampled_from(["a", "\ud800", "b\udcff", "n" * 201, "x\ny", ""]), ANY_TEXT)


def _axis(values):
    return st.one_of(values, st.lists(values, max_size=3))


VARIANTS = st.fixed_dictionaries({}, optional={
    "name": NAMES, "seconds": _axis(NUMBERS),
    "constants": st.dictionaries(st.sampled_from(["KX1", "KP1", "KR15", "TIMER", "NOPE"]),
                                 _axis(NUMBERS), max_size=2),
    "scale": st.dictionaries(st.sampled_from(["force", "rates", "VPR", "bumps", "VCSAB"]),
                             _axis(NUMBERS), max_size=2)})
SCENARIO = st.sampled_from(["rest", "aileron-step", "turbulence", "turbulence", "nope"])
SHAPED = st.fixed_dictionaries(                  # the format's own shape, values near the edges
    {"scenarios": st.one_of(SCENARIO, st.lists(SCENARIO, min_size=1, max_size=3), VALUES),
     "variants": st.lists(VARIANTS, max_size=3)},
    optional={"seconds": _axis(NUMBERS),
              "turbulence": st.fixed_dictionaries({}, optional={
                  "severity": _axis(st.one_of(st.integers(0, 8), NUMBERS)),
                  "seed": _axis(st.one_of(st.integers(-1, 2**31), NUMBERS)),
                  "model": _axis(st.one_of(st.sampled_from(["milspec", "tustin"]), TEXTS))})})
SPECS = st.one_of(SHAPED, SHAPED, SHAPED, st.dictionaries(st.sampled_from(KEYS), VALUES,
                                                         max_size=5))


def toml_text(value, key: str = "") -> str:
    """A TOML document of a dict (inline values; strings JSON-escaped, which TOML reads)."""
    def inline(v):
        if isinstance(v, dict):
            return "{" + ", ".join(f"{json.dumps(k)} = {inline(x)}" for k, x in v.items()) + "}"
        if isinstance(v, list):
            return "[" + ", ".join(inline(x) for x in v) + "]"
        if isinstance(v, bool):
            return "true" if v else "false"
        if v is None:
            return '""'
        if isinstance(v, float):
            return "nan" if v != v else ("inf" if v > 0 else "-inf") if abs(v) == float(
                "inf") else repr(v)
        return json.dumps(v) if isinstance(v, str) else str(v)
    return "".join(f"{json.dumps(k)} = {inline(v)}\n" for k, v in value.items())


@pytest.mark.parametrize("kind", ["toml", "json"])
@settings(max_examples=200, deadline=None, suppress_health_check=list(HealthCheck))
@given(spec=SPECS, garble=st.sampled_from(["", "", "cut", "byte"]))
def test_any_spec_is_runs_or_one_located_error(tmp_path_factory, kind, spec, garble):
    """Arbitrary specs (the format's keys and others, nested values, huge and odd numbers,
    lone surrogates, a line cut short, a byte that is not UTF-8): ``load_spec`` gives runs
    whose table can be written and read back, or one SpecError naming the file (and the
    key), which ``kss747 sweep`` prints as its one Error line, exit 1; never a traceback or a
    hang, and the spec, the only file there, is never written."""
    folder = tmp_path_factory.mktemp("fuzz")
    text = json.dumps(spec) if kind == "json" else toml_text(spec)
    data = text.encode("utf-8", "surrogatepass")
    data = data[: len(data) // 2] if garble == "cut" else data + b"\xff" * (garble == "byte")
    path = folder / f"s.{kind}"
    path.write_bytes(data)
    try:
        loaded = sweep.load_spec(str(path))
    except sweep.SpecError as exc:
        assert str(exc).startswith(f"{path}") and "\n" not in str(exc), exc
        result = CliRunner().invoke(cli, ["sweep", str(path), "--out", str(folder / "t.csv")])
        assert result.exit_code == 1 and result.exception.__class__ is SystemExit, result
        assert result.output.splitlines()[-1] == f"Error: {exc}", result.output
    else:                                # the table of its runs can be written, and read back
        table = sweep.make_table(loaded, {})
        assert len(table.rows) == len(loaded.runs) <= sweep.MAX_RUNS
        sweep.write_table(str(folder / "t.csv"), table)
        assert sweep.read_csv((folder / "t.csv").read_text(encoding="utf-8")) == table
        sweep.write_table(str(folder / "t.parquet"), table)
    assert path.read_bytes() == data
    assert set(os.listdir(folder)) <= {path.name, "t.csv", "t.parquet"}
