"""The as-programmed model (kss747.reference) against the emulated 1975 program and against the
listing's own rules (Appendix B line numbers, Appendix A equations)."""
from __future__ import annotations

import numpy as np
import pytest

from kss747 import compare, dec_constants
from kss747 import reference as ref
from kss747.harness import build_image

FRAMES = 400


def _words(frames: int = FRAMES, **columns) -> dict[str, np.ndarray]:
    """Input words at rest (cosines 7FFF, in the air, moving) with ``columns`` replaced:
    fractions for analog symbols, raw words for the discretes."""
    w = {n: np.zeros(frames, dtype=np.uint16) for n in ref.INPUT_WORDS}
    for n in ("VCSAB", "VCSB", "VCSPB"):
        w[n][:] = 0x7FFF
    w["VVXBP"][:] = 1
    w["DISOP075"][:] = 0x0008
    for n, col in columns.items():
        col = np.broadcast_to(col, (frames,))
        if n in ref.ANALOG_INPUTS:
            col = np.round(np.asarray(col, dtype=float) * 32768).astype(np.int64)
        w[n] = (np.asarray(col, dtype=np.int64) & 0xFFFF).astype(np.uint16)
    return w


def _pulse(t0: float, t1: float, value: float, frames: int = FRAMES) -> np.ndarray:
    t = np.arange(frames) * 0.05
    return np.where((t >= t0) & (t < t1), value, 0.0)


@pytest.fixture(scope="module")
def image():
    return build_image()


@pytest.fixture(scope="module")
def k(image):
    return dec_constants.program_constants(image.memory, image.symbols)


@pytest.fixture(scope="module")
def manoeuvre():
    """In the air then on the ground (frame 200): a force step, pitch / roll / yaw pulses."""
    vbog = np.zeros(FRAMES, dtype=np.int64)
    vbog[200:] = 0xFFFF
    return _words(MFXWB=_pulse(1, 20, 0.1), MFZWB=-1 / 6, MFYWB=_pulse(3, 6, 0.05),
                  VPRD=_pulse(2, 3, -0.05), VRRD=_pulse(2, 3, 0.05), VHRD=_pulse(4, 5, 0.05),
                  VSNRB=_pulse(2, 8, 0.05), VSNPB=_pulse(1, 9, 0.03), VBOG=vbog)


def _per_frame(words, image) -> dict[str, np.ndarray]:
    """The harness's frame protocol by hand: inputs written, P = FRAME_START, Machine.run until
    FRAME_END, every variable read - frame after frame on one machine."""
    from kss747 import harness
    from sigma2 import Machine
    m = Machine()
    m.mem[:] = image.memory
    names = [n for n in ref.VARIABLES if n in image.symbols]
    out = {n: np.zeros(len(words["VBOG"]), dtype=np.int64) for n in names}
    for i in range(len(words["VBOG"])):
        for n in ref.INPUT_WORDS:
            m.mem[image.symbols[n]] = words[n][i]
        m.p = harness.FRAME_START
        assert m.run(until=harness.FRAME_END, max_instructions=20000).value == "breakpoint"
        for n in names:
            out[n][i] = ref.signed_words(m.mem[image.symbols[n]])
    return out


@pytest.fixture(scope="module")
def tracked(manoeuvre, image, k):
    return ref.run_as_programmed(manoeuvre, k), _per_frame(manoeuvre, image)


def test_emulate_is_the_frame_protocol(manoeuvre, image, tracked):
    """compare.emulate (sigma2's frame runner, one compiled call) records exactly what the
    frame-by-frame Machine.run loop of the harness protocol records."""
    machine = compare.emulate(manoeuvre, image)
    assert set(machine) == set(tracked[1]) | {ls for _, ls in ref.ACCUMULATORS}
    for n in tracked[1]:
        assert np.array_equal(machine[n], tracked[1][n]), n


LONGITUDINAL = ("UWD", "WWD", "UBD", "WBD", "UBCD", "WBCD", "BXDD", "BXDM", "BXM",
                "BPITCHDD", "BPITCHDM", "BPITCHM", "BZDD", "BZDM", "BZM")


