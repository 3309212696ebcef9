"""The main job flown: MAINMN1 + MAINMN2 on the emulated Sigma 2, fed by the kinematic
scenarios, checked against what the 1975 report says the motion cues do
(docs/kss-system.md#findings)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from kss747 import catalog, harness
from kss747 import kinematic_scenarios as KS
from kss747 import scenario_files as SF
from kss747 import variables as V
from kss747.frame import FRAME_S
from kss747.variables import G
from sigma2 import Machine

LONG = 10_000 * FRAME_S          # 10^4 frames
REFERENCE_FRAMES = 100           # the reference interpreter's share of the CI time


@pytest.fixture(scope="module")
def flights():
    """Each kinematic scenario flown once for 60 s (fast path), shared by the cue tests."""
    return {name: harness.fly(name, 60.0) for name in KS.KINEMATIC}


@pytest.fixture(scope="module")
def surge_long():
    return harness.fly("surge-step", LONG)


def frame(t: float) -> int:
    return int(round(t / FRAME_S))


# ---------------------------------------------------------------- both interpreters, 10^4 frames

@pytest.mark.parametrize("name", catalog.scenario_names())
def test_every_scenario_flies_1e4_frames_and_both_interpreters_agree(name):
    """docs/harness.md#fly: every named scenario runs 10^4 frames through the frame runner; the
    reference interpreter (on the first REFERENCE_FRAMES frames, for CI time) leaves memory,
    recordings and counters identical to the fast path's."""
    long = harness.fly(name, LONG)
    assert long.frames == 10_000
    assert np.all(long.frame_us() > 0)
    seconds = REFERENCE_FRAMES * FRAME_S
    fast, ref = harness.fly(name, seconds), harness.fly(name, seconds, fast=False)
    np.testing.assert_array_equal(fast.memory, ref.memory)
    np.testing.assert_array_equal(fast.counts, ref.counts)
    for symbol in V.RECORDED:
        np.testing.assert_array_equal(fast.words[symbol], ref.words[symbol], err_msg=symbol)
        np.testing.assert_array_equal(fast.words[symbol], long.words[symbol][:REFERENCE_FRAMES])


# ---------------------------------------------------------------- the open frame protocol

def test_input_words_replayed_on_a_bare_machine_give_the_same_flight():
    """The harness API is the whole protocol: load build_image().memory, before each frame
    write input_words, P = FRAME_START, run to FRAME_END; registers carry over. Replaying it
    with plain Machine.run reproduces the recorded words of fly()."""
    addresses, words = harness.input_words("liftoff", 2.0)
    assert words.shape == (40, len(V.INPUTS)) and words.dtype == np.uint16
    image = harness.build_image()
    np.testing.assert_array_equal(addresses, [image.symbols[s] for s in V.INPUTS])
    m = Machine()
    m.mem[:] = image.memory
    flight = harness.fly("liftoff", 2.0)
    for k in range(40):
        m.mem[addresses] = words[k]
        m.p = harness.FRAME_START
        m.run(until=harness.FRAME_END, max_instructions=harness.BUDGET_PER_FRAME)
        for symbol in ("MXC", "MZC", "MPITCHC", "STOPFLAG", "BPITCHM", "MZ"):
            assert m.mem[image.symbols[symbol]] == flight.words[symbol][k], (symbol, k)


def test_program_forms_the_body_accelerations_of_the_motion(flights):
    """Appendix A section 3 / Part 1 lines 41-136: from F/W (wind axes in the air, body axes on
    the ground) the program's UBD, VBDM, WBD are the kinematic u'-rv, v'+ru-pw, w'-qu+pv of the
    scenario, within one step of the F/W input word (g * its LSB) plus three MUL floors of the
    result, and zero on the ground at zero ground speed."""
    for name in ("aileron-step", "liftoff", "touchdown-step", "heave-step"):
        f = flights[name]
        moving = ~f.discretes["ground_speed_zero"]
        for force, symbol in (("MFXWB", "UBD"), ("MFYWB", "VBDM"), ("MFZWB", "WBD")):
            bound = G * V.variable(force).lsb + 3 * V.variable(symbol).lsb
            err = np.abs(f.si[symbol] - f.inputs_si[symbol])[moving]
            assert err.max() <= bound, (name, symbol, err.max(), bound)
    rest = flights["return-to-ground"]
    still = rest.discretes["ground_speed_zero"]
    for symbol in ("UBD", "VBDM", "WBD"):
        assert not rest.words[symbol][still].any()


