"""fast.py never runs stale code.

- Its on-disk numba cache: the stamp covers the kernels compiled into the loop (alu.py,
  semantics.py, predecode.py, isa.py, jit.py) and the layouts it reads (job.py, state.py), not
  only fast.py itself (``jit.StampedLocator``); so do those of blocks.py and translate.py,
  which compile that code in.
- Its decode cache: self-modifying code (docs/isa.md#fetch-from-memory: an instruction is fetched
from memory when it
  executes) through ``Machine.run`` and ``frames.run_frames``, on both interpreters, with the
  results worked out by hand.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from sigma2 import Machine, alu, fast, isa, jit
from sigma2.frames import run_frames


class Inner:
    """A stand-in for numba's own locator: a fixed stamp for fast.py."""

    def get_source_stamp(self):
        return "fast.py stamp"


def test_the_stamp_changes_with_a_kernel_source(tmp_path):
    kernel = tmp_path / "alu.py"
    kernel.write_text("def divide(): pass\n")
    locator = jit.StampedLocator(Inner(), (kernel, Path(isa.__file__)))
    before = locator.get_source_stamp()
    kernel.write_text("def divide(): return 1\n")
    after = locator.get_source_stamp()
    assert before[0] == after[0] == "fast.py stamp" and before != after


def test_the_locator_serves_the_compiled_files_and_covers_what_they_compile_in():
    """fast.py's loop compiles the kernels in (alu.py, semantics.py, predecode.py, isa.py and
    jit.py, which registers them) and reads job.py's and state.py's layouts; blocks.py's
    decoder the kernels; the translator's driver fast.py's loop and codegen.py's layout."""
    from sigma2 import blocks, translate
    sources = {path.name: {p.name for p in paths}
               for path, paths in jit.StampedLocator.SOURCES.items()}
    kernels = {"alu.py", "isa.py", "predecode.py", "semantics.py", "jit.py"}
    assert sources["fast.py"] == kernels | {"job.py", "state.py"}
    assert sources["blocks.py"] == kernels
    assert sources["translate.py"] == kernels | {"fast.py", "codegen.py", "job.py", "state.py"}
    assert jit.StampedLocator in jit.CACHE_IMPL._locator_classes
    assert jit.StampedLocator.from_function(alu.add16, alu.__file__) is None
    for function, file in ((fast.LOOPS[False].py_func, fast.__file__),
                           (blocks._entries.py_func, blocks.__file__),
                           (translate._fly.py_func, translate.__file__)):
        locator = jit.StampedLocator.from_function(function, file)
        assert locator is not None and Path(locator.get_cache_path()).is_dir()


# ---------------------------------------------------------------- the decode cache
CODE = 0x0400
LDA, ADD, STA, IM, B = isa.OP_LDA, isa.OP_ADD, isa.OP_STA, isa.OP_IM, isa.OP_B


def page0(op: int, address: int) -> int:
    return isa.memory_word(op, address)


def rel(op: int, disp: int) -> int:
    return isa.memory_word(op, disp, relative=True)


def both(build, run):
    """Run a fresh machine from ``build()`` on each interpreter; return both machines after
    checking they agree on the whole state."""
    machines = []
    for use_fast in (False, True):
        m = build()
        run(m, use_fast)
        machines.append(m)
    reference, compiled = machines
    assert reference.snapshot() == compiled.snapshot()
    return compiled


def im_walker() -> Machine:
    """``LDA X'60'`` / ``ADD X'70'`` / ``STA X'70'`` / ``IM $-3`` / ``B $-4``: IM adds 1 to the
    LDA word itself, so pass k loads X'60' + k (IM is a 16-bit add, docs/isa.md#im)."""
    m = Machine()
    m.load_words(CODE, [page0(LDA, 0x60), page0(ADD, 0x70), page0(STA, 0x70), rel(IM, -3),
                        rel(B, -4)])
    m.load_words(0x60, [1, 2, 4, 8, 16, 32])
    m.p = CODE
    return m


def test_im_into_an_executed_instruction_takes_effect_on_the_next_pass():
    m = both(im_walker, lambda m, f: m.run(max_instructions=5 * 6, fast=f))
    assert int(m.mem[0x70]) == 1 + 2 + 4 + 8 + 16 + 32       # not 6 x 1 (a stale LDA X'60')
    assert int(m.mem[CODE]) == page0(LDA, 0x66)


def test_sta_into_the_next_instruction():
    """``LDA X'50'`` / ``STA $+1`` / (word replaced by X'50': ``LDA X'61'``) / ``B $``."""
    def build():
        m = Machine()
        m.load_words(CODE, [page0(LDA, 0x50), rel(STA, 1), page0(LDA, 0x60), rel(B, 0)])
        m.mem[0x50], m.mem[0x60], m.mem[0x61] = page0(LDA, 0x61), 0x1111, 0x2222
        return m

    def run(m, use_fast):
        m.p = CODE
        m.run(max_instructions=4, fast=use_fast)        # decodes LDA X'60' at CODE + 2 first
        m.p = CODE
        m.mem[CODE + 2] = page0(LDA, 0x60)
        m.run(until=CODE + 3, max_instructions=10, fast=use_fast)

    m = both(build, run)
    assert m.register("A") == 0x2222 and int(m.mem[CODE + 2]) == page0(LDA, 0x61)


def test_python_writes_between_runs_are_seen():
    def run(m, use_fast):
        m.p = CODE
        m.run(max_instructions=1, fast=use_fast)        # LDA X'60'
        m.mem[CODE] = page0(LDA, 0x61)
        m.p = CODE
        m.run(max_instructions=1, fast=use_fast)

    m = both(im_walker, run)
    assert m.register("A") == 2


