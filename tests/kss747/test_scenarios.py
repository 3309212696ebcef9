"""kss747.scenarios / kss747.catalog: the kinematic scenarios are one consistent motion each,
scenario files are read or refused with one located message (docs/scenarios.md#files)."""
from __future__ import annotations

import math
import re

import numpy as np
import pytest

from kss747 import catalog
from kss747 import kinematic_scenarios as KS
from kss747 import scenario_files as SF
from kss747 import scenarios as S
from kss747.frame import FRAME_S
from kss747.variables import G

KINEMATIC = list(KS.KINEMATIC)


@pytest.fixture(scope="module", params=KINEMATIC)
def history(request):
    return KS.KINEMATIC[request.param].history(30.0)


def test_history_has_the_interface_keys(history):
    assert history.frames == 600
    np.testing.assert_allclose(history.t, np.arange(600) * FRAME_S)
    assert set(history.si) == set(S.INPUT_SYMBOLS)
    assert set(history.discretes) == set(S.DISCRETES)
    assert set(S.AIRCRAFT_KEYS) <= set(history.aircraft)
    for col in (*history.si.values(), *history.discretes.values(), *history.aircraft.values()):
        assert col.shape == (600,)


def test_trig_pairs_are_one_angle(history):
    si = history.si
    for c, s in (("VCSAB", "VSNAB"), ("VCSB", "VSNB"), ("VCSPB", "VSNPB")):
        np.testing.assert_allclose(si[c] ** 2 + si[s] ** 2, 1.0, atol=1e-12)
    np.testing.assert_allclose(si["VSNPB"], np.sin(history.aircraft["theta"]), atol=1e-12)
    np.testing.assert_allclose(si["VSNRB"], np.sin(history.aircraft["phi"]), atol=1e-12)


def test_forces_and_accelerations_follow_the_program_definitions(history):
    """Appendix A section 3: UWD = g F_x/W off ground (and the wind-to-body transformation
    gives UBD..), UBD = g F_x/W on ground: the F/W columns and the accelerations agree."""
    derived = SF.accelerations_from_forces(history.si, history.discretes["on_ground"])
    for name, value in derived.items():
        np.testing.assert_allclose(value, history.si[name], atol=1e-9, err_msg=name)


def test_rates_are_the_derivatives_of_the_angles_and_rates(history):
    """p q r from the Euler angles, p' q' r' their derivatives (central differences agree to
    the frame step, away from the steps of the prescribed accelerations)."""
    a = history.aircraft
    for rate, acc in (("p", "pdot"), ("q", "qdot"), ("r", "rdot")):
        numeric = np.gradient(a[rate], FRAME_S)
        close = np.abs(numeric - a[acc]) <= 0.02 * np.max(np.abs(a[acc])) + 1e-9
        assert close.mean() > 0.95, rate
    euler_rate = np.gradient(a["phi"], FRAME_S)
    expected = a["p"] + (a["q"] * np.sin(a["phi"]) + a["r"] * np.cos(a["phi"])) * np.tan(
        a["theta"])
    assert np.mean(np.abs(euler_rate - expected) < 2e-3) > 0.95


def test_pilot_specific_force_at_rest_is_minus_g():
    a = KS.rest(1.0).aircraft
    np.testing.assert_allclose(a["fz_pilot"], -G)
    np.testing.assert_allclose(a["fx_pilot"], 0.0, atol=1e-12)


def test_aileron_step_is_fig_1():
    """Fig. 1 / section 2: after an aileron step the roll rate becomes constant in about 1 s;
    the bank angle grows as long as the aileron is held."""
    h = KS.aileron_step(12.0)
    t, phi = h.t, h.aircraft["phi"]
    rate = np.gradient(phi, FRAME_S)
    target = KS.AILERON["rate"]
    settled = (t >= 2.0) & (t < 6.0)
    assert np.all(np.abs(rate[settled] - target) < 0.05 * target)
    assert rate[t == 1.5][0] < 0.9 * target                 # still building up at 0.5 s
    assert math.degrees(phi[-1]) == pytest.approx(25.0, abs=0.5)
    assert h.si["VRRD"][int(round(1.0 / FRAME_S))] == pytest.approx(target / 0.3, rel=1e-6)


