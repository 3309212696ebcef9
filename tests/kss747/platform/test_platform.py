"""kss747.platform: the Stewart transform (report Fig. 2 block 13), its fitted geometry and
Table 1 limit checks (docs/motion-base.md)."""
from __future__ import annotations

import itertools
import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from kss747 import platform as pf
from kss747.cli import cli
from kss747.frame import FRAME_S

G = pf.default_geometry()
T1 = pf.load_table1()
DEG = math.pi / 180


def _axis_pose(k: int, value: float) -> np.ndarray:
    pose = np.zeros(6)
    pose[k] = value
    return pose


# --- conventions -----------------------------------------------------------------------------

def test_rotation_is_report_eqs_7_1_to_7_3():
    """R's rows are the coefficients of eqs. (7.1)-(7.3) (body -> inertial, yaw-pitch-roll)."""
    rng = np.random.default_rng(7)
    for psi, th, ph in rng.uniform(-1.2, 1.2, (20, 3)):
        c, s = math.cos, math.sin
        report = np.array([
            [c(th) * c(psi), s(ph) * s(th) * c(psi) - c(ph) * s(psi),
             c(ph) * s(th) * c(psi) + s(ph) * s(psi)],
            [c(th) * s(psi), s(ph) * s(th) * s(psi) + c(ph) * c(psi),
             c(ph) * s(th) * s(psi) - s(ph) * c(psi)],
            [-s(th), s(ph) * c(th), c(ph) * c(th)],
        ])
        np.testing.assert_allclose(pf.rotation_matrices(psi, th, ph)[0], report, atol=1e-15)


def test_pitch_up_raises_the_nose():
    """theta > 0 lifts a point ahead of the centroid (z down, so its z decreases)."""
    r = pf.rotation_matrices(0.0, 0.3, 0.0)[0]
    assert (r @ [1.0, 0.0, 0.0])[2] < 0


def test_leg_lengths_match_an_independent_computation():
    """|p + R q_i - b_i| per leg with scipy's intrinsic Z-Y-X Euler rotation."""
    rng = np.random.default_rng(3)
    poses = rng.uniform(-0.4, 0.4, (50, 6))
    got = pf.leg_lengths(poses)
    base = G.base_joints + [0.0, 0.0, G.neutral_height]
    for pose, row in zip(poses, got):
        rot = Rotation.from_euler("ZYX", pose[3:]).as_matrix()
        expect = [np.linalg.norm(pose[:3] + rot @ q - b) for q, b in zip(G.platform_joints, base)]
        np.testing.assert_allclose(row, expect, rtol=0, atol=1e-13)


def test_neutral_pose_and_shapes():
    np.testing.assert_allclose(pf.leg_lengths(np.zeros((3, 6))), np.tile(G.neutral_lengths, (3, 1)))
    assert pf.leg_lengths(np.zeros(6)).shape == (6,)
    assert pf.leg_lengths(np.zeros((0, 6))).shape == (0, 6)


@pytest.mark.parametrize("bad", [np.zeros(5), np.zeros((4, 7)), np.zeros((2, 3, 6)),
                                 [[0, 0, 0, 0, 0, math.nan]], "pose"])
def test_bad_poses_raise_typed_errors(bad):
    with pytest.raises(pf.PoseShapeError):
        pf.leg_lengths(bad)


def test_jacobian_matches_finite_differences():
    rng = np.random.default_rng(5)
    poses = rng.uniform(-0.3, 0.3, (10, 6))
    jac = pf.jacobian(poses)
    h = 1e-6
    for j in range(6):
        d = _axis_pose(j, h)
        num = (pf.leg_lengths(poses + d) - pf.leg_lengths(poses - d)) / (2 * h)
        np.testing.assert_allclose(jac[:, :, j], num, atol=1e-8)


# --- forward kinematics ----------------------------------------------------------------------