def test_a_handler_that_rewrites_code():
    """A direct-control handler (run by Python, handed back by the compiled loop) patches the
    instruction after its WD; the loop resumes and must execute the patched word."""
    def build():
        m = Machine()
        m.load_words(CODE, [isa.direct_word("WD", 0x42), page0(LDA, 0x60), rel(B, 0)])
        m.load_words(0x60, [7, 9])
        m.on_direct("WD", 0x42, lambda mach: mach.mem.__setitem__(CODE + 1, page0(LDA, 0x61)))
        return m

    def run(m, use_fast):
        m.p = CODE + 1
        m.run(max_instructions=1, fast=use_fast)        # LDA X'60' decoded at CODE + 1
        m.p = CODE
        m.run(until=CODE + 2, max_instructions=10, fast=use_fast)

    m = both(build, run)
    assert m.register("A") == 9


def test_frames_see_code_written_as_inputs_and_by_the_program():
    """run_frames writes the input words before each frame; here the input address is an
    instruction (``LDA X'60'+k`` in frame k), and the program's own IM walks a second one."""
    inputs = np.array([[page0(LDA, 0x60 + k)] for k in range(5)], dtype=np.uint16)
    program = [page0(LDA, 0x60), page0(ADD, 0x68), page0(STA, 0x70), rel(IM, -2), rel(B, 0)]

    def build():
        m = Machine()
        m.load_words(CODE, program)
        m.load_words(0x60, [10, 20, 30, 40, 50])
        m.load_words(0x68, [1, 2, 3, 4, 5])
        return m

    runs = []
    for use_fast in (False, True):
        m = build()
        run_frames(m, CODE, CODE + 4, [CODE], inputs[:1], [0x70], fast=use_fast)  # warm
        m = build()
        runs.append((run_frames(m, CODE, CODE + 4, [CODE], inputs, [0x70], fast=use_fast), m))
    (ref, ref_m), (compiled, fast_m) = runs
    assert ref_m.snapshot() == fast_m.snapshot()
    np.testing.assert_array_equal(ref.counts, compiled.counts)
    # frame k: LDA X'60'+k (the input), ADD X'68'+k (IM'd once per frame) -> 10(k+1) + (k+1)
    assert compiled.recorded[:, 0].tolist() == [11 * (k + 1) for k in range(5)]


# ---------------------------------------------------------------- slices
@pytest.mark.parametrize("slice_size", [1, 777, 5_000])
def test_a_flight_cut_into_slices_is_the_same_flight(monkeypatch, slice_size):
    """The compiled loop returns every fast.SLICE instructions (docs/reliability.md#interrupts) and
    resumes where it stopped: 60 KSS frames (about 780 instructions each, inputs moving) give the
    same recordings, counts per section and frame, and machine state with slices of 1, 777 (which
    end inside frames) and 5,000 instructions as in one call."""
    from kss747 import harness
    from kss747 import variables as V
    image = harness.build_image()
    addresses, words = harness.input_words("aileron-step", 3.0)
    outputs = [V.symbol_address(symbol, image.symbols) for symbol in V.RECORDED]

    def flight():
        m = Machine()
        m.mem[:] = image.memory
        run = run_frames(m, harness.FRAME_START, harness.FRAME_END, addresses, words,
                         outputs, ranges=image.sections)
        return run, m

    whole, whole_m = flight()
    calls = []
    real = fast.run_interpreted
    monkeypatch.setattr(fast, "SLICE", slice_size)
    monkeypatch.setattr(fast, "run_interpreted", lambda *a, **k: calls.append(1) or real(*a, **k))
    sliced, sliced_m = flight()
    assert len(calls) >= whole_m.instructions // slice_size
    np.testing.assert_array_equal(whole.recorded, sliced.recorded)
    np.testing.assert_array_equal(whole.counts, sliced.counts)
    assert whole_m.snapshot() == sliced_m.snapshot()


# ---------------------------------------------------------------- the KSS frame loop, both ways
@pytest.mark.slow
@pytest.mark.parametrize("inputs", ["liftoff", "random"])
def test_300_kss_frames_agree_on_both_interpreters(inputs):
    """Speed changed nothing (docs/speed.md#same-results): 300 frames of the KSS image through
    run_frames, with the inputs of the liftoff scenario (ground roll, rotation, lift-off: discretes
    change) or random words in every input but ACTFLG04 (so that the programs run), give the same
    recordings, counts per section and frame, and machine state on both interpreters."""
    from kss747 import harness
    from kss747 import variables as V
    image = harness.build_image()
    addresses, words = harness.input_words("liftoff", 15.0)
    if inputs == "random":
        words = np.random.default_rng(1975).integers(0, 0x10000, words.shape, dtype=np.uint16)
        words[:, list(V.INPUTS).index("ACTFLG04")] = 0
    outputs = [V.symbol_address(symbol, image.symbols) for symbol in V.RECORDED]
    runs = []
    for use_fast in (True, False):
        m = Machine()
        m.mem[:] = image.memory
        runs.append((run_frames(m, harness.FRAME_START, harness.FRAME_END, addresses, words,
                                outputs, ranges=image.sections, fast=use_fast), m))
    (compiled, fast_m), (reference, ref_m) = runs
    assert compiled.frames == 300 and fast_m.instructions > 300 * 700
    np.testing.assert_array_equal(compiled.recorded, reference.recorded)
    np.testing.assert_array_equal(compiled.counts, reference.counts)
    assert fast_m.snapshot() == ref_m.snapshot()