def test_transition_scenarios_change_ground_state_once():
    for name, change_at in (("liftoff", 7.0), ("touchdown-step", 3.0)):
        g = KS.KINEMATIC[name].history(20.0).discretes["on_ground"]
        edges = np.flatnonzero(np.diff(g.astype(int)))
        assert edges.tolist() == [int(round(change_at / FRAME_S)) - 1], name


def test_freeze_and_return_to_ground_windows():
    f = KS.freeze(10.0).discretes["freeze"]
    assert np.flatnonzero(f).tolist() == list(range(60, 100))
    r = KS.return_to_ground(10.0)
    assert np.flatnonzero(r.discretes["return_to_ground"]).tolist() == list(range(160, 170))
    assert r.discretes["on_ground"][160:].all() and r.discretes["ground_speed_zero"][160:].all()


def _write_csv(path, history, drop=(), extra=None):
    cols = {"t": history.t, **{k: history.si[k] for k in SF.REQUIRED_COLUMNS},
            **{k: history.discretes[k].astype(int) for k in S.DISCRETES}}
    for k in drop:
        cols.pop(k)
    cols.update(extra or {})
    names = list(cols)
    lines = [",".join(names)] + [",".join(repr(float(cols[n][i])) for n in names)
                                 for i in range(history.frames)]
    path.write_text("\n".join(lines) + "\n")
    return path


def test_csv_and_npz_files_round_trip(tmp_path):
    h = KS.touchdown_step(5.0)
    back = catalog.get(str(_write_csv(tmp_path / "td.csv", h))).history(5.0)
    for k in S.INPUT_SYMBOLS:
        np.testing.assert_allclose(back.si[k], h.si[k], atol=1e-9, err_msg=k)
    for k in S.DISCRETES:
        np.testing.assert_array_equal(back.discretes[k], h.discretes[k])
    npz = tmp_path / "td.npz"
    np.savez(npz, **{k: h.si[k] for k in SF.REQUIRED_COLUMNS}, on_ground=h.discretes["on_ground"])
    back = catalog.get(str(npz)).history(2.0)
    assert back.frames == 40
    np.testing.assert_allclose(back.si["WBD"], h.si["WBD"][:40], atol=1e-9)


@pytest.mark.parametrize("change, message", [
    (dict(drop=["VPR"]), "missing column VPR"),
    (dict(extra={"VPRX": None}), "unknown column VPRX"),
    (dict(extra={"freeze": [0, 2] * 10}), r"bad.csv:3: column freeze \(frame 1\): 2.0"),
    (dict(extra={"t": np.arange(20) * 0.1}), r"bad.csv:3: column t \(frame 1\)"),
])
def test_bad_file_gets_one_located_message(tmp_path, change, message):
    h = KS.rest(1.0)
    extra = {k: (np.zeros(20) if v is None else np.asarray(v))
             for k, v in change.get("extra", {}).items()}
    path = _write_csv(tmp_path / "bad.csv", h, change.get("drop", ()), extra)
    with pytest.raises(S.ScenarioError, match=message):
        catalog.get(str(path))


def test_bad_cell_names_file_line_and_column(tmp_path):
    path = _write_csv(tmp_path / "bad.csv", KS.rest(1.0))
    lines = path.read_text().splitlines()
    lines[4] = lines[4].replace("0.0", "zero", 1)
    path.write_text("\n".join(lines))
    with pytest.raises(S.ScenarioError, match=r"bad.csv:5: column MFXWB: 'zero' is not a number"):
        catalog.get(str(path))


