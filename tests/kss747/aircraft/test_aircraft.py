"""The aircraft: JSBSim's B747 flown by the scripted pilot, sampled to the program's inputs.

Rules checked: the scenario briefs of docs/scenarios.md#flown (lift-off, Fig. 1 roll, 30 deg turn,
touchdown), the sampling rule of ``kss747.aircraft.sampling``, Appendix A / section 4 of the report
(eq. 3.1 wind-to-body transformation, eq. 4.1-4.4 force and acceleration terms), the input ranges of
docs/kss-system.md#input-ranges, and the cache contract of ``kss747.aircraft.cache``.
"""
from __future__ import annotations

import hashlib
import math
import subprocess
import sys

import numpy as np
import pytest

from kss747.aircraft import FLOWN, SECONDS, cache, flown, fly, model, turbulence
from kss747.aircraft.model import G0, KT, STEPS_PER_FRAME
from kss747.aircraft.recorder import ALPHA_GATE_FPS, FT
from kss747.aircraft.sampling import body_from_wind, history, wind_from_body
from kss747.errors import Kss747Error, OutputError
from kss747.scenarios import AIRCRAFT_KEYS, DISCRETES, INPUT_SYMBOLS, frame_times
from sigma2.errors import CacheWarning

DEG = math.pi / 180


@pytest.fixture(scope="module")
def flights():
    """Each scenario flown once (no cache): name -> (120 Hz record, 20 Hz history)."""
    out = {}
    for name, seconds in SECONDS.items():
        raw, meta = flown.fly_raw(name, seconds)
        out[name] = (raw, history(raw.frames(), meta))
    return out


def changes(flags):
    return np.flatnonzero(np.diff(flags.astype(int)))


def digest(h) -> str:
    d = hashlib.sha256(h.t.tobytes())
    for group in (h.si, h.discretes, h.aircraft):
        for k in sorted(group):
            d.update(k.encode() + np.ascontiguousarray(group[k]).tobytes())
    return d.hexdigest()


# -- the interface -----------------------------------------------------------------------------
def test_flown_scenarios_fill_the_interface(flights):
    assert set(FLOWN) == set(SECONDS) == {"takeoff", "roll", "touchdown", "turn", "turbulence"}
    for name, (raw, h) in flights.items():
        sc = FLOWN[name]
        assert sc.kind == "flown" and sc.name == name
        assert "trim" in sc.description.lower() or "rest" in sc.description.lower()
        assert np.array_equal(h.t, frame_times(SECONDS[name]))
        assert tuple(h.si) == INPUT_SYMBOLS and tuple(h.discretes) == DISCRETES
        assert set(AIRCRAFT_KEYS) <= set(h.aircraft)
        for group in (h.si, h.discretes, h.aircraft):
            assert all(v.shape == h.t.shape for v in group.values())
        assert all(np.isfinite(v).all() for v in h.si.values())
        assert not h.discretes["freeze"].any() and not h.discretes["return_to_ground"].any()
        assert not h.si["BUMPS"].any()                      # runway bumps not modelled
        assert h.meta["model"].startswith("JSBSim B747")
        assert raw.steps == (h.frames - 1) * STEPS_PER_FRAME


# -- the scenarios (docs/scenarios.md#flown) ------------------------------------------------------
def test_takeoff_lifts_off_with_one_ground_change(flights):
    raw, h = flights["takeoff"]
    a, og = h.aircraft, h.discretes["on_ground"]
    assert og[0] and not og[-1]
    (k,) = changes(og)                                      # exactly one change: lift-off
    assert a["vcas"][k] > 150 * KT                          # after rotation speed
    assert h.discretes["ground_speed_zero"][0]              # at rest with brakes on
    assert not h.discretes["ground_speed_zero"][k]
    assert 160 * KT < a["vcas"][k] < 185 * KT               # a heavy 747's lift-off speed
    assert 100.0 < a["h_agl"][-1] < 400.0                   # several hundred feet at 60 s
    assert 8 * DEG < a["theta"][-1] <= 12 * DEG             # the climb attitude
    off = np.angle(np.exp(1j * (a["psi"] - a["psi"][0])))     # psi is in [0, 2 pi)
    assert np.abs(off).max() < 0.5 * DEG                    # on the runway heading


