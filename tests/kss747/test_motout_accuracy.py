"""MOTOUT's accuracy, derived and measured (docs/sources.md#motout-accuracy): the emulated actuator
words against kss747.platform's float64 transform of the same commands, held within the derived
bound on every named scenario and on arbitrary commands; the bound a few mm or better."""
import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kss747 import catalog, compare, harness, motout
from kss747 import motout_accuracy as A
from kss747 import variables as V

K = motout.constants()
IMAGE = harness.build_image()
BOUND_MM = 1.0
"""The stated bound: the derived bound passes 1 mm in no frame of a named scenario (0.82 mm
at most) and nowhere in the stroke (0.93 mm at most)."""


def words(flight, names):
    return np.stack([V.signed_words(flight.words[n]) for n in names], axis=1)


@pytest.fixture(scope="module")
def looky():
    return compare.looky_error_lsb()


@pytest.mark.parametrize("name", catalog.scenario_names())
def test_every_named_scenario_is_within_the_bound(name, looky):
    """Every frame and leg, transformed (MLEGR) and limited (MLEG, where limits act the
    limited reference is compared), within the derived bound, and the bound under 1 mm."""
    f = harness.fly(name, 60.0)
    block = np.stack([f.words[s] for s in V.MOTION_BLOCK], axis=1)
    acc = A.measure(block, words(f, motout.LEGS), words(f, motout.RAW_LEGS), looky_lsb=looky)
    assert acc.within, acc.summary()
    assert acc.transform_bound.max() * A.LSB < BOUND_MM * 1e-3
    assert acc.limited_bound.max() * A.LSB < BOUND_MM * 1e-3
    if name != "rest":
        assert acc.transformed.max() > 1.0           # the measurement sees the arithmetic


def test_the_limits_act_in_the_flights_that_leave_the_stroke(looky):
    """liftoff: the commanded legs leave the stroke below; where MOTOUT limits (over 100
    frames), the limited words are compared and within their bound."""
    f = harness.fly("liftoff", 60.0)
    block = np.stack([f.words[s] for s in V.MOTION_BLOCK], axis=1)
    acc = A.measure(block, words(f, motout.LEGS), words(f, motout.RAW_LEGS), looky_lsb=looky)
    assert acc.limited_frames.any(axis=1).sum() > 100 and acc.within


poses = st.tuples(st.floats(-1.3, 1.3), st.floats(-1.3, 1.3), st.floats(-0.9, 0.9),
                  st.floats(-0.65, 0.65), st.floats(-0.6, 0.6), st.floats(-0.5, 0.5))


@settings(max_examples=20)
@given(sequence=st.lists(poses, min_size=1, max_size=30))
def test_arbitrary_commands_are_within_the_bound(sequence, looky):
    """Any sequence of poses about the workspace (many beyond the stroke), jumps included."""
    block = motout.block_words(np.array(sequence))
    out, raw = motout.run_block(block, IMAGE)
    acc = A.measure(block, out, raw, looky_lsb=looky)
    assert acc.within, acc.summary()


@settings(max_examples=10)
@given(rows=st.lists(st.lists(st.integers(0, 0xFFFF), min_size=6, max_size=6), min_size=1,
                     max_size=10))
def test_any_words_are_within_the_bound(rows, looky):
    """Any words at all (legs of 50 m, a leg vector past 4 m): the held transform, within."""
    block = np.array(rows, dtype=np.uint16)
    out, raw = motout.run_block(block, IMAGE)
    acc = A.measure(block, out, raw, looky_lsb=looky)
    assert acc.within, acc.summary()
    assert ((out >= K.stop_low) & (out <= K.stop_high)).all()


def test_a_wrong_joint_word_is_seen(looky):
    """Mutation: one joint word 40 steps (2.4 mm) off is outside the bound at once."""
    image = harness.build_image()
    memory = image.memory.copy()
    memory[image.symbols["JQX"]] += 40
    patched = dataclasses.replace(image, memory=memory)
    f = harness.fly("aileron-step", 10.0, image=patched)
    block = np.stack([f.words[s] for s in V.MOTION_BLOCK], axis=1)
    acc = A.measure(block, words(f, motout.LEGS), words(f, motout.RAW_LEGS), looky_lsb=looky)
    assert not acc.within


def test_the_bound_terms():
    """The square root: within the limits' reach the Newton steps leave under 1.2 steps; the
    matrix at zero angles: cos 0 within LOOKY's error, a product of two within 2 lambda + 1."""
    lengths = np.linspace(K.legzero_m - 0.8, K.legzero_m + 0.8, 50)
    assert (A.root_bound(lengths, K.legzero_m) < 1.2 * A.LSB).all()
    m = A.matrix_bounds(np.zeros((1, 3)), 1.5)[0]
    assert m[0, 0] == pytest.approx(2 * 1.5 + 1.5**2 / 32768 + 1)
    assert m[2, 0] == 1.5 and m[0, 1] == pytest.approx(1 + 1.5 + 1, abs=1e-3)


def test_the_bound_anywhere_in_the_stroke(looky):
    """The figure of docs/sources.md#motout-accuracy: at most 30.4 steps (0.93 mm) over 7,355 random
    poses in the stroke."""
    steps, n = A.stroke_bound(looky)
    assert n == 7355 and steps == pytest.approx(30.38, abs=0.01)
    assert steps * A.LSB < BOUND_MM * 1e-3