def _into_workspace(direction: np.ndarray, fraction: float) -> np.ndarray:
    """``fraction`` of the way from neutral to the last of 400 steps towards ``direction`` (a point
    of the Table 1 box) before the segment first leaves the stroke."""
    ts = np.linspace(0.0, 1.0, 401)
    lengths = pf.leg_lengths(np.outer(ts, direction))
    inside = np.all((lengths > G.leg_min) & (lengths < G.leg_max), axis=1)
    t_inside = 1.0 if inside.all() else ts[np.argmin(inside) - 1]
    return fraction * t_inside * direction


TABLE1_BOX = st.tuples(*[st.floats(float(lo), float(hi))
                         for lo, hi in zip(T1.position_min, T1.position_max)])


@settings(max_examples=300, deadline=None)
@given(TABLE1_BOX.map(np.array), st.floats(0.0, 0.995))
def test_forward_inverts_inverse_from_neutral(direction, fraction):
    """Property: FK(IK(pose)) == pose to 1e-9 over poses inside the workspace (the Table 1 box cut
    down to the stroke), Newton seeded at neutral."""
    pose = _into_workspace(direction, fraction)
    lengths = pf.leg_lengths(pose)
    assert np.all((lengths > G.leg_min) & (lengths < G.leg_max))  # inside the workspace
    result = pf.forward(lengths)
    assert result.all_converged
    np.testing.assert_allclose(result.poses, pose, rtol=0, atol=1e-9)


def test_forward_follows_a_time_history_seeded_from_the_previous_frame():
    t = np.arange(0.0, 10.0, FRAME_S)
    amp = 0.45 * np.minimum(-T1.position_min, T1.position_max)
    poses = amp * np.sin(np.outer(t, [0.7, 1.1, 1.3, 0.5, 0.9, 1.7]) + np.arange(6))
    result = pf.forward(pf.leg_lengths(poses), guess=poses[0])
    np.testing.assert_allclose(result.poses, poses, rtol=0, atol=1e-9)
    assert result.iterations.max() <= 6 and np.all(result.residual <= 1e-12)


def test_forward_reports_non_convergence():
    """Lengths no pose can produce (all legs 0.1 m long): a typed error, or flags with
    strict=False."""
    impossible = np.full((2, 6), 0.1)
    with pytest.raises(pf.ConvergenceError) as info:
        pf.forward(impossible)
    assert list(info.value.frames) == [0, 1]
    result = pf.forward(impossible, strict=False)
    assert not result.converged.any() and np.all(result.residual > 1e-3)


@pytest.mark.parametrize("lengths, guess", [(np.zeros((2, 5)), None), (np.full(6, -1.0), None),
                                            (np.full(6, 2.5), np.zeros((2, 6)))])
def test_forward_bad_input(lengths, guess):
    with pytest.raises(pf.PoseShapeError):
        pf.forward(lengths, guess)


# --- the fitted geometry against Table 1 -----------------------------------------------------

def test_table1_as_printed():
    """kss747/data/table1.json is the report's Table 1 as printed (decimal commas read as points):
    position m and deg, velocity m/s and deg/s, acceleration g and deg/s^2, rate of change of
    acceleration g/s (x, y, z only); g = 9.81 m/s^2 as in Appendix A (KXU1)."""
    g0 = 9.81
    printed = {
        "position_min": [-1.24, -1.21, -0.85, -36 * DEG, -32 * DEG, -28 * DEG],
        "position_max": [1.24, 1.21, 0.85, 36 * DEG, 34 * DEG, 28 * DEG],
        "velocity": [0.610, 0.610, 0.91, 20 * DEG, 20 * DEG, 16 * DEG],
        "acceleration": [0.5 * g0, 0.5 * g0, 0.75 * g0, 20 * DEG, 30 * DEG, 20 * DEG],
        "jerk": [30 * g0, 30 * g0, 50 * g0, math.inf, math.inf, math.inf],
    }
    for key, values in printed.items():
        np.testing.assert_allclose(getattr(T1, key), values, rtol=1e-15, err_msg=key)


def test_readme_shows_the_limits_the_command_prints():
    """The table of fitted limits beside Table 1 (docs/motion-base.md) is the one
    ``kss747 platform`` prints."""
    page = (Path(__file__).resolve().parents[3] / "docs" / "motion-base.md").read_text()
    section = page.split("\n## ")[0]
    shown = [line for line in section.splitlines() if line.startswith("  ") and "|" in line]
    printed = [line for line in pf.format_description(pf.describe(G)).splitlines() if "|" in line]
    assert len(printed) == 7 and shown == printed