# ---------------------------------------------------------------- the cues of the report

def test_sustained_longitudinal_force_tilts_pitch_then_washes_out(surge_long):
    """Sections 6.1 / 9.1 / 11, Appendix A: a sustained u' = 2 m/s^2 tilts the cab nose up
    toward u'/g (the low-pass tilt theta_lp) with a tilt rate below the 3 deg/s threshold, and
    the rotational washout (KP24 = 1/200) then returns it with the 200 s time constant. The
    washout term is the whole word MPITCHMD = MPITCHSD - KP24 * MPITCHSM (Part 2 lines 222-226),
    short of the exact product by less than one LSB: over a window where MPITCHSM >= M LSB the
    fitted time constant lies between 200 s and 200 / (1 - 1 / (M / 200)) s."""
    f = surge_long
    tilt = f.si["MPITCHC"]
    target = SURGE_TILT = KS.SURGE["acceleration"] / G
    peak = int(np.argmax(tilt))
    assert 0.9 * target < tilt[peak] < 1.05 * target
    assert f.t[peak] < 20.0
    assert np.max(np.abs(f.si["MPITCHMD"])) < math.radians(3.0)
    window = (f.t >= 20.0) & (f.t <= 100.0)
    slope = np.polyfit(f.t[window], np.log(f.si["MPITCHSM"][window]), 1)[0]
    lowest = int(f.words["MPITCHSM"][window].min())
    assert 198.0 < -1 / slope < 200.0 / (1 - 200.0 / lowest)
    assert f.si["BPITCHM"][-1] == pytest.approx(SURGE_TILT, rel=0.02)   # the tilt is still asked


@pytest.mark.parametrize("name, symbol, left", [
    ("surge-step", "MXC", 0.02), ("heave-step", "MZC", 0.02), ("touchdown-step", "MZC", 0.02),
    ("aileron-step", "MYC", 0.05)])
def test_position_commands_wash_out_to_zero(flights, name, symbol, left):
    """Section 8, Appendix A: the translational washout (tau 2 s, zeta 0.7) brings each position
    command back toward neutral once the onset has been given (below ``left`` of its peak in
    the last 5 s of 60). A constant inertial acceleration a leaves x = a / omega^2 (KX19 ..):
    in the turn of aileron-step the simulator bank (200 s washout) still leaves ~2 cm of MYC."""
    x = flights[name].si[symbol]
    assert np.max(np.abs(x)) > 0.1
    assert np.max(np.abs(x[flights[name].t >= 55.0])) < left * np.max(np.abs(x))


def test_aileron_step_roll_acceleration_follows_the_onset_at_half_scale(flights):
    """Fig. 1 / section 9.2: the simulator's roll acceleration follows the aircraft's onset
    while its bank angle returns toward neutral and the aircraft's keeps growing. As programmed
    (docs/kss-system.md#half-scale-roll) SROLLDD = BROLLDD + MROLLDD adds the scale-4 high-pass word
    into a scale-2 sum: at the onset the cue is half the aircraft's p' (the as-written model would
    give 1)."""
    f = flights["aileron-step"]
    onset = frame(KS.AILERON["start"])
    pdot = f.history.aircraft["pdot"]
    ratio = f.si["SROLLDD"][onset] / pdot[onset]
    assert ratio == pytest.approx(0.5, abs=2 * V.variable("SROLLDD").lsb / pdot[onset])
    following = slice(onset, onset + 5)          # the onset's first quarter second
    ratios = f.si["SROLLDD"][following] / pdot[following]
    assert np.all((ratios > 0.44) & (ratios < 0.51))
    bank = f.si["MROLLC"]
    peak = int(np.argmax(bank))
    assert f.t[peak] < 10.0 and bank[peak] > math.radians(3.0)
    assert abs(bank[-1]) < 0.2 * bank[peak]
    assert f.history.aircraft["phi"][-1] > 3 * bank[peak]