def test_tracks_the_emulated_program_on_the_longitudinal_chain(tracked):
    """The as-programmed model (docs/regression.md#as-programmed): on a short synthetic run the
    model tracks the machine within a few LSB along MAINMN1's longitudinal and vertical chain (Part
    1 lines 41-136, 425-564, 689-720)."""
    model, machine = tracked
    worst = {n: float(np.max(np.abs(machine[n] - model.lsb(n)))) for n in LONGITUDINAL}
    assert max(worst.values()) <= 4, worst


def test_every_variable_within_its_derived_bound(tracked, k):
    """Derived bounds (docs/regression.md#bounds): |emulator - as-programmed| <= the bound derived
    from the quantisation nodes and the linearised program's gains, for every variable of the
    run."""
    model, machine = tracked
    b = compare.bounds(model, k, compare.looky_error_lsb())
    for n in ref.VARIABLES:
        if n in ref.CONTROL:
            assert np.array_equal(machine[n], model.values[n]), n
        elif n in machine:
            worst = float(np.max(np.abs(machine[n] - model.lsb(n))))
            assert worst <= b[n], (n, worst, b[n])


def test_table2_constants_are_the_words_unrounded(image, k):
    """Table 2 / ERRATA table 3: each DEC word is its Table 2 program value rounded to the word
    (docs/isa.md#dec), so the nominal constant differs from it by at most half an LSB of that
    word."""
    t2 = dec_constants.table2_constants(image.memory, image.symbols)
    for n in dec_constants.CONSTANTS:
        ratio = t2[n] / k[n]
        word = abs(k[n] * 32768)
        assert abs(ratio - 1) * word <= 0.5 + 1e-9, n
    assert t2["KX1"] == pytest.approx(-0.12 * 2)            # B1 effective: -0.12 (Appendix A)


def test_hold_lasts_21_frames_at_both_transitions_and_at_start_on_ground(k):
    """Part 1 lines 141-155: a VBOG change sets STOPFLAG -1 and TIMER -20; TIMER counts up by IM
    for 20 frames, so the hold lasts the detecting frame + 20 (docs/kss-system.md#ground-air-hold);
    LTCNDT starts 0, so a run that starts on the ground holds at once."""
    vbog = np.full(300, 0xFFFF, dtype=np.int64)
    vbog[100:200] = 0
    run = ref.run_as_programmed(_words(300, VBOG=vbog), k)
    held = run.values["STOPFLAG"] < 0
    for start in (0, 100, 200):
        assert held[start:start + 21].all() and not held[start + 21]
    assert held.sum() == 63


def test_freeze_holds_everything(k):
    """Part 1 lines 27-30 / Part 2 lines 25-30: ACTFLG04 & 0880 makes both programs exit."""
    flags = np.zeros(FRAMES, dtype=np.int64)
    flags[150:250] = 0x0080
    run = ref.run_as_programmed(
        _words(MFXWB=_pulse(1, 20, 0.1), VRRD=_pulse(2, 3, 0.05), ACTFLG04=flags), k)
    for n in ref.VARIABLES:
        assert np.all(run.values[n][150:250] == run.values[n][149]), n
    assert run.values["MXC"][250] != run.values["MXC"][149]


def test_return_to_ground_zeroes_the_euler_state(k):
    """Part 2 lines 144-156: DISOP075 bit 12 = 0 clears the Euler rates, their washout and the
    Euler angles (M/S and L/S)."""
    dis = np.full(FRAMES, 0x0008, dtype=np.int64)
    dis[300] = 0
    run = ref.run_as_programmed(
        _words(VRRD=_pulse(2, 3, 0.05), VHRD=_pulse(2, 3, 0.05), DISOP075=dis), k)
    assert abs(run.values["MROLLSM"][299]) > 1e-3
    for n in ("MPITCHSM", "MROLLSM", "MYAWSM", "MPITCHMD", "MROLLMD", "MYAWMD", "MPITCHSD"):
        assert run.values[n][300] == 0.0, n