def test_committed_geometry_single_dof_limits_within_10_percent_of_table1():
    """Recomputed from kss747/data/kss747_base.json, every single-DOF stroke limit is within
    10 %."""
    sd = pf.single_dof_limits(G)
    for got, table in ((sd.lower, T1.position_min), (sd.upper, T1.position_max)):
        assert np.all(np.abs(got - table) <= 0.10 * np.abs(table)), (got, table)


def test_single_dof_limit_is_where_a_leg_reaches_its_stroke_end():
    sd = pf.single_dof_limits(G)
    for k in range(6):
        for value, leg, end in ((sd.lower[k], sd.lower_leg[k], sd.lower_end[k]),
                                (sd.upper[k], sd.upper_leg[k], sd.upper_end[k])):
            at = pf.leg_lengths(_axis_pose(k, value))
            assert at[leg] == pytest.approx(G.leg_max if end == "max" else G.leg_min, abs=1e-9)
            inside = pf.leg_lengths(np.outer(np.linspace(0, 1 - 1e-6, 200), _axis_pose(k, value)))
            assert np.all((inside >= G.leg_min) & (inside <= G.leg_max))


def test_symmetric_layout_has_symmetric_lateral_yaw_roll_limits():
    sd = pf.single_dof_limits(G)
    for k in (1, 3, 5):
        assert sd.lower[k] == pytest.approx(-sd.upper[k], rel=1e-9)


def test_neutral_velocity_limits_reach_table1():
    """The leg speed is the smallest for which every Table 1 velocity is reachable at neutral."""
    v = pf.neutral_velocity_limits(G)
    assert np.all(v >= T1.velocity * (1 - 1e-9))
    assert np.min(v / T1.velocity) == pytest.approx(1.0, rel=1e-6)


# --- limit checks: each case violates exactly one limit --------------------------------------

def _kinds(report):
    return {(v.kind, v.item) for v in report.violations}


WIDE = G.replace(leg_min=0.5, leg_max=G.leg_max + 3.0, leg_speed_max=100.0)  # stroke never binds


def test_static_neutral_is_ok():
    report = pf.check_limits(np.zeros((10, 6)))
    assert report.ok and list(report.status) == ["ok"] * 10


@pytest.mark.parametrize("k, side", list(itertools.product(range(6), ("min", "max"))))
def test_position_limit_alone(k, side):
    limit = (T1.position_min if side == "min" else T1.position_max)[k]
    poses = np.tile(_axis_pose(k, 1.02 * limit), (4, 1))
    report = pf.check_limits(poses, geometry=WIDE)
    assert _kinds(report) == {("position", pf.AXES[k])}
    assert len(report.violations) == 4 and report.violations[0].limit == limit
    assert report.violations[0].value == pytest.approx(1.02 * limit)


@pytest.mark.parametrize("k", range(6))
def test_velocity_limit_alone(k):
    dt = FRAME_S
    v = 1.1 * T1.velocity[k]
    poses = np.outer(dt * np.arange(-2, 3), _axis_pose(k, v))
    report = pf.check_limits(poses, geometry=WIDE)
    assert _kinds(report) == {("velocity", pf.AXES[k])}
    assert [v_.frame for v_ in report.violations] == [1, 2, 3, 4]
    assert report.violations[0].value == pytest.approx(v)
    assert report.violations[0].limit == T1.velocity[k]


@pytest.mark.parametrize("k", range(6))
def test_acceleration_limit_alone(k):
    dt = FRAME_S
    a = -1.1 * T1.acceleration[k]
    t = dt * np.arange(-2, 3)
    poses = np.outer(0.5 * t ** 2, _axis_pose(k, a))
    report = pf.check_limits(poses, geometry=WIDE)
    assert _kinds(report) == {("acceleration", pf.AXES[k])}
    assert [v_.frame for v_ in report.violations] == [2, 3, 4]
    assert report.violations[0].value == pytest.approx(a)
    assert report.violations[0].limit == -T1.acceleration[k]


