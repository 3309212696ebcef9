"""Flights a 1975 Boeing 747 would fly (docs/scenarios.md#the-aircraft-kss747aircraft: loading,
pilots, station cues, the variant).

Rules checked: each scenario's cited gross weight, c.g. and inertia (``loading``) are what
JSBSim flies; the takeoff ground roll stays at or below 0.30 g; in moderate turbulence the
thrust is set (throttle std < 0.05) and UBD RMS is at most 0.4 m/s^2; the station cues are the
rigid-body transform (known answers: pure pitch acceleration, pure yaw rate) and differ from
JSBSim's eyepoint; the shipped variant files are what ``variant`` writes; a long flight reports
its progress. Flights here use a temporary cache (``KSS747_CACHE``) or none.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from kss747.aircraft import (
    SECONDS,
    flown,
    loading,
    model,
    pilots,
    plans,
    progress,
    station,
    variant,
)
from kss747.aircraft.model import G0
from kss747.aircraft.pilots import LOOPS
from kss747.kinematics import CENTROID_X

pytestmark = pytest.mark.usefixtures("flight_cache")     # every flight flown afresh


@pytest.fixture(scope="module")
def flights():
    return {name: flown.fly_fresh(name, seconds) for name, seconds in SECONDS.items()}


# -- loading -----------------------------------------------------------------------------------
@pytest.mark.parametrize("name, load", [("takeoff", loading.TAKEOFF), ("roll", loading.CRUISE),
                                        ("turn", loading.CRUISE), ("turbulence", loading.CRUISE),
                                        ("touchdown", loading.LANDING)])
def test_each_scenario_flies_its_cited_loading(flights, name, load):
    h = flights[name]
    meta = h.meta["loading"]
    assert meta["gross_weight_lb"] == pytest.approx(load.gross_lb, abs=50)  # a second of fuel
    assert h.aircraft["weight_lb"][0] == pytest.approx(load.gross_lb, abs=50)
    assert meta["cg_in"][0] == pytest.approx(loading.CG_IN[0], abs=1.0)
    assert meta["cg_in"][1] == pytest.approx(0.0, abs=1e-6)
    inertia = meta["inertia_slug_ft2"]
    scale = meta["gross_weight_lb"] / loading.HJ_WEIGHT_LB  # Heffley & Jewell's roll radius
    assert inertia["ixx"] == pytest.approx(loading.HJ_INERTIA["ixx"] * scale, rel=0.003)
    assert inertia["iyy"] == pytest.approx(loading.HJ_INERTIA["iyy"], rel=0.003)
    for axis in ("ixx", "iyy", "izz", "ixz"):
        assert inertia[axis] == pytest.approx(loading.inertia(meta["gross_weight_lb"])[axis],
                                              rel=0.003)
    assert load.why and load.why in FLOWN_DESCRIPTIONS()[name]


def FLOWN_DESCRIPTIONS():
    from kss747.aircraft import FLOWN
    return {name: sc.description for name, sc in FLOWN.items()}


def test_the_heaviest_747_stays_inside_the_weights_cited():
    assert 700_000 <= loading.TAKEOFF.gross_lb <= 800_000
    assert loading.LANDING.gross_lb <= 564_000
    with pytest.raises(ValueError, match="below the model"):
        loading.Loading(500_000.0, "too light").ballast()


def test_takeoff_ground_roll_is_at_most_0_30_g(flights):
    h = flights["takeoff"]
    ground = h.discretes["on_ground"]
    assert h.si["MFXWB"][ground].max() <= 0.30
    assert h.si["MFXWB"][ground].max() > 0.2                # full thrust of a heavy 747


# -- pilots ------------------------------------------------------------------------------------
def test_turbulence_rides_with_thrust_set_and_mild_surge(flights):
    h = flights["turbulence"]
    assert h.aircraft["throttle"].std() < 0.05
    assert np.sqrt(np.mean(h.si["UBD"] ** 2)) <= 0.4
    assert "speed" not in h.meta["pilot"]["loops"]
    assert np.abs(h.aircraft["phi"]).max() < 10 * math.pi / 180     # wings held level


def test_every_loop_and_gain_is_documented():
    from kss747.aircraft import pilots
    for loop in LOOPS[:-1]:
        assert f"``{loop}``" in pilots.__doc__
    xml = (variant.DATA / variant.NAME / "Systems" / "kss747-pilots.xml").read_text()
    for loop in LOOPS:
        assert f'execute="kss/use/{loop}"' in xml


# -- the station cues --------------------------------------------------------------------------
def test_station_cue_of_a_pure_pitch_acceleration():
    """q' = 0.5 rad/s^2 alone: the station R_x ahead accelerates down by q' R_x, so the
    specific force along z is -q' R_x; nothing else changes."""
    f = station.specific_force((0.0, 0.0, -G0), (0.0, 0.0, 0.0), (0.0, 0.5, 0.0))
    assert f == pytest.approx((0.0, 0.0, -G0 - 0.5 * CENTROID_X))


def test_station_cue_of_a_pure_yaw_rate():
    """r = 0.2 rad/s alone: the centripetal acceleration r^2 R_x points back to the c.g."""
    f = station.specific_force((1.0, 0.0, 0.0), (0.0, 0.0, 0.2), (0.0, 0.0, 0.0))
    assert f == pytest.approx((1.0 - 0.04 * CENTROID_X, 0.0, 0.0))
    f = station.specific_force((0.0, 0.0, 0.0), (0.1, 0.0, 0.2), (0.0, 0.0, 0.3))
    assert f == pytest.approx((-0.04 * CENTROID_X, 0.3 * CENTROID_X, 0.02 * CENTROID_X))