def test_roll_reaches_a_steady_rate(flights):
    """Fig. 1: after an aileron step the roll rate becomes constant in about a second."""
    raw, h = flights["roll"]
    p, t = h.aircraft["p"], h.t
    step = t >= 2.0
    steady = p[(t >= 4.0) & (t < 6.0)]
    assert steady.min() > 4.0 * DEG                         # a real roll, right wing down
    assert np.ptp(steady) < 0.1 * steady.mean()             # steady within 10 %
    k = np.flatnonzero(step & (p > 0.9 * steady.mean()))[0]
    assert t[k] - 2.0 <= 1.5                                # 90 % of it in about a second
    assert np.abs(p[t >= 8.0]).max() < 1.0 * DEG            # aileron neutral: the roll stops
    assert h.aircraft["phi"][-1] > 10 * DEG                 # and the bank stays


def test_turn_holds_30_degrees_with_small_sideslip(flights):
    raw, h = flights["turn"]
    a, t = h.aircraft, h.t
    held = t >= 15.0
    assert np.abs(a["phi"][held] - 30 * DEG).max() <= 2 * DEG
    assert np.abs(a["beta"]).max() < 1 * DEG
    assert np.abs(a["h_agl"] - a["h_agl"][0]).max() < 10.0  # level
    assert not h.discretes["on_ground"].any()
    # level coordinated turn (eq. 4.3): the total force is the centripetal W tan(phi), level;
    # in the banked wind axes that is sin(phi) along y and -tan(phi) sin(phi) along z
    phi = a["phi"][-1]
    assert abs(h.si["MFYWB"][-1] - math.sin(phi)) < 0.02
    assert abs(h.si["MFZWB"][-1] + math.tan(phi) * math.sin(phi)) < 0.02


def test_touchdown_has_one_ground_change(flights):
    raw, h = flights["touchdown"]
    og = h.discretes["on_ground"]
    assert not og[0] and og[-1]
    (k,) = changes(og)                                      # exactly one change: touchdown
    i = (k + 1) * STEPS_PER_FRAME
    first = i - STEPS_PER_FRAME + np.flatnonzero(raw.data["wow"][i - STEPS_PER_FRAME:i + 1])[0]
    assert -1.2 < raw.data["hdot"][first] * FT < 0.0        # a flared touchdown (m/s)
    assert h.aircraft["flaps_deg"][0] == pytest.approx(15.0)
    assert h.discretes["ground_speed_zero"][-1]             # rolled out to a stop