@pytest.mark.parametrize("k", range(3))
def test_jerk_limit_alone(k):
    dt = 0.005
    j = 1.1 * T1.jerk[k]
    t = dt * (np.arange(6) - 2.5)
    poses = np.outer(j * t ** 3 / 6, _axis_pose(k, 1.0))
    report = pf.check_limits(poses, dt=dt, geometry=WIDE)
    assert _kinds(report) == {("jerk", pf.AXES[k])}
    assert report.violations[0].value == pytest.approx(j, rel=1e-6)


def test_rotational_axes_have_no_jerk_limit():
    assert np.all(np.isinf(T1.jerk[3:])) and np.all(np.isfinite(T1.jerk[:3]))


def test_stroke_limit_alone():
    """Surge and heave each at 90 % of Table 1, held still: a leg leaves the stroke, no axis is
    over."""
    pose = np.array([0.9 * T1.position_max[0], 0, 0.9 * T1.position_min[2], 0, 0, 0])
    lengths = pf.leg_lengths(pose)
    assert lengths.max() > G.leg_max  # the premise of this case
    report = pf.check_limits(np.tile(pose, (3, 1)))
    over = {f"leg {i + 1}" for i in np.flatnonzero(lengths > G.leg_max)}
    assert _kinds(report) == {("stroke", leg) for leg in over}
    assert all(v.limit == G.leg_max for v in report.violations)


def test_stroke_minimum_alone():
    """Heave down and pitch down at 90 % of Table 1: a leg shorter than leg_min."""
    pose = np.array([0, 0, 0.9 * T1.position_max[2], 0, 0.9 * T1.position_min[4], 0])
    lengths = pf.leg_lengths(pose)
    assert lengths.min() < G.leg_min
    report = pf.check_limits(np.tile(pose, (3, 1)))
    assert {v.kind for v in report.violations} == {"stroke"}
    assert all(v.limit == G.leg_min and v.value < G.leg_min for v in report.violations)


def test_one_leg_over_its_maximum_alone():
    """Sway between the stroke's single-DOF limit and Table 1's: only the binding leg is over, and
    only its stroke maximum (3 frames held still, so no rate is checked against anything but 0)."""
    sd = pf.single_dof_limits(G)
    assert sd.upper[1] < T1.position_max[1]  # the premise: the stroke binds sway before Table 1
    pose = _axis_pose(1, 0.5 * (sd.upper[1] + T1.position_max[1]))
    report = pf.check_limits(np.tile(pose, (3, 1)))
    leg = f"leg {sd.upper_leg[1] + 1}"
    assert [(v.frame, v.kind, v.item, v.limit) for v in report.violations] == \
        [(f, "stroke", leg, G.leg_max) for f in range(3)]


def test_one_leg_under_its_minimum_alone():
    """A combined pose inside Table 1 with just leg 5 shorter than leg_min."""
    pose = np.array([-0.37, -0.29, 0.40, -8 * DEG, 0.0, 13.5 * DEG])
    lengths = pf.leg_lengths(pose)
    # the premise
    assert list(np.flatnonzero(lengths < G.leg_min)) == [4] and lengths.max() < G.leg_max
    report = pf.check_limits(np.tile(pose, (3, 1)))
    assert [(v.frame, v.kind, v.item, v.limit) for v in report.violations] == \
        [(f, "stroke", "leg 5", G.leg_min) for f in range(3)]
    assert report.violations[0].value == pytest.approx(lengths[4])


def test_leg_speed_limit_alone():
    """All six axes at 95 % of their Table 1 velocity, signs chosen so the legs' rates add up."""
    v = 0.95 * T1.velocity
    jac = pf.jacobian(np.zeros(6))
    best = max((np.array(s) * v for s in itertools.product((-1, 1), repeat=6)),
               key=lambda w: np.max(np.abs(jac @ w)))
    assert np.max(np.abs(jac @ best)) > 1.2 * G.leg_speed_max  # the premise of this case
    dt = FRAME_S
    poses = np.outer(dt * np.arange(-2, 3), best)
    report = pf.check_limits(poses)
    assert {v_.kind for v_ in report.violations} == {"leg speed"}
    assert all(abs(v_.limit) == G.leg_speed_max for v_ in report.violations)


