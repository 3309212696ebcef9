"""The frame runner (``sigma2.frames``, docs/machine.md#frame-runner): both paths agree with each
other and with running the frames one by one with ``Machine.run``; per-range counts follow
docs/isa.md#cycles."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from helpers.frames import CODE, DATA, HANDLED, fly, machine_with, page0, words_strategy
from sigma2 import Machine, MachineFault, isa
from sigma2 import fast as fast_module
from sigma2.errors import ArgumentError, ArgumentTypeError
from sigma2.frames import FrameBudgetExceeded, FrameRun, run_frames
from sigma2.state import N_COUNTERS, Counter


@settings(max_examples=150, deadline=None)
@given(program=st.lists(words_strategy(), min_size=1, max_size=24),
       frames=st.integers(0, 6), seed=st.integers(0, 2**32 - 1),
       n_inputs=st.integers(0, 4), n_records=st.integers(0, 4),
       cuts=st.lists(st.integers(0, 30), max_size=4),
       budget=st.one_of(st.just(400), st.integers(1, 400)))
def test_fast_reference_and_one_by_one_agree(program, frames, seed, n_inputs, n_records, cuts,
                                             budget):
    """Identical memory, registers, indicators, counters, recordings, handler calls and errors
    on both paths and frame by frame with Machine.run; per-range counts sum to the totals and
    match a profile of the same run."""
    rng = np.random.default_rng(seed)
    end = CODE + len(program)
    inputs = rng.choice(np.arange(DATA, DATA + 16), n_inputs, replace=False)
    words = rng.integers(0, 0x10000, (frames, n_inputs), dtype=np.uint16)
    records = rng.integers(DATA, DATA + 16, n_records)
    bounds = sorted(set(CODE + c for c in cuts))
    ranges = {f"r{k}": (first, last - 1) for k, (first, last) in
              enumerate(zip(bounds[::2], bounds[1::2])) if last > first}
    outcomes = []
    for how in ("fast", "reference", "one by one"):
        log = []
        m = machine_with(program, log)
        m.enable_profile()
        error, recorded, counts = fly(m, how, end, inputs, words, records, ranges, budget)
        outcomes.append((how, error, recorded, counts, log, m))
    _, error, recorded, counts, log, first = outcomes[0]
    for how, error_b, recorded_b, counts_b, log_b, m in outcomes[1:]:
        assert (error_b, log_b) == (error, log), how
        assert m.snapshot() == first.snapshot(), how
        np.testing.assert_array_equal(m.profile, first.profile, err_msg=how)
        if error is None:
            np.testing.assert_array_equal(recorded_b, recorded, err_msg=how)
        if counts_b is not None and error is None:
            np.testing.assert_array_equal(counts_b, counts, err_msg=how)
    if error is None:
        np.testing.assert_array_equal(counts.sum(axis=(0, 1)), first.counts)
        for index, (lo, hi) in enumerate(ranges.values()):
            np.testing.assert_array_equal(counts[:, index].sum(axis=0),
                                          first.profile[lo:hi + 1].sum(axis=0))


# ------------------------------------------------------------------ per-range counts, by hand
SNIPPET = {
    # main, 0400..04FF
    0x0400: page0(isa.OP_LDA, 0x50),                       # 2 cycles
    0x0401: page0(isa.OP_MUL, 0x51),                       # 2 cycles, 1 MUL
    0x0402: isa.memory_word(isa.OP_B, 0xFE, relative=True),  # 1 cycle, to 0500
    # sub, 0500..05FF
    0x0500: isa.shift_word("SALD", 3),                     # 1 cycle, 3 positions
    0x0501: page0(isa.OP_DIV, 0x52, indirect=True),        # 2 + 1 (indirect) cycles, 1 DIV
    0x0502: isa.memory_word(isa.OP_B, -0xFF, relative=True),  # 1 cycle, to 0403 = end
}


@pytest.mark.parametrize("fast", [True, False])
def test_counts_per_frame_and_range_by_hand(fast):
    """Cycle figures (docs/isa.md#cycles), worked out by hand for the snippet above, per range and
    frame."""
    m = Machine()
    for address, word in SNIPPET.items():
        m.mem[address] = word
    m.mem[0x51], m.mem[0x52], m.mem[0x60] = 3, 0x60, 7
    run = run_frames(m, 0x0400, 0x0403, [0x50], [[5], [6], [7]], [isa.P, 0x50],
                     ranges={"main": (0x0400, 0x04FF), "sub": (0x0500, 0x05FF)}, fast=fast)
    assert isinstance(run, FrameRun) and run.frames == 3
    assert run.range_names == ("main", "sub", "other")
    #          instructions cycles MUL DIV shift positions
    main = [3, 5, 1, 0, 0]
    sub = [3, 5, 0, 1, 3]
    assert run.counts.tolist() == [[main, sub, [0] * N_COUNTERS]] * 3
    np.testing.assert_array_equal(run.range_counts("sub")[:, Counter.SHIFT], [3, 3, 3])
    assert m.instructions == 18 and m.cycles == 30
    assert run.recorded[:, 1].tolist() == [5, 6, 7]     # what frame k wrote, read at its end


# ------------------------------------------------------------------ errors inside a frame
LOOPER = [page0(isa.OP_LDA, 0x50),                        # 0400 A := the input
          isa.branch_word("BAZ", 2),                      # 0401 A = 0: to 0403 = end
          isa.memory_word(isa.OP_B, 0, relative=True)]    # 0402 B $: for ever


@pytest.mark.parametrize("fast", [True, False])
def test_budget_error_names_the_frame(fast):
    m = Machine()
    m.load_words(CODE, LOOPER)
    with pytest.raises(FrameBudgetExceeded) as info:
        run_frames(m, CODE, CODE + 3, [0x50], [[0], [0], [1], [0]], [], budget_per_frame=100,
                   fast=fast)
    error = info.value
    assert (error.frame, error.executed, error.p) == (2, 100, 0x0402)
    assert "frame 2" in str(error) and "100 instructions" in str(error) and "0402" in str(error)
    assert m.p == 0x0402 and m.instructions == 2 + 2 + 100     # LDA, BAZ taken; then the loop


@pytest.mark.parametrize("fast", [True, False])
def test_fault_names_the_frame(fast):
    """The input of frame 1 overwrites the code with an undefined word
    (docs/isa.md#fault-causes)."""
    m = Machine()
    m.load_words(CODE, [page0(isa.OP_LDA, 0x50), page0(isa.OP_STA, 0x51)])
    with pytest.raises(MachineFault) as info:
        run_frames(m, CODE, CODE + 2, [CODE + 1], [[page0(isa.OP_STA, 0x51)], [0x2C00]], [],
                   fast=fast)
    assert info.value.frame == 1 and info.value.p == CODE + 1
    assert str(info.value).startswith("frame 1: machine fault at 0401: 2C00 DATA X'2C00'")
    assert m.instructions == 3


@pytest.mark.parametrize("fast", [True, False])
def test_direct_control_handler_inside_a_frame(fast):
    """WD X'42' runs its handler (docs/isa.md#direct-handlers) in the middle of every frame, P
    already past it."""
    m = Machine()
    m.load_words(CODE, [page0(isa.OP_LDA, 0x50), isa.direct_word("WD", HANDLED),
                        page0(isa.OP_STA, 0x51)])
    seen = []

    def handler(mach):
        seen.append((mach.p, int(mach.regs[isa.A])))
        mach.regs[isa.A] = int(mach.regs[isa.A]) * 2
    m.on_direct("WD", HANDLED, handler)
    run = run_frames(m, CODE, CODE + 3, [0x50], [[1], [2], [3]], [0x51],
                     ranges={"code": (CODE, CODE + 2)}, fast=fast)
    assert seen == [(CODE + 2, 1), (CODE + 2, 2), (CODE + 2, 3)]
    assert run.recorded[:, 0].tolist() == [2, 4, 6]
    assert run.counts[:, 0, Counter.INSTRUCTIONS].tolist() == [3, 3, 3]


@pytest.mark.parametrize("after, engine", [(10**12, "fast"), (0, "translate")])
def test_the_fast_flight_is_one_compiled_call(monkeypatch, tmp_path, after, engine):
    """No Python per frame: no handler, one call of the compiled loop - of the interpreter
    (``fast.run_interpreted``), or of the translated code once the machine is past its
    ``translate_after`` instructions."""
    from sigma2 import translate
    monkeypatch.setenv("SIGMA2_TRANSLATE_DIR", str(tmp_path))
    calls = []
    for module, run in ((fast_module, "run_interpreted"), (translate, "run_translated")):
        real = getattr(module, run)

        def counted(m, job, *args, real=real, name=module.__name__):
            calls.append((name, job.frame))
            return real(m, job, *args)
        monkeypatch.setattr(module, run, counted)
    m = Machine(translate_after=after)
    m.load_words(CODE, [page0(isa.OP_LDA, 0x50), page0(isa.OP_ADD, 0x51),
                        page0(isa.OP_STA, 0x51)])
    run = run_frames(m, CODE, CODE + 3, [0x50], np.ones((200, 1), dtype=np.uint16), [0x51])
    assert calls == [(f"sigma2.{engine}", 0)] and run.recorded[-1, 0] == 200


def test_bad_arguments_are_refused_before_running():
    m = Machine()
    m.load_words(CODE, LOOPER)
    good = dict(start=CODE, end=CODE + 3, input_addresses=[0x50], input_words=[[0]],
                record_addresses=[0x50])
    cases = [
        (dict(start="0400"), ArgumentTypeError, "start must be an int"),
        (dict(end=0x10000), ArgumentError, "end 65536"),
        (dict(input_addresses=[0x50, 0x50], input_words=[[0, 0]]), ArgumentError, "twice"),
        (dict(input_words=[0]), ArgumentError, "2 dimensions"),
        (dict(input_words=[[0, 1]]), ArgumentError, "2 columns for 1"),
        (dict(input_words=[[0x10000]]), ArgumentError, "not a 16-bit word"),
        (dict(input_words=[[0.5]]), ArgumentTypeError, "integers"),
        (dict(record_addresses=[70000]), ArgumentError, "outside memory"),
        (dict(ranges={"a": (0x400, 0x410), "b": (0x410, 0x420)}), ArgumentError, "overlap"),
        (dict(ranges={"a": (0x410, 0x400)}), ArgumentError, "before first"),
        (dict(ranges={"other": (0, 1)}), ArgumentError, "other"),
        (dict(ranges={"a": 5}), ArgumentTypeError, "(first, last)"),
        (dict(budget_per_frame=0), ArgumentError, "budget_per_frame"),
    ]
    for change, error, text in cases:
        with pytest.raises(error, match=text.replace("(", r"\(").replace(")", r"\)")):
            run_frames(m, **(good | change))
    assert m.instructions == 0 and m.p == 0