def test_freeze_holds_every_output_and_state(flights):
    """Part 1 lines 27-30, Part 2 lines 25-30: with ACTFLG04 & 0880 both programs exit at once,
    so every word they own holds its value through the freeze, however the inputs move."""
    f = flights["freeze"]
    frozen = np.flatnonzero(f.discretes["freeze"])
    first = frozen[0]
    assert np.any(np.diff(f.inputs_si["VRRD"][frozen]) != 0)
    for symbol in V.RECORDED:
        w = f.words[symbol]
        assert np.all(w[frozen] == w[first - 1]), symbol
    moving = [s for s in V.COMMANDS if f.words[s][frozen[-1] + 2] != f.words[s][first - 1]]
    assert moving, "the commands move again after the freeze"


def test_return_to_ground_zeroes_the_euler_angles(flights):
    """Part 2 lines 142-157 / Appendix A: the return-to-ground button clears the Euler rates,
    their washout and the Euler angles (M/S and L/S parts) of pitch, roll and yaw."""
    f = flights["return-to-ground"]
    pressed = np.flatnonzero(f.discretes["return_to_ground"])
    cleared = [f"M{a}{p}" for a in ("PITCH", "ROLL", "YAW") for p in ("SM", "SL", "SD", "MD")]
    assert any(f.words[s][pressed[0] - 1] for s in cleared)
    for symbol in cleared:
        assert not f.words[symbol][pressed].any(), symbol


@pytest.mark.parametrize("name, start", [("surge-step", 0.0), ("liftoff", 0.0),
                                         ("liftoff", KS.LIFTOFF["liftoff"]),
                                         ("touchdown-step", KS.TOUCHDOWN["touchdown"])])
def test_ground_transition_holds_21_frames(flights, name, start):
    """Part 1 lines 139-155 and the Appendix A remark: a change of VBOG (and start-up on the
    ground, LTCNDT starting at 0) sets STOPFLAG for the detecting frame plus 20 timer counts;
    meanwhile the longitudinal chain (BXDD .. BPITCHM) is held."""
    f = flights[name]
    k0 = frame(start)
    stop = f.words["STOPFLAG"]
    assert np.all(stop[k0:k0 + 21] == 0xFFFF)
    assert stop[k0 + 21] == 0 and (k0 == 0 or stop[k0 - 1] == 0)
    assert V.signed_words(f.words["TIMER"][k0:k0 + 21]).tolist() == list(range(-20, 1))
    for symbol in ("BXDM", "BXM", "BPITCHDM", "BPITCHM"):
        held = f.words[symbol][k0:k0 + 21]
        assert np.all(held == held[0]), symbol


def test_start_in_the_air_has_no_hold(flights):
    assert not flights["aileron-step"].words["STOPFLAG"].any()


# ---------------------------------------------------------------- inputs out of range

def _file_with_force(tmp_path, value):
    h = KS.aileron_step(1.0)
    si = dict(h.si)
    si["MFXWB"] = si["MFXWB"].copy()
    si["MFXWB"][5] = value
    path = tmp_path / "over.npz"
    np.savez(path, **{k: si[k] for k in SF.REQUIRED_COLUMNS})
    return str(path)