@pytest.mark.parametrize("cell", ["1_0", "\u0663", "0x1", "", "1e", "--1", "1.5.1"])
def test_a_cell_is_an_ascii_decimal_number(tmp_path, cell):
    """docs/scenarios.md#files: a cell that is not a number is an error at its line; Python's
    float takes '1_0' (10) and the Arabic-Indic '\u0663' (3), which would fly a wrong input."""
    path = _write_csv(tmp_path / "bad.csv", KS.rest(1.0))
    lines = path.read_text().splitlines()
    cells = lines[3].split(",")
    cells[1] = cell
    lines[3] = ",".join(cells)
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(S.ScenarioError, match=r"bad.csv:4: column MFXWB: .* is not a number"):
        catalog.get(str(path))


@pytest.mark.parametrize("cell", ["nan", "-inf", "1e999"])
def test_a_non_finite_cell_is_refused_at_its_line(tmp_path, cell):
    path = _write_csv(tmp_path / "bad.csv", KS.rest(1.0))
    text = path.read_text().splitlines()
    cells = text[2].split(",")
    cells[1] = cell
    text[2] = ",".join(cells)
    path.write_text("# a comment line before the header\n" + "\n".join(text) + "\n")
    with pytest.raises(S.ScenarioError, match=r"bad.csv:4: column MFXWB: .* is not a finite"):
        catalog.get(str(path))


def test_errors_name_the_line_after_comment_lines(tmp_path):
    """The line of a bad discrete is the file's line, whatever comments precede the header."""
    h = KS.rest(1.0)
    path = _write_csv(tmp_path / "bad.csv", h, extra={"freeze": np.array([0, 0, 0, 2] * 5)})
    path.write_text("# one\n# two\n" + path.read_text())
    with pytest.raises(S.ScenarioError, match=r"bad.csv:7: column freeze \(frame 3\): 2.0"):
        catalog.get(str(path))
    npz = tmp_path / "bad.npz"
    np.savez(npz, **{k: h.si[k] for k in SF.REQUIRED_COLUMNS}, freeze=[0, 0, 2] + [0] * 17)
    with pytest.raises(S.ScenarioError, match=r"column freeze, element 2 \(frame 2\): 2.0"):
        catalog.get(str(npz))


@pytest.mark.parametrize("text, message", [
    ("root:x:0:0\n1\n", r"bad.csv:1: unknown column root:x:0:0"),
    ("t;MFXWB\n0;0\n", r"bad.csv:1: unknown column t;MFXWB"),
    ("t,MFXWB,MFXWB\n0,0,0\n", r"bad.csv:1: column MFXWB appears twice"),
    (",".join(SF.REQUIRED_COLUMNS) + "\n", r"bad.csv: no data rows after the header \(line 1\)"),
])
def test_the_header_is_checked_before_the_cells(tmp_path, text, message):
    """A file that is no scenario file (a wrong separator, another format) is told so by its
    header, not by its first cell."""
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(S.ScenarioError, match=message):
        catalog.get(str(path))


def test_file_shorter_than_the_run_is_refused(tmp_path):
    scenario = catalog.get(str(_write_csv(tmp_path / "s.csv", KS.rest(1.0))))
    with pytest.raises(S.ScenarioError, match="20 frames"):
        scenario.history(2.0)


def test_catalog_names_and_unknown():
    assert set(KS.KINEMATIC) <= set(catalog.scenario_names())
    with pytest.raises(S.ScenarioError, match="unknown scenario 'nope'.*aileron-step"):
        catalog.get("nope")
    with pytest.raises(S.ScenarioError, match="seconds"):
        S.check_seconds(float("nan"))


