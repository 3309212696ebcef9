"""Geometry and Table-1 files are untrusted input (docs/reliability.md#untrusted-files): every
problem is a GeometryError naming the file and the field, never another exception, whatever the file
holds."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest
from click.testing import CliRunner
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from kss747 import platform as pf
from kss747.cli import cli
from kss747.platform import datafile

G = pf.default_geometry()
TABLE1 = json.loads((datafile.resources.files("kss747") / "data" / pf.TABLE1).read_text())


def geometry_text(**changes) -> str:
    d = G.to_dict()
    d.update(changes)
    return json.dumps(d)


def table1_text(**changes) -> str:
    d = dict(TABLE1)
    d.update(changes)
    return json.dumps(d)


@pytest.mark.parametrize("text, message", [
    ("[" * 100000, "not a geometry file: nested deeper than 16 levels"),  # RecursionError before
    (geometry_text(notes={"a": json.loads("[" * 15 + "]" * 15)}),
     "not a geometry file: nested deeper than 16 levels"),
    (geometry_text()[:-1] + ', "leg_mx": 2.0}', "unknown key 'leg_mx'"),
    (geometry_text().replace(f'"leg_min": {G.leg_min!r}', '"leg_min": ' + "9" * 5000),
     "not a geometry file: an integer of 5000 digits (at most 20)"),  # ValueError before
    (geometry_text(leg_max=float("nan")), "not a geometry file: NaN is not a number in JSON"),
    (geometry_text(base_joints=[[12345.678, 0, 0]] + G.base_joints.tolist()[1:]).replace(
        "12345.678", "1e400"),
     "base_joints[0][0]: inf m is outside -1000 .. 1000 m"),              # overflow
    (geometry_text(platform_joints=[[0, 0, "a"]] * 6),
     'platform_joints[0][2]: expected a number, got "a" (and 5 more)'),
    (geometry_text(leg_speed_max=-1), "leg_speed_max: -1 m/s is outside 0 .. 1000 m/s"),
    (geometry_text(name=["a"]), 'name: expected a string, got ["a"]'),
])
def test_bad_geometry_file_is_one_located_error(tmp_path, text, message):
    path = tmp_path / "g.json"
    path.write_text(text)
    with pytest.raises(pf.GeometryError) as info:
        pf.load_geometry(path)
    assert str(info.value) == f"{path}: {message}"


def test_every_problem_gets_its_own_line(tmp_path):
    path = tmp_path / "g.json"
    path.write_text(geometry_text(leg_min="short", leg_max=None, units={"length": "ft"}))
    with pytest.raises(pf.GeometryError) as info:
        pf.load_geometry(path)
    assert str(info.value).splitlines() == [
        f"{path}: units: must be {{'length': 'm', 'speed': 'm/s'}}, got {{\"length\": \"ft\"}}",
        f'{path}: leg_min: expected a number, got "short"',
        f"{path}: leg_max: expected a number, got null"]


def test_a_device_or_oversized_geometry_file_is_refused(tmp_path, monkeypatch):
    """Bounded inputs (docs/reliability.md#inputs): `kss747 platform --geometry /dev/zero` gave
    MemoryError."""
    result = CliRunner().invoke(cli, ["platform", "--geometry", "/dev/zero"])
    assert result.exit_code == 1 and result.output == (
        "Error: /dev/zero: cannot read geometry file: it is a character device, not a regular "
        "file\n")
    path = tmp_path / "g.json"
    path.write_text(geometry_text())
    monkeypatch.setattr(datafile, "DATA_LIMIT", 1000)
    with pytest.raises(pf.GeometryError, match="larger than the limit of 1,000 bytes"):
        pf.load_geometry(path)


@pytest.mark.parametrize("changes, message", [
    ({"velocity": [0.6, 0.6, 0.9, 20, 20]},
     "velocity: expected a list of 6 numbers, got 5 entries"),
    ({"position_min": [1.24, -1.21, -0.85, -36, -32, -28]}, "position_min[0]: must be negative"),
    ({"position_units": ["mm", "m", "m", "deg", "deg", "deg"]}, "position_units: must be 3 x 'm'"),
    ({"g_m_s2": "9.81"}, 'g_m_s2: expected a number, got "9.81"'),
    ({"jerk": [30, 30, 50, None, None, True]}, "jerk[5]: expected a number, got true"),
    ({"axes": ["x", "y", "z", "yaw", "pitch", "roll"]}, "axes: must be"),
])
def test_bad_table1_file_names_the_field(tmp_path, changes, message):
    path = tmp_path / "t1.json"
    path.write_text(table1_text(**changes))
    with pytest.raises(pf.GeometryError) as info:
        pf.load_table1(path)
    assert str(info.value).startswith(f"{path}: {message}")


def test_table1_file_as_documented_reads_back():
    """The packaged file in SI: pitch +34/-32 deg, x acceleration 0.5 g, no rotational jerk."""
    t = pf.load_table1()
    assert t.position_max[4] == pytest.approx(math.radians(34.0))
    assert t.acceleration[0] == pytest.approx(0.5 * 9.81) and np.all(np.isinf(t.jerk[3:]))


# --- fuzz: a result or a GeometryError, nothing else -------------------------------------------

JSON = st.recursive(st.none() | st.booleans() | st.integers() | st.floats() | st.text(max_size=5),
                    lambda inner: st.lists(inner, max_size=7)
                    | st.dictionaries(st.text(max_size=5), inner, max_size=4), max_leaves=30)
KEYS = st.sampled_from(list(G.to_dict()) + ["extra", "_comment"])
FUZZ = settings(max_examples=300, deadline=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture])


def _load(path, text: str | bytes, loader) -> None:
    path.write_bytes(text if isinstance(text, bytes) else text.encode("utf-8", "surrogatepass"))
    try:
        loader(path)
    except pf.GeometryError as exc:
        assert str(exc).startswith(f"{path}:")        # (a bad byte: FILE:LINE:COLUMN:)


@FUZZ
@given(st.lists(st.tuples(KEYS, JSON), max_size=3), st.integers(0, 5), st.integers(0, 2),
       st.floats(allow_nan=True, allow_infinity=True) | JSON)
def test_fuzz_mutated_geometry_files(tmp_path, edits, row, column, entry):
    d = G.to_dict()
    d["base_joints"][row][column] = entry
    for key, value in edits:
        d[key] = value
    _load(tmp_path / "g.json", json.dumps(d), pf.load_geometry)


@FUZZ
@given(st.binary(max_size=200)
       | st.text(alphabet="[]{}\":,0123456789.e-+ ntrufalsNI", max_size=200))
def test_fuzz_arbitrary_geometry_bytes(tmp_path, data):
    _load(tmp_path / "g.json", data, pf.load_geometry)


@FUZZ
@given(st.lists(st.tuples(st.sampled_from(list(TABLE1) + ["extra"]), JSON), max_size=3))
def test_fuzz_mutated_table1_files(tmp_path, edits):
    d = dict(TABLE1)
    for key, value in edits:
        d[key] = value
    _load(tmp_path / "t1.json", json.dumps(d), pf.load_table1)