def test_input_beyond_the_rescale_range_is_refused(tmp_path):
    """Input ranges (docs/kss-system.md#input-ranges): MUL KSCALE,1 / SALD 3 (Part 1 lines 42-44)
    wraps beyond |F_x/W| ~ 1.02 g although the MFXWB word holds 1.748 g: fly refuses such an input,
    naming it."""
    limit = V.program_limits(harness.build_image().memory, harness.build_image().symbols)
    assert limit["MFXWB"][1] == pytest.approx(1.748 / (4 * 0.428697), abs=1e-4)
    assert limit["MFYWB"][1] == pytest.approx(0.815, abs=1e-3)
    assert limit["MFZWB"][1] == pytest.approx(4.077, abs=1e-3)
    with pytest.raises(V.InputRangeError) as err:
        harness.fly(_file_with_force(tmp_path, 1.1), 1.0)
    assert (err.value.symbol, err.value.frame) == ("MFXWB", 5)


def test_saturated_input_is_clipped_and_recorded(tmp_path):
    f = harness.fly(_file_with_force(tmp_path, 1.1), 1.0, saturate=True)
    assert f.saturated_frames()["MFXWB"].tolist() == [5]
    clipped = V.to_si("MFXWB", f.input_words[1][5, list(V.INPUTS).index("MFXWB")])
    assert clipped <= 1.0194 and f.si["UWD"][5] > 9.9    # at the top of UWD, not wrapped


def test_chunked_flight_with_progress_is_the_same_flight(monkeypatch):
    """The progress bar's chunks (CHUNK_FRAMES frames per frame-runner call) carry the machine
    over unchanged: the same words and counters as one call."""
    whole = harness.fly("touchdown-step", 5.0)
    monkeypatch.setattr(harness, "CHUNK_FRAMES", 30)
    seen = []
    chunked = harness.fly("touchdown-step", 5.0, progress=seen.append)
    assert seen == [30, 60, 90, 100]
    np.testing.assert_array_equal(chunked.counts, whole.counts)
    np.testing.assert_array_equal(chunked.memory, whole.memory)
    for symbol in V.RECORDED:
        np.testing.assert_array_equal(chunked.words[symbol], whole.words[symbol])


def test_a_frame_over_its_budget_is_named_by_its_flight_frame(monkeypatch):
    """Off ground MAINMN1 runs the wind-to-body transformation (Part 1 lines 64-136) instead of
    LOOP2, and after the 21-frame hold the longitudinal chain as well: a budget just above every
    earlier frame stops `liftoff` at its first airborne frame after the hold, named as a frame
    of the whole flight although it falls in the second frame-runner chunk."""
    from sigma2.frames import FrameBudgetExceeded
    from sigma2.state import Counter
    f = harness.fly("liftoff", 10.0)
    per_frame = f.counts[:, :, Counter.INSTRUCTIONS].sum(axis=1)
    first = frame(KS.LIFTOFF["liftoff"]) + 21
    budget = int(per_frame[:first].max())
    assert per_frame[first] > budget
    monkeypatch.setattr(harness, "CHUNK_FRAMES", 100)
    monkeypatch.setattr(harness, "BUDGET_PER_FRAME", budget)
    with pytest.raises(FrameBudgetExceeded, match=f"frame {first} "):
        harness.fly("liftoff", 10.0, progress=lambda done: None)


def test_counters_account_every_instruction_to_a_program(flights):
    """The frame runner's per-range counters (ranges = the image's sections): each frame's time
    is the timing model (docs/isa.md#timing) of its counts, and nothing runs outside MAINMN1,
    MAINMN2, LOOKY, EXEC, MOTOUT."""
    from sigma2.timing import DEFAULT_TIMING
    f = flights["aileron-step"]
    assert f.range_names == ("MAINMN1", "MAINMN2", "LOOKY", "EXEC", "MOTOUT", "other")
    assert not f.counts[:, -1].any()
    for k in (0, 100, 1199):
        assert f.frame_us()[k] == pytest.approx(DEFAULT_TIMING.microseconds(f.counts[k].sum(0)))
    assert np.all(f.counts[:, :5, 0] > 0)
