"""The block translator (``sigma2.translate``, ``blocks.py``, ``codegen.py``;
docs/speed.md#translator: "without changing a single result"): translated flights leave the machine
exactly as the interpreters do - random frame programs with inputs, handlers, faults and budgets
that end inside a block, every instruction's arithmetic over many operands, self-modifying code,
slices that end mid-flight, and the KSS flights themselves; with a per-address profile, the same
``profile`` and ``events`` too."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from helpers.frames import CODE, DATA, fly, page0, words_strategy
from helpers.translated import machine_with
from helpers.words import EDGE, WORD
from sigma2 import Machine, MachineFault, blocks, fast, isa, job, tiers, translate
from sigma2.errors import ArgumentError, ArgumentTypeError
from sigma2.frames import run_frames
from sigma2.state import MAX_BUDGET

OUT = 0x8000            # the operations program's results (X2-based stores)
BASES = 0xA0            # page-zero cells holding X2 bases OUT, OUT + 256, ...
SCRATCH = 0x9F
RCPY = isa.COPY_CODE_BY_NAME["RCPY"]
SHIFT_COUNTS = (0, 1, 2, 7, 15, 16, 17, 30, 31)
"""Fixed counts at the edges of 16 and 32 bits (indexed shifts reach all 32 at random)."""


@pytest.fixture(autouse=True)
def translated(tmp_path, monkeypatch):
    """Every translation of these tests is compiled into tmp_path."""
    monkeypatch.setenv("SIGMA2_TRANSLATE_DIR", str(tmp_path))


def flown(program, how, inputs, words, records, ranges, budget, setup=None, translate_after=0):
    """(error, recorded, counts per range, handler calls, snapshot, profile, events) of the
    flight flown ``how``; the profile and events are None for a machine without them."""
    log = []
    m = machine_with(program, log, translate_after)
    if setup:
        setup(m)
    if how == "translated":
        assert tiers.translates(m)
        how = "fast"
    error, recorded, counts = fly(m, how, CODE + len(program), inputs, words, records, ranges,
                                  budget)
    return error, recorded, counts, log, m.snapshot(), m.profile, m.events


def interpreted(*args):
    """The same flight on the compiled interpreter (``fast.run_interpreted``)."""
    return flown(*args, translate_after=MAX_BUDGET)


def assert_same(ours, theirs):
    assert ours[0] == theirs[0] and ours[3] == theirs[3] and ours[4] == theirs[4]
    for k in (5, 6):                    # the profile and events: both absent or equal
        assert (ours[k] is None) == (theirs[k] is None)
        if theirs[k] is not None:
            np.testing.assert_array_equal(ours[k], theirs[k])
    if theirs[0] is None:
        np.testing.assert_array_equal(ours[1], theirs[1])
        if theirs[2] is not None:
            np.testing.assert_array_equal(ours[2], theirs[2])


@settings(max_examples=60, deadline=None)
@given(program=st.lists(words_strategy(), min_size=1, max_size=24),
       frames=st.integers(1, 8), seed=st.integers(0, 2**32 - 1),
       n_inputs=st.integers(0, 4), budget=st.one_of(st.just(300), st.integers(1, 300)))
def test_translated_agrees_with_the_reference(program, frames, seed, n_inputs, budget):
    """Memory, registers, indicators, counters, recordings, per-range counts, handler calls
    and errors all identical to ``fast=False`` (the reference, ``cpu.py``)."""
    rng = np.random.default_rng(seed)
    inputs = rng.choice(np.arange(DATA, DATA + 16), n_inputs, replace=False)
    words = rng.integers(0, 0x10000, (frames, n_inputs), dtype=np.uint16)
    records = np.arange(DATA, DATA + 4)
    ranges = {"head": (CODE, CODE + 2)}
    assert_same(flown(program, "translated", inputs, words, records, ranges, budget),
                flown(program, "reference", inputs, words, records, ranges, budget))


@settings(max_examples=60, deadline=None)
@given(program=st.lists(words_strategy(), min_size=1, max_size=24),
       frames=st.integers(1, 8), seed=st.integers(0, 2**32 - 1),
       n_inputs=st.integers(0, 4), budget=st.one_of(st.just(300), st.integers(1, 300)),
       after=st.sampled_from([0, 0, 1, 37]))
def test_a_profiled_translation_counts_as_the_interpreters(program, frames, seed, n_inputs,
                                                           budget, after):
    """With a per-address profile (``Machine.enable_profile``), translated from the first
    instruction or from a threshold crossed mid-frame: the profile (every counter of every
    address) and the events (``semantics.EVENTS``) as on the reference (``cpu.py``) and the
    compiled interpreter, and everything else as without it."""
    rng = np.random.default_rng(seed)
    inputs = rng.choice(np.arange(DATA, DATA + 16), n_inputs, replace=False)
    words = rng.integers(0, 0x10000, (frames, n_inputs), dtype=np.uint16)
    flight = (inputs, words, np.arange(DATA, DATA + 4), {"head": (CODE, CODE + 2)}, budget,
              Machine.enable_profile)
    ours = flown(program, "translated" if after == 0 else "fast", *flight, translate_after=after)
    assert_same(ours, flown(program, "reference", *flight))
    assert_same(ours, interpreted(program, "fast", *flight))


class Program:
    """A frame program that stores every result it computes to its own cell (X2-based, from
    OUT on), so that each frame's recording holds them all."""

    def __init__(self):
        self.words: list[int] = []
        self.cells = 0

    def __iadd__(self, words):
        self.words += list(words)
        return self

    def cell(self) -> int:
        """The X2 displacement of a new result cell (X2 is re-based every 256 cells; A is
        kept)."""
        if self.cells % 256 == 0:
            self += [page0(isa.OP_STA, SCRATCH), page0(isa.OP_LDA, BASES + self.cells // 256),
                     isa.copy_word(RCPY, isa.X2, isa.A), page0(isa.OP_LDA, SCRATCH)]
        self.cells += 1
        return (self.cells - 1) % 256

    def store(self, register: int = isa.A) -> None:
        """Store a register (through A, which is then reloaded from DATA)."""
        if register != isa.A:
            self += [isa.copy_word(RCPY, isa.A, register)]
        self += [isa.memory_word(isa.OP_STA, self.cell(), based=True)]

    def indicators(self) -> None:
        """Count C = 1 and OV = 1 in two cells (C first: IM sets C, and OV only on a wrap)."""
        for branch in ("BNC", "BNO"):
            self += [isa.branch_word(branch, 2),
                     isa.memory_word(isa.OP_IM, self.cell(), based=True)]

    def load(self, a=DATA, e=DATA + 1, x1=DATA + 2, t=DATA + 3, lr=DATA + 4) -> None:
        """E, X1, T, L and A from the input cells."""
        for register, cell in ((isa.E, e), (isa.T, t), (isa.L, lr)):
            self += [page0(isa.OP_LDA, cell), isa.copy_word(RCPY, register, isa.A)]
        self += [page0(isa.OP_LDX, x1), page0(isa.OP_LDA, a)]


def operations_program() -> Program:
    """Every shift type at the edge counts and indexed by X1 / X2 / both (random counts),
    every memory-reference operation, every branch condition and all 32 COPY codes over
    several register pairs."""
    prog = Program()
    for kind in isa.SHIFTS:
        for count in SHIFT_COUNTS:
            prog.load()
            prog += [isa.RESET_OV_WORD, isa.shift_word(kind.mnemonic, count)]
            prog.store()
            prog.store(isa.E)
            prog.indicators()
        for x, b in ((True, False), (False, True), (True, True)):
            prog.load()
            prog += [isa.shift_word(kind.mnemonic, 5, x=x, b=b)]
            prog.store()
            prog.store(isa.E)
            prog.indicators()
    for op in (isa.OP_LDA, isa.OP_AND, isa.OP_ADD, isa.OP_SUB, isa.OP_LDX, isa.OP_CP,
               isa.OP_MUL, isa.OP_DIV, isa.OP_IM):
        for operand in range(DATA + 5, DATA + 9):
            prog.load()
            prog += [isa.RESET_OV_WORD, page0(op, operand)]
            for register in (isa.A, isa.E, isa.X1):
                prog.store(register)
            prog.indicators()
    for branch in isa.BRANCHES:
        for a in (DATA, DATA + 9):
            prog.load(a=a)
            prog += [isa.branch_word(branch.mnemonic, 2),
                     isa.memory_word(isa.OP_IM, prog.cell(), based=True)]
            prog.store(isa.X1)
    pairs = ((isa.A, isa.E), (isa.E, isa.A), (isa.T, 0), (isa.L, isa.P), (isa.X1, isa.L))
    for code in range(32):
        for dst, src in pairs:
            for complement in (0, 1):
                prog.load()
                prog += [isa.copy_word(code, dst, src, complement)]
                prog.store(dst)
                prog.indicators()
    return prog


@pytest.mark.slow
def test_every_operation_agrees_with_the_interpreter():
    """The translated code (``semantics.execute`` linked in, each word's fields folded):
    each operation, for every shift type and COPY code, over 300 frames of random operands
    (special values included), gives the interpreter's results and indicators."""
    prog = operations_program()
    rng = np.random.default_rng(1975)
    special = np.array([0, 1, 0x7FFF, 0x8000, 0x8001, 0xFFFF, 2, 0x4000], dtype=np.uint16)
    words = rng.integers(0, 0x10000, (300, 10), dtype=np.uint16)
    words[:64] = special[rng.integers(0, len(special), (64, 10))]
    inputs = np.arange(DATA, DATA + 10)
    records = np.arange(OUT, OUT + prog.cells)
    pages = prog.cells // 256 + 1

    def bases(m):
        m.mem[BASES:BASES + pages] = OUT + 256 * np.arange(pages)

    flight = (prog.words, inputs, words, records, None, 100_000, bases)
    ours = flown(flight[0], "translated", *flight[1:])
    theirs = interpreted(flight[0], "fast", *flight[1:])
    assert ours[0] is None
    assert_same(ours, theirs)


@pytest.mark.parametrize("after", [0, 50_000])
def test_a_profiled_kss_flight_counts_as_the_interpreter(after):
    """A profiled KSS flight (aileron-step, 30 s: what ``kss747 sweep``, ``timing`` and
    ``audit`` fly), translated from the start or from a threshold crossed in frame 64: the
    profile and events of every address (thousands of overflows among them), the counts, the
    words and the memory as on the compiled interpreter."""
    from kss747 import harness
    ours, theirs = (harness.fly("aileron-step", 30.0, profile=True, translate_after=threshold)
                    for threshold in (after, MAX_BUDGET))
    assert (ours.interpreter, theirs.interpreter) == ("translated", "fast")
    assert theirs.events[:, 0].sum() > 1000
    np.testing.assert_array_equal(ours.profile, theirs.profile)
    np.testing.assert_array_equal(ours.events, theirs.events)
    np.testing.assert_array_equal(ours.counts, theirs.counts)
    np.testing.assert_array_equal(ours.memory, theirs.memory)
    for name in theirs.words:
        np.testing.assert_array_equal(ours.words[name], theirs.words[name])


def test_a_profiled_kss_flight_counts_as_the_reference():
    """A profiled KSS flight of 2 s translated from its first instruction: the profile and
    events as ``cpu.py`` counts them."""
    from kss747 import harness
    ours = harness.fly("aileron-step", 2.0, profile=True, translate_after=0)
    theirs = harness.fly("aileron-step", 2.0, profile=True, fast=False)
    assert ours.interpreter == "translated" and theirs.events[:, 0].sum() > 0
    np.testing.assert_array_equal(ours.profile, theirs.profile)
    np.testing.assert_array_equal(ours.events, theirs.events)
    np.testing.assert_array_equal(ours.memory, theirs.memory)


@pytest.mark.parametrize("after", [0, 50_000])
def test_the_kss_flight_is_the_interpreters(after):
    """A KSS flight (aileron-step, 30 s), translated from the start or from a threshold
    crossed in frame 64: every frame's words, counts per range and the final memory as on the
    compiled interpreter."""
    from kss747 import harness
    flights = [harness.fly("aileron-step", 30.0, translate_after=threshold)
               for threshold in (after, MAX_BUDGET)]
    ours, theirs = flights
    np.testing.assert_array_equal(ours.counts, theirs.counts)
    np.testing.assert_array_equal(ours.memory, theirs.memory)
    for name in theirs.words:
        np.testing.assert_array_equal(ours.words[name], theirs.words[name])


@settings(max_examples=60, deadline=None)
@given(words=st.lists(WORD, min_size=1, max_size=40), at=st.integers(0, 0xFFFF),
       regs=st.lists(st.one_of(st.integers(0, 0xFFFF), EDGE), min_size=7, max_size=7),
       ov=st.integers(0, 1), c=st.integers(0, 1),
       until_offset=st.one_of(st.none(), st.integers(0, 50)),
       budget=st.one_of(st.none(), st.integers(0, 300)), profiled=st.booleans())
def test_machine_run_translated_agrees_with_the_reference(words, at, regs, ov, c,
                                                         until_offset, budget, profiled):
    """``Machine.run(fast=True)`` goes through the translator too (``tiers.drive``):
    stop reason, fault, memory, registers, indicators, counters and handler calls (which
    change A) as on the reference, with breakpoints and budgets anywhere; with a profile,
    its profile and events too."""
    until = None if until_offset is None else (at + until_offset) & 0xFFFF
    results = []
    for fast_path in (False, True):
        log = []
        m = Machine(translate_after=0)
        for k, w in enumerate(words):
            m.mem[(at + k) % 65536] = w
        m.regs[1:] = regs
        m.p, m.ov, m.c = at, ov, c
        if profiled:
            m.enable_profile()

        def handler(mach):
            log.append((mach.p, int(mach.regs[isa.A])))
            mach.regs[isa.A] = (int(mach.regs[isa.A]) + 0x42) & 0xFFFF
        m.on_direct("WD", 0x42, handler)
        try:
            reason, error = m.run(until=until, max_instructions=budget or 500,
                                  fast=fast_path), None
        except MachineFault as fault:
            reason, error = None, (fault.p, fault.word, fault.text, fault.reason)
        results.append((reason, error, log, m.snapshot(),
                        None if m.profile is None else (m.profile.tobytes(), m.events.tobytes())))
    assert results[0] == results[1]


def test_a_store_into_its_own_block_is_seen(monkeypatch):
    """Self-modifying code (docs/isa.md#fetch-from-memory: each word is fetched when executed): a
    block that overwrites its own next word executes the new word, on every frame, as the
    reference."""
    program = [page0(isa.OP_LDA, DATA), isa.memory_word(isa.OP_STA, 2, relative=True),
               isa.RESET_OV_WORD, page0(isa.OP_ADD, DATA + 1), page0(isa.OP_STA, DATA + 2)]
    inputs = np.array([DATA])
    words = np.array([[page0(isa.OP_LDA, DATA + 3)], [page0(isa.OP_SUB, DATA + 1)],
                      [isa.shift_word("SALS", 1)], [isa.RESET_OV_WORD]], dtype=np.uint16)
    ours = flown(program, "translated", inputs, words, [DATA + 2], None, 100)
    assert ours[0] is None
    assert_same(ours, flown(program, "reference", inputs, words, [DATA + 2], None, 100))


def test_a_store_into_another_block_and_an_input_into_code(monkeypatch):
    """A computed store (X1-indexed) into a later block's word, and an input word written into
    the code before each frame: the changed blocks run their new words."""
    target = CODE + 6
    program = [page0(isa.OP_LDX, DATA + 1), page0(isa.OP_LDA, DATA),
               isa.memory_word(isa.OP_STA, 0, indexed=True), isa.branch_word("BNO", 2),
               isa.RESET_OV_WORD, page0(isa.OP_LDA, DATA + 2), page0(isa.OP_ADD, DATA + 3),
               page0(isa.OP_STA, DATA + 4)]
    inputs = np.array([DATA, DATA + 1, CODE + 5])
    rows = [[page0(isa.OP_SUB, DATA + 3), target, page0(isa.OP_LDA, DATA + 3)],
            [page0(isa.OP_ADD, DATA + 3), target, page0(isa.OP_LDA, DATA + 2)],
            [page0(isa.OP_ADD, DATA + 3), DATA + 9, page0(isa.OP_LDA, DATA + 2)]] * 3
    words = np.array(rows, dtype=np.uint16)
    ours = flown(program, "translated", inputs, words, [DATA + 4, DATA + 9], None, 100)
    assert ours[0] is None
    assert_same(ours, flown(program, "reference", inputs, words, [DATA + 4, DATA + 9], None,
                            100))


def test_slices_end_mid_flight_and_resume_exactly():
    """Slices of 7 instructions (Ctrl-C is checked between two) end inside blocks and frames
    and leave the flight exactly as one call does."""
    program = [page0(isa.OP_LDA, DATA), page0(isa.OP_ADD, DATA + 1), isa.shift_word("SALD", 2),
               page0(isa.OP_MUL, DATA + 2), page0(isa.OP_STA, DATA + 3),
               page0(isa.OP_IM, DATA + 4)]
    words = np.arange(40, dtype=np.uint16).reshape(40, 1) * 977
    results = []
    for size in (7, None):
        m = machine_with(program, [])
        recorded = np.zeros((40, 1), dtype=np.uint16)
        counts = np.zeros((40, 1, 5), dtype=np.int64)
        flight = job.flight(m, CODE, CODE + 6, np.array([DATA]), words, np.array([DATA + 3]),
                            recorded, np.zeros(65536, dtype=np.int64), counts, 100)
        while True:
            status = translate.run_translated(m, flight, *([size] if size else []))
            if status != job.STATUS_SLICE:
                break
        results.append((status, m.snapshot(), recorded, counts))
    assert results[0][0] == results[1][0] == job.STATUS_DONE
    assert results[0][1] == results[1][1]
    np.testing.assert_array_equal(results[0][2], results[1][2])
    np.testing.assert_array_equal(results[0][3], results[1][3])


def test_discovery_cuts_blocks_where_the_machine_can_enter():
    """Blocks start at the start, the end address, branch targets, words after a jump and
    range boundaries; they end at transfers; an escape word belongs to none."""
    m = Machine()
    program = [page0(isa.OP_LDA, DATA), isa.branch_word("BNO", 3), page0(isa.OP_ADD, DATA),
               isa.direct_word("WD", 0x42), page0(isa.OP_STA, DATA), page0(isa.OP_LDA, DATA)]
    m.load_words(CODE, program)
    slot_of = np.zeros(65536, dtype=np.int64)
    slot_of[CODE + 5:] = 1
    runs = blocks.discover(blocks.Code(m.mem), CODE, CODE + 6, slot_of)
    assert runs == [[CODE, CODE + 1], [CODE + 2], [CODE + 4], [CODE + 5]]


def test_the_tier_is_the_machines_own_count(monkeypatch):
    """A machine runs translated once it has executed its ``translate_after`` instructions,
    with a per-address profile too, never with less than 64K words; an interpreted call stops at
    the threshold (the caller goes on translated). The policy is the machine's own: another
    machine keeps the default, and a bad value is refused."""
    m = Machine(translate_after=1000)
    m.load_words(CODE, [isa.RESET_OV_WORD, isa.memory_word(isa.OP_B, -1, relative=True)])
    m.p = CODE
    calls = []
    for module, run in ((fast, "run_interpreted"), (translate, "run_translated")):
        real = getattr(module, run)
        monkeypatch.setattr(module, run, lambda *a, real=real, name=module.__name__,
                            **k: calls.append(name) or real(*a, **k))
    assert not tiers.translates(m)
    m.run(max_instructions=1500)
    assert calls == ["sigma2.fast", "sigma2.translate"] and m.instructions == 1500
    assert tiers.translates(m) and tiers.ran_translated(m)
    m.translate_after = MAX_BUDGET
    assert not tiers.translates(m) and not tiers.ran_translated(m)
    m.translate_after = 1500
    assert tiers.translates(m) and not tiers.ran_translated(m)
    assert Machine().translate_after == 2_000_000
    for bad, error in ((-1, ArgumentError), (1.0, ArgumentTypeError), (None, ArgumentTypeError)):
        with pytest.raises(error, match="translate_after"):
            m.translate_after = bad
        with pytest.raises(error, match="translate_after"):
            Machine(translate_after=bad)
    assert m.translate_after == 1500
    m.enable_profile()
    assert tiers.translates(m)
    small = Machine(memory_words=4096)
    small.counts[0] = 10**6
    assert not tiers.translates(small)


def test_a_profiled_translation_is_other_code(tmp_path, monkeypatch):
    """The same code flown without, then with, then again without a profile: the profiled
    flight is its own translation (another key, another object file in the cache), which
    counts as the interpreter does, and the unprofiled one is taken again as it was."""
    program = [page0(isa.OP_LDA, DATA), page0(isa.OP_ADD, DATA + 1), isa.shift_word("SALS", 3),
               page0(isa.OP_STA, DATA + 2), isa.RESET_OV_WORD]
    monkeypatch.setattr(translate, "_TRANSLATIONS", type(translate._TRANSLATIONS)())
    monkeypatch.setattr(translate, "_LAST", type(translate._LAST)())
    words = (np.arange(6, dtype=np.uint16) * 0x2F01).reshape(6, 1)
    flight = (np.array([DATA]), words, [DATA + 2], None, 100)
    plain = flown(program, "translated", *flight)
    objects = sorted(tmp_path.glob("blocks-*.o"))
    assert len(objects) == 1 and plain[5] is None
    profiled = flown(program, "translated", *flight, Machine.enable_profile)
    assert len(sorted(tmp_path.glob("blocks-*.o"))) == 2 and len(translate._TRANSLATIONS) == 2
    assert profiled[6][:, 0].sum() > 0
    assert_same(profiled, interpreted(program, "fast", *flight, Machine.enable_profile))
    assert_same(flown(program, "translated", *flight), plain)
    assert len(translate._TRANSLATIONS) == 2


def test_code_rewritten_between_flights_is_seen():
    """Python rewrites a word of the code between two flights of one machine (the kept
    translation no longer holds): the second flight runs the new word, as the reference."""
    program = [page0(isa.OP_LDA, DATA), page0(isa.OP_ADD, DATA + 1),
               page0(isa.OP_STA, DATA + 2)]
    results = []
    for fast_path in (True, False):
        m = machine_with(program, [])
        for word in (page0(isa.OP_ADD, DATA + 1), page0(isa.OP_SUB, DATA + 3)):
            m.mem[CODE + 1] = word
            run = run_frames(m, CODE, CODE + 3, [DATA], np.arange(5).reshape(5, 1),
                             [DATA + 2], fast=fast_path)
            results.append(run.recorded)
        results.append(m.snapshot())
    assert results[2] == results[5]
    for ours, theirs in zip(results[:2], results[3:5]):
        np.testing.assert_array_equal(ours, theirs)
    assert not np.array_equal(results[0], results[1])


def test_translations_are_kept_least_recently_used_first(monkeypatch):
    """A process keeps ``KEPT`` translations; one dropped and flown again is loaded anew
    (an execution engine owns its target machine: dropping one must not break another)."""
    monkeypatch.setattr(translate, "KEPT", 1)
    monkeypatch.setattr(translate, "_TRANSLATIONS", translate.OrderedDict())
    monkeypatch.setattr(translate, "_LAST", translate.OrderedDict())
    programs = [[page0(isa.OP_LDA, DATA), page0(op, DATA + 1), page0(isa.OP_STA, DATA + 2)]
                for op in (isa.OP_ADD, isa.OP_SUB, isa.OP_AND, isa.OP_ADD)]
    for program in programs:
        m = machine_with(program, [])
        run = run_frames(m, CODE, CODE + 3, [DATA], np.arange(4).reshape(4, 1), [DATA + 2])
        expected = machine_with(program, [])
        reference = run_frames(expected, CODE, CODE + 3, [DATA], np.arange(4).reshape(4, 1),
                               [DATA + 2], fast=False)
        np.testing.assert_array_equal(run.recorded, reference.recorded)
        assert len(translate._TRANSLATIONS) == 1