@pytest.mark.parametrize("name", list(SECONDS))
def test_flown_station_cues_are_the_transform_of_the_cg_terms(flights, name):
    h = flights[name]
    a = h.aircraft
    f_cg = [a[f"fb{x}"] * G0 for x in "xyz"]
    expect = station.specific_force(f_cg, (a["p"], a["q"], a["r"]),
                                    (a["pdot"], a["qdot"], a["rdot"]))
    for axis, e in zip("xyz", expect):
        assert np.array_equal(a[f"f{axis}_station"], e)
    # the program's own c.g. terms agree: UBD = F_x/m (weight included) = f_x + W_x/m
    gravity_x = -np.sin(a["theta"]) * a["gravity"]
    np.testing.assert_allclose(h.si["UBD"], f_cg[0] + gravity_x, atol=1e-12)


def test_station_and_eyepoint_are_different_points(flights):
    a = flights["touchdown"].aircraft
    assert np.abs(a["fz_station"] - a["fz_pilot"]).max() > 0.5     # derotation: q' R_x
    a = flights["roll"].aircraft
    assert np.abs(a["fy_station"] - a["fy_pilot"]).max() > 0.05    # 4 m above the c.g.: p' h


# -- the variant and the progress --------------------------------------------------------------
def test_the_shipped_variant_is_what_the_generator_writes():
    for path, text in variant.texts().items():
        assert path.read_text() == text, path
    xml = (variant.DATA / variant.NAME / f"{variant.NAME}.xml").read_text()
    assert "GPL (General Public License)" in xml and "Boeing 747" in xml     # header kept


def test_a_long_flight_reports_its_progress(monkeypatch):
    monkeypatch.setattr(progress, "SHOW_PROGRESS_FRAMES", 50)
    monkeypatch.setattr(model, "PROGRESS_FRAMES", 40)
    seen = []
    with progress.reporting(lambda done, total: seen.append((done, total))):
        flown.flown_history("roll", 5.0)                                      # 100 frames, 99 flown
        flown.flown_history("roll", 5.0)                                      # cached: no report
        flown.flown_history("roll", 2.0)                                      # short: no report
    assert seen == [(40, 99), (80, 99), (99, 99)]
    flown.flown_history("roll", 4.0)                                          # outside: no report
    assert len(seen) == 3


def test_the_cli_shows_the_aircraft_bar_for_a_long_fresh_flight(monkeypatch):
    from click.testing import CliRunner

    from kss747.cli import cli
    monkeypatch.setattr(progress, "SHOW_PROGRESS_FRAMES", 50)
    result = CliRunner().invoke(cli, ["fly", "--scenario", "roll", "--seconds", "5"])
    assert result.exit_code == 0 and "aircraft" in result.stderr
    again = CliRunner().invoke(cli, ["fly", "--scenario", "roll", "--seconds", "5"])
    assert again.exit_code == 0 and "aircraft" not in again.stderr      # from the cache


# -- the speed-ups leave every flight bit for bit as it was ------------------------------------
def same(a, b) -> bool:
    return all(a_group.keys() == b_group.keys()
               and all(np.array_equal(a_group[k], b_group[k]) for k in a_group)
               for a_group, b_group in ((a.si, b.si), (a.aircraft, b.aircraft),
                                        (a.discretes, b.discretes)))


def test_each_scenario_computes_the_senses_its_channels_read():
    expected = {"takeoff": {"t", "h", "v"}, "roll": {"t"}, "turn": set(pilots.SENSES),
                "touchdown": set(pilots.SENSES), "turbulence": {"h", "hdot"}}
    for name, senses in expected.items():
        plan = plans.plan_of(name, {})
        switches = {f"kss/use/{loop}" for loop in plan.loops}
        switches |= {f"kss/scn/{plan.script}"} if plan.script else set()
        assert pilots.senses(switches) == senses, name


@pytest.mark.parametrize("name", list(SECONDS))
def test_a_sense_left_off_is_one_no_channel_reads(flights, monkeypatch, name):
    """Every sense on gives the same flight: ``pilots.senses`` misses none a channel reads."""
    monkeypatch.setattr(pilots, "senses", lambda switches: set(pilots.SENSES))
    assert same(flown.fly_fresh(name, SECONDS[name]), flights[name])


def test_the_hoisted_aerodynamics_fly_as_the_files_own(tmp_path, monkeypatch):
    """q S and q S b formed once per step give the coefficients of the file's own products
    bit for bit: the variant written without ``_hoist`` flies the same roll."""
    hoisted = flown.fly_fresh("roll", 10.0)
    monkeypatch.setattr(variant, "_hoist", lambda text: text)
    for path, text in variant.texts().items():
        where = tmp_path / path.relative_to(variant.DATA)
        where.parent.mkdir(parents=True, exist_ok=True)
        where.write_text(text)
    (tmp_path / variant.NAME / "Systems" / "kss747-pilots.xml").write_text(pilots.XML.read_text())
    monkeypatch.setattr(variant, "DATA", tmp_path)
    assert "kss/aero/qS" not in (tmp_path / variant.NAME / f"{variant.NAME}.xml").read_text()
    assert same(flown.fly_fresh("roll", 10.0), hoisted)
