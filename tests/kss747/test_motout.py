"""MOTOUT, the reconstructed motion output program (asm/reconstructed/MOTOUT.asm,
docs/sources.md#motout-the-motion-output-program-motoutasm): labelled a reconstruction, its
constants the geometry's, run after MAINMN2 in every frame, its limits (soft stops, cushions, leg
speed) and what it reads and writes."""
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from kss747 import harness, motout
from kss747 import platform as pf
from kss747 import variables as V
from sigma2 import Machine
from sigma2.asm import assemble_file

ROOT = Path(__file__).resolve().parents[2]
SOURCE = ROOT / "asm" / "reconstructed" / "MOTOUT.asm"
K = motout.constants()
IMAGE = harness.build_image()


def hold(pose, frames: int) -> np.ndarray:
    """The block words of one SI pose, held for ``frames`` calls."""
    return np.repeat(motout.block_words(np.asarray(pose, float)[None]), frames, axis=0)


def steps_of(block) -> np.ndarray:
    """The float64 transform of block words, in actuator word steps from LEGZERO."""
    lsb = np.array([V.variable(s).lsb for s in V.MOTION_BLOCK])
    return (pf.leg_lengths(V.signed(block) * lsb) - K.legzero_m) / motout.LEG_LSB


def heave_to(length: float) -> float:
    """The heave (m, up < 0) at which every leg has ``length``."""
    from scipy.optimize import brentq
    return brentq(lambda z: pf.leg_lengths([0, 0, z, 0, 0, 0])[0] - length, -0.9, 0.9)


def test_motout_is_labelled_a_reconstruction_and_assembles_clean():
    a = assemble_file(str(SOURCE))
    assert a.errors == [] and a.warnings == []
    head = SOURCE.read_text(encoding="utf-8").splitlines()[:3]
    assert "RECONSTRUCTION, NOT 1975 CODE" in head[1]
    table = a.symbol_table()
    assert {"MOTOUT", "NEWTON", *motout.LEGS, *motout.RAW_LEGS} <= set(table)
    assert table["MOTION"][1] == "E"                  # the block is the executive's (EXEC.asm)


def test_the_constants_block_is_the_geometrys_and_the_tool_checks_it(tmp_path):
    """tools/motout_constants.py --check holds the file; the linked words are ``constants``."""
    run = subprocess.run([sys.executable, str(ROOT / "tools" / "motout_constants.py"), "--check"],
                         capture_output=True, text=True, env={"PYTHONPATH": str(ROOT)})
    assert run.returncode == 0, run.stderr
    linked = motout.image_constants(harness.build_image())
    for field in ("joints", "minus_base", "neutral"):
        np.testing.assert_array_equal(getattr(linked, field), getattr(K, field))
    for field in ("legzero", "s_low", "s_high", "knee_low", "stop_low", "knee_high",
                  "stop_high", "step"):
        assert getattr(linked, field) == getattr(K, field), field
    text = SOURCE.read_text(encoding="utf-8")
    block = motout.asm_constants(K, "X")
    assert motout.with_constants(text, block).count("DMAX     DATA   1283") == 1
    with pytest.raises(ValueError, match="once each"):
        motout.with_constants(text.replace(motout.CONSTANTS_END, ""), block)


def test_the_word_formats_and_limits_follow_from_the_geometry():
    g = pf.default_geometry()
    assert abs(K.legzero_m - (g.leg_min + g.leg_max) / 2) <= 2**-14
    assert K.stop_high * motout.LEG_LSB + K.legzero_m <= g.leg_max - motout.MARGIN
    assert K.stop_low * motout.LEG_LSB + K.legzero_m >= g.leg_min + motout.MARGIN
    assert K.stop_high - K.knee_high == K.knee_low - K.stop_low == round(motout.CUSHION / 2**-15)
    assert K.step * motout.LEG_LSB <= g.leg_speed_max * 0.05 < (K.step + 1) * motout.LEG_LSB
    np.testing.assert_allclose(K.lengths_m(K.neutral), g.neutral_lengths, atol=2**-16)
    with pytest.raises(pf.GeometryError, match="MOTOUT cannot hold"):
        motout.constants(g.replace(leg_max=g.leg_max + 0.5))       # the range passes 1 m
    with pytest.raises(pf.GeometryError, match="cushion"):
        motout.constants(g.replace(leg_min=g.neutral_lengths[0] - 0.1))


