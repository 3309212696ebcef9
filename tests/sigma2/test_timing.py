"""The cycle model (docs/isa.md#timing): parameters, per-address profile and per-range time."""
from __future__ import annotations

import numpy as np
import pytest

from sigma2 import Machine, MachineFault, isa
from sigma2.timing import TimingModel, range_microseconds

mw = isa.memory_word
# range 1 at 0400: LDA, MUL, B *00F0 (to 0500); range 2 at 0500: DIV, SALD 3, RD X'C0', B $
FIRST = [mw(isa.OP_LDA, 0x20), mw(isa.OP_MUL, 0x20), mw(isa.OP_B, 0xF0, indirect=True)]
SECOND = [mw(isa.OP_DIV, 0x20), isa.shift_word("SALD", 3), 0x10C0, mw(isa.OP_B, 0, relative=True)]


def machine() -> Machine:
    m = Machine()
    m.load_words(0x0400, FIRST)
    m.load_words(0x0500, SECOND)
    m.mem[0x20], m.mem[0xF0] = 3, 0x0500
    m.p = 0x0400
    m.enable_profile()
    return m


@pytest.mark.parametrize("fast", [False, True], ids=["cpu", "fast"])
def test_per_range_time(fast):
    m = machine()
    m.run(until=0x0503, max_instructions=100, fast=fast)
    first = 2 * 0.9 + 2 * 0.9 + 6.3 + 2 * 0.9                 # LDA, MUL, B indirect
    second = 2 * 0.9 + 11.7 + 0.9 + 3 * 0.1 + 2 * 0.9           # DIV, SALD 3, RD
    assert range_microseconds(m.profile, 0x0400, 0x04FF) == pytest.approx(first)
    assert range_microseconds(m.profile, 0x0500, 0x05FF) == pytest.approx(second)
    assert m.microseconds == pytest.approx(first + second)
    np.testing.assert_array_equal(m.profile.sum(axis=0), m.counts)


def test_model_parameters_change_time_not_execution():
    a, b = machine(), machine()
    a.run(until=0x0503, max_instructions=100)
    b.timing = TimingModel(cycle_us=1.0, mul_extra_us=0.0, div_extra_us=0.0,
                           shift_us_per_count=0.0)
    b.run(until=0x0503, max_instructions=100)
    np.testing.assert_array_equal(a.counts, b.counts)
    assert b.microseconds == pytest.approx(b.cycles * 1.0)
    assert "T = 1.0 us" in b.timing.describe()


@pytest.mark.parametrize("fast", [False, True], ids=["cpu", "fast"])
def test_faulting_instruction_is_not_counted(fast):
    m = Machine()
    m.enable_profile()
    m.load_words(0x0400, [0x10C0, 0x2C00])
    m.p = 0x0400
    with pytest.raises(MachineFault):
        m.run(max_instructions=10, fast=fast)
    assert m.instructions == 1 and m.profile[0x0401].sum() == 0 and m.profile[0x0400, 1] == 2


def test_profiles_agree_on_random_programs():
    rng = np.random.default_rng(53)
    for _ in range(20):
        words = rng.integers(0, 0x10000, 0x10000, dtype=np.uint16)
        machines = []
        for fast in (False, True):
            m = Machine()
            m.mem[:] = words
            m.p = 0x4000
            m.enable_profile()
            try:
                m.run(max_instructions=300, fast=fast)
            except MachineFault:
                pass
            machines.append(m)
        np.testing.assert_array_equal(machines[0].profile, machines[1].profile)
        np.testing.assert_array_equal(machines[0].profile.sum(axis=0), machines[0].counts)


def test_time_of_an_array_of_counts_vectors():
    """Time formula (docs/isa.md#time-extras): time = T * cycles + MUL extra * MULs + DIV extra *
    DIVs + shift time * positions, for every vector of an array [..., N_COUNTERS] as for one vector
    or a Counts; an array of non-integers, of another width or with a negative count is refused."""
    from sigma2.errors import ArgumentError, ArgumentTypeError
    from sigma2.state import N_COUNTERS, Counter, Counts
    model = TimingModel(cycle_us=0.75, mul_extra_us=4.0, div_extra_us=9.5,
                        shift_us_per_count=0.2)
    counts = np.random.default_rng(12).integers(0, 10_000, (7, 3, N_COUNTERS))
    got = model.microseconds(counts)
    want = (0.75 * counts[..., Counter.CYCLES] + 4.0 * counts[..., Counter.MUL]
            + 9.5 * counts[..., Counter.DIV] + 0.2 * counts[..., Counter.SHIFT])
    assert got.shape == (7, 3)
    np.testing.assert_allclose(got, want, rtol=1e-12)
    assert model.microseconds(counts[2, 1]) == pytest.approx(want[2, 1], rel=1e-12)
    assert model.microseconds(Counts.from_array(counts[2, 1])) == model.microseconds(
        counts[2, 1])
    with pytest.raises(ArgumentTypeError):
        model.microseconds(counts.astype(float))
    with pytest.raises(ArgumentError, match=f"{N_COUNTERS} counters per vector"):
        model.microseconds(counts[..., :4])
    with pytest.raises(ArgumentError, match="negative count"):
        model.microseconds(-counts)
