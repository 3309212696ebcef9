"""cpu.py and fast.py agree bit for bit: every word exhaustively, and hypothesis programs."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from helpers.words import EDGE, WORD
from sigma2 import Machine, MachineFault, isa

AT = 0x4000


def random_state(rng: np.random.Generator, memory_words=65536) -> Machine:
    m = Machine(memory_words=memory_words)
    m.mem[:] = rng.integers(0, 0x10000, memory_words, dtype=np.uint16)
    m.regs[1:] = rng.integers(0, 0x10000, 7, dtype=np.uint16)
    m.ov, m.c = int(rng.integers(2)), int(rng.integers(2))
    return m


def outcome(m: Machine, steps: int, fast: bool):
    """Run and return the whole state plus the fault (type, p, word, text) if one was raised."""
    try:
        m.run(max_instructions=steps, fast=fast)
        error = None
    except MachineFault as fault:
        error = (fault.p, fault.word, fault.text, fault.reason)
    return error, m.snapshot()


def assert_same(a: Machine, b: Machine, steps: int):
    error_a, snap_a = outcome(a, steps, fast=False)
    error_b, snap_b = outcome(b, steps, fast=True)
    assert error_a == error_b
    for key in ("mem", "regs", "flags", "counts"):
        np.testing.assert_array_equal(getattr(snap_a, key), getattr(snap_b, key), err_msg=key)


@pytest.mark.slow
def test_every_word_executes_identically_on_both_interpreters():
    """All 65,536 words, one step each, from random registers and indicators over one random
    memory that both machines carry forward (compared whole after every step)."""
    rng = np.random.default_rng(1975)
    ref = random_state(rng)
    fast = Machine()
    fast.restore(ref.snapshot())
    regs = rng.integers(0, 0x10000, (0x10000, 8), dtype=np.uint16)
    mismatches = []
    for word in range(0x10000):
        for m in (ref, fast):
            m.mem[AT] = word
            m.regs[:] = regs[word]
            m.p = AT
            m.ov, m.c = word & 1, (word >> 1) & 1
        error_a, _ = outcome_light(ref, fast=False)
        error_b, _ = outcome_light(fast, fast=True)
        same = (error_a == error_b and np.array_equal(ref.regs, fast.regs)
                and np.array_equal(ref.flags, fast.flags)
                and np.array_equal(ref.counts, fast.counts) and np.array_equal(ref.mem, fast.mem))
        if not same:
            mismatches.append(f"{word:04X}")
            fast.restore(ref.snapshot())
    assert mismatches == []


def outcome_light(m: Machine, fast: bool):
    try:
        m.run(max_instructions=1, fast=fast)
        return None, None
    except MachineFault as fault:
        return (fault.p, fault.word, fault.text, fault.reason), None


@settings(max_examples=150, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), steps=st.integers(1, 200),
       small=st.sampled_from([65536, 4096, 300]))
def test_random_programs_agree(seed, steps, small):
    """Random memory (so random programs), random registers, up to 200 steps, small memories
    included (out-of-memory faults and escapes)."""
    rng = np.random.default_rng(seed)
    a = random_state(rng, small)
    a.p = int(rng.integers(0, small))
    b = Machine(memory_words=small)
    b.restore(a.snapshot())
    assert_same(a, b, steps)


@settings(max_examples=100, deadline=None)
@given(words=st.lists(st.integers(0, 0xFFFF), min_size=1, max_size=40),
       regs=st.lists(st.integers(0, 0xFFFF), min_size=7, max_size=7),
       ov=st.integers(0, 1), c=st.integers(0, 1))
def test_hypothesis_word_sequences_agree(words, regs, ov, c):
    a = Machine()
    a.load_words(AT, words)
    a.regs[1:] = regs
    a.p = AT
    a.ov, a.c = ov, c
    b = Machine()
    b.restore(a.snapshot())
    assert_same(a, b, len(words))


def test_breakpoint_semantics_agree():
    """A tight loop with a breakpoint inside: both stop at the same place and count."""
    for fast in (False, True):
        m = Machine()
        m.load_words(AT, [0x10C0, 0x10C0, 0x4800 | 0x1FE])    # RD, RD, B $-2
        m.p = AT
        assert m.run(until=AT + 1, max_instructions=1000, fast=fast).value == "breakpoint"
        assert (m.p, m.instructions) == (AT + 1, 1)
        assert m.run(until=AT + 1, max_instructions=1000, fast=fast).value == "breakpoint"
        assert (m.p, m.instructions) == (AT + 1, 4)


def handled_machine(size, words, at, regs, ov, c, extra, handlers, log) -> Machine:
    """A machine with direct-control handlers that log their call and change A."""
    m = Machine(memory_words=size)
    for k, w in enumerate(words):
        m.mem[(at + k) % size] = w
    for address, value in extra:
        m.mem[address % size] = value
    m.regs[1:] = regs
    m.p = at % size
    m.ov, m.c = ov, c
    m.enable_profile()
    for op, code in handlers:
        def handler(mach, op=op, code=code):
            log.append((op, code, mach.p, int(mach.regs[isa.A])))
            mach.regs[isa.A] = (int(mach.regs[isa.A]) + code) & 0xFFFF
        m.on_direct(op, code, handler)
    return m


@settings(max_examples=300, deadline=None)
@given(size=st.sampled_from([65536, 65536, 300, 1024, 2, 1]),
       words=st.lists(WORD, min_size=1, max_size=60), at=st.integers(0, 0xFFFF),
       regs=st.lists(st.one_of(st.integers(0, 0xFFFF), EDGE), min_size=7, max_size=7),
       ov=st.integers(0, 1), c=st.integers(0, 1),
       extra=st.lists(st.tuples(st.integers(0, 0xFFFF), st.one_of(st.integers(0, 0xFFFF), EDGE)),
                      max_size=20),
       handlers=st.lists(st.tuples(st.sampled_from(["RD", "WD"]),
                                   st.sampled_from([0x42, 0x41, 0x00, 0xC1, 0x01])), max_size=3),
       until_offset=st.one_of(st.none(), st.integers(0, 70)),
       budget=st.one_of(st.none(), st.integers(0, 300)))
def test_handlers_breakpoints_and_budgets_agree(size, words, at, regs, ov, c, extra, handlers,
                                               until_offset, budget):
    """fast.py hands handler words back to Python and resumes: the stop reason, fault, state,
    profile and handler calls (with the state they saw) are those of cpu.py."""
    if until_offset is None and budget is None:
        budget = 200
    until = None if until_offset is None else (at + until_offset) & 0xFFFF
    results = []
    for fast in (False, True):
        log = []
        m = handled_machine(size, words, at, regs, ov, c, extra, handlers, log)
        try:
            reason, error = m.run(until=until, max_instructions=budget or 500, fast=fast), None
        except MachineFault as fault:
            reason, error = None, (fault.p, fault.word, fault.text, fault.reason)
        results.append((reason, error, m.snapshot(), m.profile.copy(), log))
    (reason_a, error_a, snap_a, prof_a, log_a), (reason_b, error_b, snap_b, prof_b, log_b) = results
    assert (reason_a, error_a, log_a) == (reason_b, error_b, log_b)
    for key in ("mem", "regs", "flags", "counts"):
        np.testing.assert_array_equal(getattr(snap_a, key), getattr(snap_b, key), err_msg=key)
    np.testing.assert_array_equal(prof_a, prof_b)