def test_a_frame_at_rest_commands_the_neutral_legs():
    out, raw = motout.run_block(np.zeros((3, 6), np.uint16), IMAGE)
    assert (out == raw).all() and np.abs(raw - K.neutral).max() <= 2


def test_motout_runs_after_mainmn2_on_the_block_of_every_frame():
    """The flight's actuator words are MOTOUT of the block MAINMN2 left in that frame."""
    f = harness.fly("aileron-step", 12.0)
    block = np.stack([f.words[s] for s in V.MOTION_BLOCK], axis=1)
    out, raw = motout.run_block(block, IMAGE)
    np.testing.assert_array_equal(out, np.stack([V.signed(f.words[s]) for s in motout.LEGS], 1))
    np.testing.assert_array_equal(raw,
                                  np.stack([V.signed(f.words[s]) for s in motout.RAW_LEGS], 1))
    assert len(set(map(tuple, out))) > 100                   # the legs really move


def test_motout_writes_only_its_own_words_and_leaves_b():
    image = harness.build_image()
    m = Machine()
    m.mem[:] = image.memory
    m.mem[motout.HALT_AT] = 0x4800
    m.mem[image.symbols["PROGRETN"]] = motout.HALT_AT
    m.mem[image.symbols["MOTION"] - 6:image.symbols["MOTION"]] = hold([0.3, -0.2, -0.1, 0.1,
                                                                       0.05, -0.08], 1)[0]
    m.regs[5] = 0x0800
    before = m.mem.copy()
    m.p = image.symbols["MOTOUT"]
    assert m.run(until=motout.HALT_AT, max_instructions=motout.BUDGET).value == "breakpoint"
    changed = np.flatnonzero(m.mem != before)
    first, last = image.sections["MOTOUT"]
    assert changed.size and (changed >= first).all() and (changed <= last).all()
    assert all(image.symbols[n] in changed for n in motout.LEGS)
    assert m.register("B") == 0x0800


@pytest.mark.parametrize("z, stop", [(0.95, "stop_low"), (-0.95, "stop_high")])
def test_a_leg_beyond_its_stroke_goes_to_the_soft_stop_at_the_leg_speed(z, stop):
    """Heave beyond the stroke (down: legs short; up: long): each word moves DMAX a frame from
    neutral, then holds the soft stop exactly."""
    block = hold([0, 0, z, 0, 0, 0], 40)
    out, raw = motout.run_block(block, IMAGE)
    steps = np.diff(np.vstack([K.neutral, out]), axis=0)
    assert (np.abs(steps) <= K.step).all() and (np.abs(steps[0]) == K.step).all()
    assert (out[-1] == getattr(K, stop)).all()
    assert np.abs(raw[-1] - steps_of(block[-1:])[0]).max() < 10


def test_the_cushion_halves_the_way_past_the_knee():
    """A length 40 mm past the upper knee commands the knee + 20 mm (after the speed limit)."""
    block = hold([0, 0, heave_to(K.legzero_m + K.knee_high * motout.LEG_LSB + 0.04), 0, 0, 0],
                 60)
    out, raw = motout.run_block(block, IMAGE)
    exact = steps_of(block[-1:])[0]
    assert (raw[-1] > K.knee_high).all() and np.abs(raw[-1] - exact).max() < 10
    np.testing.assert_array_equal(out[-1], K.knee_high + ((raw[-1] - K.knee_high) >> 1))
    assert np.abs(out[-1] - (K.knee_high + 0.02 / motout.LEG_LSB)).max() < 30    # 1 mm


@pytest.mark.parametrize("word", [0x8000, 0x7FFF])
def test_commands_far_outside_the_transform_hold_the_stops(word):
    """MZ = -49.9 m or +49.9 m, MXC at its limit: the leg vector passes 4 m (OV on its SALD) or
    S its range; every word ends at a soft stop, never wraps."""
    block = np.zeros((60, 6), np.uint16)
    block[:, 2] = word
    block[:, 0] = word
    out, raw = motout.run_block(block, IMAGE)
    assert ((out[-1] == K.stop_low) | (out[-1] == K.stop_high)).all()
    assert (raw >= K.stop_low - 2 * (K.knee_low - K.stop_low) - 2000).all()