# -- the sampling rule -------------------------------------------------------------------------
@pytest.mark.parametrize("name", list(SECONDS))
def test_20hz_inputs_are_frame_means_of_the_120hz_model(flights, name):
    raw, h = flights[name]
    d, n = raw.data, STEPS_PER_FRAME

    def rule(x):
        return np.array([x[0]] + [x[6 * k - 5:6 * k + 1].mean() for k in range(1, h.frames)])

    for sym, ch in (("VPR", "q"), ("VHR", "r"), ("VRR", "p"), ("VPRD", "qdot"),
                    ("VHRD", "rdot"), ("VRRD", "pdot")):
        np.testing.assert_allclose(h.si[sym], rule(d[ch]), rtol=1e-13, atol=1e-15)
    theta, phi = rule(d["theta"]), rule(d["phi"])
    weight_b = model.weight_direction(theta, phi)
    gravity = d["gravity"][::n] * FT / G0                   # point sample at t_k
    f = [rule(d[f"fb{a}"]) + wb * gravity for a, wb in zip("xyz", weight_b)]
    np.testing.assert_allclose(h.si["UBD"], f[0] * G0, rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(h.si["VSNRB"], np.sin(phi), rtol=1e-13, atol=1e-15)
    alpha, beta = rule(d["alpha"]), rule(d["beta"])
    np.testing.assert_allclose(h.si["VCSAB"], np.cos(alpha), rtol=1e-13)
    air = ~h.discretes["on_ground"]
    fw = wind_from_body(alpha, beta, *f)
    for sym, fwind in zip(("MFXWB", "MFYWB", "MFZWB"), fw):
        np.testing.assert_allclose(h.si[sym][air], fwind[air], rtol=1e-12, atol=1e-13)
    np.testing.assert_allclose(h.si["MFZWB"][~air], f[2][~air], rtol=1e-13, atol=1e-15)
    assert np.array_equal(h.discretes["on_ground"], d["wow"][::n] > 0.5)   # point sample at t_k
    np.testing.assert_allclose(h.aircraft["vcas"], d["vcas"][::n] * KT)


@pytest.mark.parametrize("name", list(SECONDS))
def test_jsbsim_sums_the_frames_bit_for_bit_as_numpy_averages_the_record(flights, name):
    """The fast path (the frame sums inside JSBSim, one read per channel and frame) gives the
    history of the 120 Hz record exactly: the recorder's one-step lag of the derived channels,
    the alpha gate, the force over the weight and the summation order are all right."""
    raw, h = flights[name]
    fast = flown.fly_fresh(name, SECONDS[name])
    for group in ("si", "discretes", "aircraft"):
        a, b = getattr(fast, group), getattr(h, group)
        assert a.keys() == b.keys()
        for k in a:
            assert np.array_equal(a[k], b[k]), (group, k)
    assert fast.meta == h.meta


def test_frame_mean_spreads_the_touchdown_spike(flights):
    """A point sample would put the gear's single-step spike into a frame at full height."""
    raw, h = flights["touchdown"]
    fz = -raw.data["fbz"]
    i = int(np.argmax(fz))
    k = (i + STEPS_PER_FRAME - 1) // STEPS_PER_FRAME        # the frame holding that step
    assert -h.aircraft["fbz"][k] < fz[i]
    assert -h.aircraft["fbz"][k] == pytest.approx(fz[6 * k - 5:6 * k + 1].mean(), rel=1e-13)


# -- Appendix A consistency --------------------------------------------------------------------
def test_wind_to_body_is_eq_3_1_and_its_inverse():
    rng = np.random.default_rng(7)
    a, b, x, y, z = rng.uniform(-0.5, 0.5, (5, 200))
    back = body_from_wind(a, b, *wind_from_body(a, b, x, y, z))
    np.testing.assert_allclose(back, (x, y, z), atol=1e-15)
    # eq. 3.1 at alpha = beta = 0 is the identity; F_yb = sin(beta) F_xw + cos(beta) F_yw
    fb = body_from_wind(0.1, 0.2, 1.0, 0.0, 0.0)
    assert fb == pytest.approx((math.cos(0.1) * math.cos(0.2), math.sin(0.2),
                                math.sin(0.1) * math.cos(0.2)))


@pytest.mark.parametrize("name", list(SECONDS))
def test_body_inputs_are_the_programs_transform_of_the_wind_inputs(flights, name):
    """Part 1 lines 64-136: in the air UBD, VBDM, WBD = eq. 3.1 of UWD, VWD, WWD."""
    raw, h = flights[name]
    air = ~h.discretes["on_ground"]
    a, b = np.arctan2(h.si["VSNAB"], h.si["VCSAB"]), np.arctan2(h.si["VSNB"], h.si["VCSB"])
    fb = body_from_wind(a, b, h.si["UWD"], h.si["VWD"], h.si["WWD"])
    for sym, f in zip(("UBD", "VBDM", "WBD"), fb):
        np.testing.assert_allclose(h.si[sym][air], f[air], atol=1e-12)
    for body, wind in (("UBD", "UWD"), ("VBDM", "VWD"), ("WBD", "WWD")):   # LOOP 2 copies
        assert np.array_equal(h.si[body][~air], h.si[wind][~air])


@pytest.mark.parametrize("name", list(SECONDS))
def test_total_force_over_mass_is_the_cg_acceleration(flights, name):
    """Eq. 4.1/4.3: the total force (weight included) F_b g/W = (u' + qw - rv, v' + ru - pw,
    w' - qu + pv), 20 Hz frames (the report drops +qw; the force does not).

    Tolerance 0.06 m/s^2: JSBSim integrates relative to the rotating Earth, so its u', v', w'
    also hold the centripetal acceleration of the Earth's rotation (0.034 m/s^2 at the
    equator, where the scenarios fly) and the Coriolis term (2 Omega V <= 0.02 m/s^2)."""
    raw, h = flights[name]
    a, si = h.aircraft, h.si
    lhs = (si["UBD"], si["VBDM"], si["WBD"])
    rhs = (a["udot"] + a["q"] * a["w"] - a["r"] * a["v"],
           a["vdot"] + a["r"] * a["u"] - a["p"] * a["w"],
           a["wdot"] - a["q"] * a["u"] + a["p"] * a["v"])
    for left, right in zip(lhs, rhs):
        assert np.abs(left - right).max() < 0.06


@pytest.mark.parametrize("name", list(SECONDS))
def test_cos_and_sin_are_of_one_angle(flights, name):
    raw, h = flights[name]
    si = h.si
    for c, s in (("VCSAB", "VSNAB"), ("VCSB", "VSNB"), ("VCSPB", "VSNPB")):
        assert np.abs(si[c] ** 2 + si[s] ** 2 - 1).max() < 1e-15
    np.testing.assert_allclose(si["VSNPB"], np.sin(h.aircraft["theta"]), atol=1e-15)


def test_alpha_and_beta_are_gated_at_standstill(flights):
    raw, h = flights["takeoff"]
    slow = raw.data["vg"] < ALPHA_GATE_FPS
    assert slow[0] and not raw.data["alpha"][slow].any() and not raw.data["beta"][slow].any()


@pytest.mark.parametrize("name", list(SECONDS))
def test_inputs_stay_inside_the_words_and_the_rescale_limits(flights, name):
    """docs/kss-system.md#input-ranges: word ranges (Appendix A scales) and the wind-to-body rescale
    limits |F_x/W| < 1.02 g, |F_y/W| < 0.815 g, |F_z/W| < 4.08 g (Part 1 lines 41-47)."""
    raw, h = flights[name]
    limits = {"MFXWB": 1.02, "MFYWB": 0.815, "MFZWB": 4.08, "UWD": 10, "VWD": 8, "WWD": 40,
              "UBD": 10, "VBDM": 8, "WBD": 40, "VPR": 1, "VHR": 1, "VRR": 2, "VPRD": 2,
              "VHRD": 2, "VRRD": 4}
    for sym, limit in limits.items():
        assert np.abs(h.si[sym]).max() < limit, sym


# -- determinism and the cache -----------------------------------------------------------------
@pytest.mark.slow
def test_two_flights_are_identical_also_in_a_fresh_process(flight_cache):
    h1 = fly("turbulence", 10.0, use_cache=False)
    h2 = fly("turbulence", 10.0, use_cache=False)
    assert digest(h1) == digest(h2)
    # a fresh interpreter flies it into the (empty) cache; this process reads that file back
    code = "from kss747.aircraft import fly; fly('turbulence', 10.0)"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0 and done.stdout == ""       # and no JSBSim banner in it
    h3 = cache.load(h1.meta["cache_key"], h1.frames)
    assert h3 is not None and digest(h3) == digest(h1)


def test_no_banner_reaches_our_output(capfd):
    fly("roll", 1.0, use_cache=False)
    out, err = capfd.readouterr()
    assert out == "" and err == ""


def test_cache_returns_the_identical_history(flight_cache, monkeypatch):
    h1 = fly("roll", 5.0)
    assert [f.name for f in flight_cache.iterdir()] == [f"flown-{h1.meta['cache_key']}.npz"]
    monkeypatch.setattr(flown, "Session", None)              # a cache hit must not fly
    h2 = fly("roll", 5.0)
    assert digest(h1) == digest(h2) and h2.meta == h1.meta
    assert h2.aircraft.keys() == h1.aircraft.keys()


def test_cache_is_keyed_by_every_parameter(flight_cache, monkeypatch):
    p = {"severity": 3, "seed": 1, "model": "milspec"}
    k = cache.cache_key("turbulence", 100, p)
    assert k != cache.cache_key("turbulence", 100, {**p, "seed": 2})
    assert k != cache.cache_key("turbulence", 100, {**p, "severity": 4})
    assert k != cache.cache_key("turbulence", 100, {**p, "model": "tustin"})
    assert k != cache.cache_key("turbulence", 101, p)
    assert k != cache.cache_key("roll", 100, p)
    monkeypatch.setattr(cache, "JSBSIM_VERSION", "1.3.99")
    assert k != cache.cache_key("turbulence", 100, p)
    monkeypatch.undo()
    monkeypatch.setattr(cache, "CODE_VERSION", cache.CODE_VERSION + 1)
    assert k != cache.cache_key("turbulence", 100, p)
    monkeypatch.undo()
    monkeypatch.setenv("KSS747_CACHE", str(flight_cache))
    a = fly("turbulence", 5.0, seed=1)
    b = fly("turbulence", 5.0, seed=2)
    assert digest(a) != digest(b) and len(list(flight_cache.glob("flown-*.npz"))) == 2
    assert digest(fly("turbulence", 5)) == digest(a)        # defaults and 5 == 5.0 s: one key
    assert len(list(flight_cache.glob("*.npz"))) == 2


@pytest.mark.parametrize("damage", ["truncate", "garbage", "flip", "other_key"])
def test_a_damaged_cache_file_is_refused_and_flown_again(flight_cache, damage):
    h1 = fly("roll", 5.0)
    key = h1.meta["cache_key"]
    path = cache.path_for(key)
    data = path.read_bytes()
    if damage == "truncate":
        path.write_bytes(data[: len(data) // 2])
    elif damage == "garbage":
        path.write_bytes(data[:200] + bytes(len(data) - 200))
    elif damage == "flip":                                  # one bit inside an array: bad CRC
        i = data.index(b"VRRD.planes.npy") + 200
        path.write_bytes(data[:i] + bytes([data[i] ^ 1]) + data[i + 1:])
    else:                                                   # a whole file of another flight
        fly("roll", 4.0)
        cache.path_for(cache.cache_key("roll", 80, {})).replace(path)
    with pytest.warns(CacheWarning, match="cache entry refused: .*; flown again"):
        assert cache.load(key, h1.frames) is None
    with pytest.warns(CacheWarning, match="; flown again"):
        h2 = fly("roll", 5.0)                               # flown again, file rewritten
    assert digest(h2) == digest(h1) and cache.load(key, h1.frames) is not None


def test_bad_scenario_parameters_are_refused():
    for kw in ({"severity": 0}, {"severity": 8}, {"seed": -1}, {"model": "dryden"},
               {"severity": 2.5}):
        with pytest.raises(Kss747Error):
            turbulence(**kw)
    with pytest.raises(Kss747Error):
        fly("barrel-roll", 1.0, use_cache=False)
    with pytest.raises(Kss747Error):
        fly("roll", 1.0, use_cache=False, flaps=1)
    for seconds in (0.0, -1.0, 0.01, float("nan"), float("inf"), "5"):
        with pytest.raises(Kss747Error):
            fly("roll", seconds, use_cache=False)


def test_an_unwritable_cache_is_a_clear_error(tmp_path, monkeypatch):
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    monkeypatch.setenv("KSS747_CACHE", str(blocker / "cache"))
    with pytest.raises(OutputError, match="flight cache: .*cannot create.*KSS747_CACHE"):
        fly("roll", 1.0)


def test_readme_ranges_table_is_what_the_flights_give(flights):
    """docs/scenarios.md "The aircraft": the ranges table (3 significant digits)."""
    text = (__import__("pathlib").Path(__file__).parents[3] / "docs" / "scenarios.md").read_text()
    rows = text.split("| input | word | limit |", 1)[1].split("\n\n", 1)[0].splitlines()[2:]
    order = ["takeoff", "roll", "turn", "touchdown", "turbulence"]
    seen = set()
    for row in rows:
        cells = [c.strip() for c in row.strip("|").split("|")]
        sym = cells[0].split()[0]
        for name, printed in zip(order, cells[3:]):
            measured = np.abs(flights[name][1].si[sym]).max()
            assert float(printed) == pytest.approx(measured, rel=0.005), (sym, name)
        seen.add(sym)
    assert seen == set(INPUT_SYMBOLS) - {"VCSAB", "VCSB", "VCSPB", "BUMPS"}