def test_zero_ground_speed_zeroes_the_accelerations_on_ground(k):
    """Part 1 lines 54-59: on the ground with VVXBP = 0 LOOP2 stores 0 into UBD, VBDM, WBD."""
    run = ref.run_as_programmed(_words(MFXWB=0.1, MFZWB=-1 / 6, VBOG=0xFFFF, VVXBP=0), k)
    for n in ("UBD", "VBDM", "WBD"):
        assert np.all(run.values[n] == 0.0)
    moving = ref.run_as_programmed(_words(MFXWB=0.1, VBOG=0xFFFF), k)
    assert np.all(moving.values["UBD"] == moving.values["UWD"])


def test_roll_cue_is_half_scale(k):
    """Part 2 lines 47-63: SROLLDD = MROLLDD + BROLLDD and SROLLDM = MROLLDM + BROLLDM add words
    of scale 4 and 2 (2 and 1) rad/s^2 (rad/s): in SI the high-pass part enters halved."""
    run = ref.run_as_programmed(_words(VRRD=_pulse(2, 3, 0.1)), k)
    v = run.values
    assert np.array_equal(v["SROLLDD"], v["MROLLDD"] + v["BROLLDD"])
    si_sum = v["SROLLDD"] * 2.0                     # SROLLDD at 2 rad/s^2 (kss747.variables)
    si_parts = v["MROLLDD"] * 4.0 + v["BROLLDD"] * 2.0
    peak = np.argmax(np.abs(v["MROLLDD"]))
    assert si_sum[peak] == pytest.approx(0.5 * si_parts[peak], rel=0.05)


def test_missing_input_word_is_a_typed_error(k):
    w = _words()
    del w["VBOG"]
    with pytest.raises(ref.ReferenceError, match="VBOG"):
        ref.run_as_programmed(w, k)


def test_reads_the_words_the_harness_writes():
    """kss747.variables: the model's input words are exactly the harness's inputs, and every
    variable it returns has an SI scale there."""
    from kss747 import variables
    assert set(ref.INPUT_WORDS) == set(variables.INPUTS)
    assert set(ref.VARIABLES) <= set(variables.VARIABLES)


def test_the_input_words_are_variables_own():
    """Defect: reference.py typed the 21 input symbols again (ANALOG_INPUTS + DISCRETE_INPUTS),
    a second copy of kss747.variables.INPUTS; now INPUT_WORDS is that tuple, split by each
    word's kind (fractions read at B0 scale; flags and bit patterns read as words)."""
    from kss747 import variables
    assert ref.INPUT_WORDS is variables.INPUTS
    assert ref.ANALOG_INPUTS + ref.DISCRETE_INPUTS == variables.INPUTS
    assert ref.DISCRETE_INPUTS == tuple(w[0] for w in variables.DISCRETE_WORDS.values())
    assert ref.ANALOG_INPUTS[-1] == "BUMPS" and "UWD" not in ref.ANALOG_INPUTS
    assert ref.LSB == 2.0 ** -15


def test_si_values(k):
    run = ref.run_as_programmed(_words(MFXWB=0.1), k)
    assert run.si("UWD")[-1] == pytest.approx(0.1 * 1.748 * 9.81, rel=1e-4)    # Appendix A


def test_table2_data_is_the_report_as_printed():
    """kss747/data/table2.json (shipped with the package) is Table 2 exactly as the OCR of the
    report prints it (kss747.transcription.appendix_b reads the OCR text in the repository)."""
    import json
    from pathlib import Path

    from kss747.transcription import appendix_b
    root = Path(__file__).resolve().parents[2]
    printed = {p.name: [p.si, p.program]
               for p in appendix_b.table2(root / "asm" / "original" / "baarspul-1975.txt")}
    data = json.loads((root / "kss747" / "data" / "table2.json").read_text())["parameters"]
    assert data == printed


def test_low_words_in_si(k):
    """kss747.variables kind "low": an L/S word is the low half of its pair, so M/S word + L/S
    word / 65536 is the pair's exact value (Part 1 lines 185-191)."""
    from kss747 import variables
    run = ref.run_as_programmed(_words(MFXWB=_pulse(1, 5, 0.1)), k)
    for ms, ls in ref.ACCUMULATORS:
        v = variables.VARIABLES[ls]
        assert v.pair == ms
        low = run.si(ls) / v.lsb
        assert np.all((low >= 0) & (low < 65536))
        exact = run.values[ms] * 32768
        assert np.allclose(np.floor(exact) + low / 65536, exact, atol=1e-6)