@pytest.mark.parametrize("content, name, message", [
    (None, "/dev/null", "not a regular file"),
    (b"PK\x03\x04 broken", "bad.npz", "not a readable NPZ file"),
    (b"t,MFXWB\n\xff\xfe\n", "bad.csv", "not UTF-8"),
    (b"", "empty.csv", "empty"),
])
def test_unreadable_scenario_files_are_one_message(tmp_path, content, name, message):
    """Bounded inputs (docs/reliability.md#inputs): a device or a huge file is refused through
    sigma2.files.read_input (regular files only, at most MAX_FILE_BYTES), a broken archive or text
    is one message."""
    path = name if content is None else str(tmp_path / name)
    if content is not None:
        (tmp_path / name).write_bytes(content)
    with pytest.raises(S.ScenarioError, match=message):
        catalog.get(path)


def test_a_byte_order_mark_is_no_part_of_the_first_column(tmp_path):
    """A CSV saved by a spreadsheet starts with U+FEFF; it was read as the column name
    '\\ufeffMFXWB' and refused as unknown."""
    path = _write_csv(tmp_path / "bom.csv", KS.rest(1.0))
    path.write_bytes(b"\xef\xbb\xbf" + path.read_bytes())
    assert catalog.get(str(path)).history(1.0).frames == 20


def test_a_row_with_another_number_of_fields_is_refused_at_its_line(tmp_path):
    path = _write_csv(tmp_path / "bad.csv", KS.rest(1.0))
    lines = path.read_text().splitlines()
    lines[5] += ",0"
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(S.ScenarioError, match=r"bad.csv:6: 22 fields, the header has 21"):
        catalog.get(str(path))


@pytest.mark.parametrize("change, message", [
    (dict(MFXWB=np.zeros((20, 2))), r"column MFXWB: expected a 1-D numeric array, got shape "
                                    r"\(20, 2\)"),
    (dict(MFXWB=np.zeros(19)), r"one common, non-zero length \(found \[19, 20\]\)"),
    (dict(MFXWB=np.r_[np.zeros(4), np.inf, np.zeros(15)]),
     r"column MFXWB, element 4 \(frame 4\): inf is not a finite number"),
    (dict(t=np.arange(20) * 0.1), r"column t, element 1 \(frame 1\): 0.1 s, expected 0.05 s"),
])
def test_a_bad_npz_file_names_the_column_and_element(tmp_path, change, message):
    """docs/scenarios.md#files for NPZ: a problem names the file, the column and the element."""
    h = KS.rest(1.0)
    path = tmp_path / "bad.npz"
    np.savez(path, **{**{k: h.si[k] for k in SF.REQUIRED_COLUMNS}, **change})
    with pytest.raises(S.ScenarioError, match=message):
        catalog.get(str(path))


@pytest.mark.parametrize("seconds, nearest", [(0.07, "0.05 s or 0.1 s"), (0.12, "0.1 s or 0.15 s"),
                                              (1.01, "1 s or 1.05 s"),
                                              (3599.99, "3599.95 s or 3600 s")])
def test_a_duration_must_be_whole_frames(seconds, nearest):
    """Defect: check_seconds took 0.07 s and frame_times rounded it to one 50 ms frame (FRAME_S,
    the 20 Hz executive): a duration that is no whole number of frames is refused, naming the
    nearest ones; binary rounding of whole frames (60.0, 0.15 = 3 frames) is no such case."""
    with pytest.raises(S.ScenarioError, match=f"not a whole number of 50 ms frames.*nearest: "
                                              f"{re.escape(nearest)}$"):
        S.check_seconds(seconds)
    for whole in (60.0, 0.15, 0.1 + 0.2, 3600, 0.05):
        assert S.check_seconds(whole) == whole


def test_every_scenario_history_refuses_a_part_frame(tmp_path):
    """The same defect one level down: Scenario.history(0.07) of a kinematic scenario (and of a
    file's first_frames) rounded to one frame; each checks the duration itself."""
    path = _write_csv(tmp_path / "s.csv", KS.rest(1.0))
    for scenario in [*KS.KINEMATIC.values(), catalog.get(str(path))]:
        with pytest.raises(S.ScenarioError, match="not a whole number of 50 ms frames"):
            scenario.history(0.07)
        assert scenario.history(0.15).frames == 3