def test_status_and_times_per_frame():
    poses = np.zeros((8, 6))
    poses[3:5, 2] = 1.0  # 1 m down for two frames: position, and the jumps in and out
    report = pf.check_limits(poses, t0=10.0)
    assert list(report.status) == ["ok"] * 3 + ["over"] * 5
    positions = [v for v in report.violations if v.kind == "position"]
    assert [v.time for v in positions] == pytest.approx([10.15, 10.2])
    assert {v.kind for v in report.violations} >= {"position", "velocity", "acceleration", "jerk",
                                                   "stroke"}
    assert "over a limit" in report.summary()


@pytest.mark.parametrize("dt", [0.0, -0.05, math.inf])
def test_check_limits_bad_dt(dt):
    with pytest.raises(pf.PoseShapeError, match="dt"):
        pf.check_limits(np.zeros((3, 6)), dt=dt)


@pytest.mark.parametrize("dt", ["fast", None, True])
def test_check_limits_dt_of_the_wrong_type(dt):
    """A dt that is not a number is an argument error (kss747.checks: a bool is no number)."""
    from kss747.errors import Kss747ArgumentTypeError
    with pytest.raises(Kss747ArgumentTypeError, match="dt must be a number of seconds"):
        pf.check_limits(np.zeros((3, 6)), dt=dt)


# --- geometry files ---------------------------------------------------------------------------

def test_geometry_file_round_trip(tmp_path):
    path = tmp_path / "g.json"
    pf.save_geometry(G, path)
    g2 = pf.load_geometry(path)
    np.testing.assert_array_equal(g2.base_joints, G.base_joints)
    np.testing.assert_array_equal(g2.platform_joints, G.platform_joints)
    assert (g2.neutral_height, g2.leg_min, g2.leg_max, g2.leg_speed_max) == \
        (G.neutral_height, G.leg_min, G.leg_max, G.leg_speed_max)


def _edited(**changes):
    d = G.to_dict()
    d.update(changes)
    return json.dumps(d)


BAD_GEOMETRY_FILES = [
    ("{not json", "not valid JSON"),
    ("[1, 2]", "JSON object"),
    (_edited(leg_min=None), "leg_min"),
    (json.dumps({"base_joints": []}), "missing key"),
    (_edited(base_joints=[[0, 0, 0]] * 5), "base_joints"),
    (_edited(leg_min=3.0, leg_max=2.0), "stroke"),
    (_edited(leg_max=G.neutral_lengths[0] - 0.01), "not inside the stroke"),
    (_edited(units={"length": "mm", "speed": "m/s"}), "units"),
    (_edited(platform_joints=np.zeros((6, 3)).tolist(), leg_max=5.0), "singular"),
    (_edited(base_joints=[[1, 2], [3]] * 3), "base_joints"),
    (_edited(base_joints=[[True, False, False]] * 6), "expected a number, got true"),
    (_edited(base_joints=[["1", "2", "3"]] * 6), "base_joints"),
    (_edited(neutral_height=1e308), "m is outside -1000 .. 1000 m"),
    (_edited(notes=["layout"]), "notes"),
    (_edited(name={"a": 1}), "name"),
    ("", "not valid JSON"),
]
BAD_IDS = ["json", "not-object", "null", "missing", "shape", "stroke", "neutral", "units",
           "singular", "ragged", "booleans", "strings", "overflow", "notes", "name", "empty"]


@pytest.mark.parametrize("text, message", BAD_GEOMETRY_FILES, ids=BAD_IDS)
def test_bad_geometry_files(tmp_path, text, message):
    path = tmp_path / "bad.json"
    path.write_text(text)
    with pytest.raises(pf.GeometryError, match=message):
        pf.load_geometry(path)


def test_missing_geometry_file(tmp_path):
    with pytest.raises(pf.GeometryError, match="cannot read"):
        pf.load_geometry(tmp_path / "nope.json")


# --- the command -------------------------------------------------------------------------------

def test_cli_text_prints_limits_beside_table1():
    result = CliRunner().invoke(cli, ["platform"])
    assert result.exit_code == 0, result.output
    sd = pf.single_dof_limits(G)
    row = next(line for line in result.output.splitlines() if line.strip().startswith("theta"))
    assert f"{math.degrees(sd.upper[4]):+9.3f}" in row and "+34.00" in row and "-32.00" in row
    assert "Base joints" in result.output and "Stroke:" in result.output


def test_cli_json_matches_the_library():
    result = CliRunner().invoke(cli, ["platform", "--json"])
    assert result.exit_code == 0
    d = json.loads(result.output)
    sd = pf.single_dof_limits(G)
    got = [(r["lower"]["stroke_limit"], r["upper"]["stroke_limit"]) for r in d["single_dof_limits"]]
    scale = np.where(pf.ROTATIONAL, 180 / math.pi, 1.0)
    np.testing.assert_allclose(np.array(got), np.c_[sd.lower * scale, sd.upper * scale])
    assert np.array(d["base_joints"]).shape == (6, 3) and d["stroke"]["leg_max"] == G.leg_max
    table = np.c_[T1.position_min * scale, T1.position_max * scale]
    errors = [(r["lower"]["error_percent"], r["upper"]["error_percent"])
              for r in d["single_dof_limits"]]
    np.testing.assert_allclose(errors, 100 * (np.abs(got) - np.abs(table)) / np.abs(table))
    z_up = d["single_dof_limits"][2]["lower"]
    # heave up: all legs at their longest
    assert z_up["binding_legs"] == [1, 2, 3, 4, 5, 6] and z_up["stroke_end"] == "max"


@pytest.mark.parametrize("text, message",
                         BAD_GEOMETRY_FILES + [(None, "cannot read"), (b"\xff\xfe", "cannot read")],
                         ids=BAD_IDS + ["absent", "not-utf8"])
def test_cli_bad_geometry_is_one_message(tmp_path, recwarn, text, message):
    """Every bad file: one located line per problem ('Error: FILE: ...' first, 'FILE: ...' after;
    the files here have one problem each, except 'missing', which also has an empty base_joints),
    exit 1, no traceback or warning, no plot."""
    path, plot = tmp_path / "bad.json", tmp_path / "base.png"
    if isinstance(text, str):
        path.write_text(text)
    elif text is not None:
        path.write_bytes(text)
    result = CliRunner().invoke(cli, ["platform", "--geometry", str(path), "--plot", str(plot)])
    # SystemExit: not an uncaught error
    assert result.exit_code == 1 and isinstance(result.exception, SystemExit)
    assert result.output.startswith(f"Error: {path}:") and message in result.output
    lines = result.output.strip().splitlines()
    assert all(line.startswith(f"{path}: ") for line in lines[1:])
    assert len(lines) == (2 if message == "missing key" else 1)
    assert not recwarn.list and not plot.exists()


def test_cli_plot(tmp_path):
    out = tmp_path / "base.png"
    result = CliRunner().invoke(cli, ["platform", "--plot", str(out)])
    assert result.exit_code == 0, result.output
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    bad = CliRunner().invoke(cli, ["platform", "--plot", str(tmp_path / "no" / "dir" / "x.png")])
    assert bad.exit_code == 1 and "x.png: cannot write: directory" in bad.output


def test_cli_with_a_supplied_geometry(tmp_path):
    """--geometry FILE: the command describes that base, not the packaged one."""
    mine = pf.symmetric_hexapod(1.5, 1.0, 0.2, 0.2, 1.5, 0.3, 0.0, 1.2, 2.2, 0.5, name="my base")
    path = tmp_path / "mine.json"
    pf.save_geometry(mine, path)
    d = json.loads(CliRunner().invoke(cli, ["platform", "--json", "--geometry", str(path)]).output)
    sd = pf.single_dof_limits(mine)
    assert d["name"] == "my base" and d["stroke"]["leg_max"] == 2.2
    np.testing.assert_allclose(d["base_joints"], mine.base_joints)
    assert d["single_dof_limits"][0]["upper"]["stroke_limit"] == pytest.approx(sd.upper[0])


def test_cli_axis_the_stroke_does_not_bound(tmp_path):
    """A stroke too long to bind within the search span: says so (no number, no legs), and plots."""
    path, plot = tmp_path / "wide.json", tmp_path / "wide.png"
    pf.save_geometry(WIDE.replace(leg_max=20.0), path)
    result = CliRunner().invoke(cli, ["platform", "--geometry", str(path), "--plot", str(plot)])
    assert result.exit_code == 0, result.output
    row = next(line for line in result.output.splitlines() if line.strip().startswith("x "))
    assert "<-4.00" in row and ">+4.00" in row and "none" in row and plot.exists()


def test_plot_goes_to_exactly_the_named_file_or_nowhere(tmp_path):
    """No suffix: PNG under that very name (matplotlib alone would add '.png'). An unknown format
    fails before any file exists, and an old file of that name is left as it was."""
    pf.plot_geometry(tmp_path / "base", G)
    assert (tmp_path / "base").read_bytes()[:4] == b"\x89PNG"
    (tmp_path / "old.xyz").write_text("old")
    with pytest.raises(pf.PlotError, match="xyz"):
        pf.plot_geometry(tmp_path / "old.xyz", G)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["base", "old.xyz"]
    assert (tmp_path / "old.xyz").read_text() == "old"


def test_committed_geometry_is_the_layout_its_fit_parameters_describe():
    """The joints in kss747_base.json are symmetric_hexapod(notes.parameters), as the fit wrote
    them."""
    p = G.notes["parameters"]
    rebuilt = pf.symmetric_hexapod(
        p["base_radius"], p["platform_radius"], math.radians(p["base_half_angle"]),
        math.radians(p["platform_half_angle"]), p["joint_height"], p["centroid_height"],
        p["centroid_forward"], G.leg_min, G.leg_max, G.leg_speed_max,
        base_pair_forward="forward" in G.notes["layout"])
    np.testing.assert_allclose(rebuilt.base_joints, G.base_joints, atol=1e-8)
    np.testing.assert_allclose(rebuilt.platform_joints, G.platform_joints, atol=1e-8)
    assert rebuilt.neutral_height == pytest.approx(G.neutral_height, abs=1e-8)
    assert G.leg_min == pytest.approx(G.neutral_lengths[0] - p["retract"], abs=1e-8)
    assert G.leg_max == pytest.approx(G.neutral_lengths[0] + p["extend"], abs=1e-8)


# --- the package -------------------------------------------------------------------------------

def test_platform_package_is_small_modules_and_draws_only_through_plots():
    """Module sizes, lazy matplotlib (docs/how-to-change.md#house-rules): no module of
    kss747/platform/ over ~300 lines; matplotlib is imported by kss747/plots.py alone, and only when
    a figure is drawn (so `import kss747.platform` is light)."""
    import subprocess
    import sys
    root = Path(pf.__file__).parent
    sizes = {p.name: len(p.read_text().splitlines()) for p in root.glob("*.py")}
    assert max(sizes.values()) <= 300, sizes
    package = Path(pf.__file__).parents[1]
    users = sorted(str(p.relative_to(package)) for p in package.rglob("*.py")
                   if re.search(r"^\s*(import|from) matplotlib", p.read_text(), re.M))
    assert users == ["plots.py"]
    probe = "import sys, kss747.platform; print('matplotlib' in sys.modules)"
    assert subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                          check=True).stdout.strip() == "False"


def test_platform_plot_on_stdout_keeps_the_text_off_it():
    """docs/reliability.md#outputs: `--plot -` writes the figure to standard output, alone (the
    description went there too, before the PNG bytes)."""
    result = CliRunner().invoke(cli, ["platform", "--plot", "-"])
    assert result.exit_code == 0, result.output
    assert result.stdout_bytes.startswith(b"\x89PNG")
    assert "axis  unit" in result.stderr
