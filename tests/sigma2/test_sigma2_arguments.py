"""The public Python API refuses bad arguments with one error family
(docs/reliability.md#api-arguments).

Rule (docs/machine.md#arguments-and-errors-the-python-api, ``sigma2.checks``): a word is an int
0..65535, an address an int inside memory, a count an int in its range; a bool, a float or a str is
never an int; anything else raises ``ArgumentTypeError`` (a ``TypeError``) or ``ArgumentError`` (a
``ValueError``), both ``Sigma2Error``s, before the machine state changes. The hypothesis tests feed
arbitrary Python values to every public entry point and demand a result or a ``Sigma2Error``, never
another exception, never a hang.
"""
import math
import pathlib

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from sigma2 import Machine, isa
from sigma2.asm import assemble_file, assemble_lines, check, load_xrefs
from sigma2.asm.linker import link
from sigma2.asm.listing import listing_text
from sigma2.errors import ArgumentError, ArgumentTypeError, Sigma2Error
from sigma2.files import read_input
from sigma2.frames import run_frames
from sigma2.state import N_COUNTERS, Counts, Snapshot, StopReason
from sigma2.timing import DEFAULT_TIMING, TimingModel, range_microseconds

LOOP = isa.memory_word(isa.OP_B, 0, relative=True)        # B $ (docs/isa.md#p-relative: P-relative)
MEMORY = 64


def looping_machine() -> Machine:
    m = Machine(memory_words=MEMORY)
    m.load_words(0, [LOOP])
    return m


# ---------------------------------------------- the reproducers (docs/reliability.md#api-arguments)
def test_memory_words_must_be_an_int():
    with pytest.raises(ArgumentTypeError, match=r"memory_words must be an int, not 2\.5"):
        Machine(2.5)
    with pytest.raises(ArgumentTypeError):
        Machine(True)
    with pytest.raises(ArgumentError, match=r"memory_words must be 1\.\.65536, not 65537"):
        Machine(65537)


def test_p_must_be_a_word():
    m = Machine()
    with pytest.raises(ArgumentTypeError, match=r"p must be an int 0\.\.65535.*1\.5"):
        m.p = 1.5
    with pytest.raises(ArgumentError, match="p must be an int 0..65535"):
        m.p = 0x10000
    assert m.p == 0
    m.p = np.uint16(0x1234)
    assert m.p == 0x1234


def test_restore_takes_only_a_snapshot():
    m = Machine()
    with pytest.raises(ArgumentTypeError, match=r"restore\(\) argument must be a Snapshot, "
                                                r"not \{\} \(dict\)"):
        m.restore({})


def test_restore_names_the_memory_size_mismatch():
    small = Machine(memory_words=256)
    with pytest.raises(ArgumentError, match="a snapshot of 256 words does not fit a machine of "
                                            "65536 words"):
        Machine().restore(small.snapshot())


def test_restore_refuses_a_hand_made_snapshot_out_of_range():
    m = Machine(memory_words=4)
    good = m.snapshot()
    bad_mem = Snapshot(np.array([0, 70000, 0, 0]), good.regs, good.flags, good.counts)
    with pytest.raises(ArgumentError, match=r"snapshot mem\[1\] must be an int 0\.\.65535"):
        m.restore(bad_mem)
    with pytest.raises(ArgumentError, match="Z is always 0"):
        m.restore(Snapshot(good.mem, np.array([1, 0, 0, 0, 0, 0, 0, 0]), good.flags,
                           good.counts))
    with pytest.raises(ArgumentError, match="snapshot flag OV must be 0 or 1"):
        m.restore(Snapshot(good.mem, good.regs, np.array([2, 0]), good.counts))
    with pytest.raises(ArgumentError, match=f"must hold {N_COUNTERS} counters"):
        m.restore(Snapshot(good.mem, good.regs, good.flags, np.zeros(3, dtype=np.int64)))
    assert m.snapshot() == good


def test_assemble_lines_refuses_a_line_that_is_not_a_str():
    with pytest.raises(ArgumentTypeError, match=r"line 1 must be a str, not None"):
        assemble_lines([None], "x.asm")
    with pytest.raises(ArgumentTypeError, match="lines must be a list of str"):
        assemble_lines("         END", "x.asm")          # a str would be read char by char


def test_assemble_file_refuses_a_path_of_the_wrong_type():
    with pytest.raises(ArgumentTypeError, match=r"path must be a path \(str or os.PathLike\)"):
        assemble_file(5)
    with pytest.raises(ArgumentError, match="holds a NUL character"):
        assemble_file("ok\0.asm")


def test_an_xref_line_naming_no_possible_file_is_a_located_error():
    """A NUL cannot come from a source file, but can from lines given by a caller."""
    a = assemble_lines(["*#XREF a\0b", "         END"], "x.asm")
    assert [(e.line, "NUL" in e.message) for e in a.errors] == [(1, True)]


def test_assemble_file_takes_a_pathlike(tmp_path):
    source = tmp_path / "ok.asm"
    source.write_text("         LDA  1\n         END\n")
    assembly = check(assemble_file(source))
    assert [w.word for w in assembly.words] == [0x0001 | (isa.OP_LDA << 12)]


def test_load_words_refuses_words_out_of_range_instead_of_wrapping():
    m = Machine()
    with pytest.raises(ArgumentError, match=r"words\[0\] must be an int 0\.\.65535 "
                                            r"\(0\.\.FFFF\), not 70000"):
        m.load_words(0, [70000])
    assert m.mem[0] == 0                                   # not 70000 mod 2^16 = 4464
    with pytest.raises(ArgumentError, match=r"words\[1\] must be an int 0\.\.65535"):
        m.load_words(0, [1, -1])                           # no two's complement either
    with pytest.raises(ArgumentTypeError, match=r"words\[0\] must be an int"):
        m.load_words(0, [1.0])
    with pytest.raises(ArgumentError, match=r"words\[0\] must be an int 0\.\.65535"):
        m.load_words(0, np.array([70000]))
    with pytest.raises(ArgumentError, match="3 words from FFFE do not fit in memory"):
        m.load_words(0xFFFE, [1, 2, 3])
    assert not m.mem.any()


def test_set_register_refuses_what_the_raw_array_refuses():
    m = Machine()
    for value in (2**40, 70000, -1):
        with pytest.raises(OverflowError):
            m.regs[isa.A] = value                          # numpy's own rule for the array
        with pytest.raises(ArgumentError, match=f"register A must be an int 0..65535.*{value}"):
            m.set_register("A", value)
    assert m.register("A") == 0                            # not 2**40 mod 2^16 = 0 by luck
    with pytest.raises(ArgumentTypeError):
        m.set_register("A", 1.5)
    with pytest.raises(ArgumentError, match="no register 'Q'"):
        m.set_register("Q", 1)
    with pytest.raises(ArgumentTypeError, match="register must be a str"):
        m.register(7)
    with pytest.raises(ArgumentError, match="Z is always 0"):
        m.set_register("Z", 1)
    m.set_register("x2", 0xFFFF)
    assert m.register("B") == 0xFFFF


def test_run_budget_must_be_an_int():
    m = looping_machine()
    with pytest.raises(ArgumentTypeError, match=r"max_instructions must be an int, not 1\.5"):
        m.run(max_instructions=1.5, fast=False)
    with pytest.raises(ArgumentTypeError):
        m.run(max_instructions=True, fast=False)
    assert m.instructions == 0
    assert m.run(max_instructions=np.int64(2), fast=False) is StopReason.BUDGET
    assert m.instructions == 2


def test_run_breakpoint_must_be_an_int_address():
    m = looping_machine()
    with pytest.raises(ArgumentTypeError, match=r"until must be an int address, not 1\.5"):
        m.run(until=1.5, max_instructions=10, fast=False)
    with pytest.raises(ArgumentTypeError):
        m.run(until=True, max_instructions=10, fast=False)
    with pytest.raises(ArgumentError, match="until 65536 is not an address 0..FFFF"):
        m.run(until=0x10000, max_instructions=10, fast=False)
    with pytest.raises(ArgumentTypeError, match="fast must be True or False"):
        m.run(max_instructions=10, fast="no")
    with pytest.raises(ArgumentTypeError, match="on_step must be callable"):
        m.run(max_instructions=10, fast=False, on_step=5)
    assert m.instructions == 0


def test_indicators_and_direct_codes():
    m = Machine()
    with pytest.raises(ArgumentError, match="ov must be 0 or 1, not 2"):
        m.ov = 2
    with pytest.raises(ArgumentTypeError):
        m.c = "1"
    m.ov, m.c = True, np.int64(1)
    assert (m.ov, m.c) == (1, 1)
    with pytest.raises(ArgumentTypeError, match="code must be an int"):
        m.on_direct("WD", "42", lambda machine: None)
    with pytest.raises(ArgumentError, match="op must be 'RD' or 'WD'"):
        m.on_direct("XD", 0x42, lambda machine: None)
    with pytest.raises(ArgumentTypeError, match="handler must be callable"):
        m.on_direct("WD", 0x42, None)
    with pytest.raises(ArgumentTypeError, match="timing must be a TimingModel"):
        m.timing = 0.9


def test_timing_parameters_are_finite_and_not_negative():
    with pytest.raises(ArgumentError, match="cycle_us must be finite and >= 0, not nan"):
        TimingModel(cycle_us=math.nan)
    with pytest.raises(ArgumentError, match="mul_extra_us must be finite"):
        TimingModel(mul_extra_us=-1)
    with pytest.raises(ArgumentTypeError, match="div_extra_us must be a number"):
        TimingModel(div_extra_us="11.7")
    with pytest.raises(ArgumentError, match=f"counts must hold {N_COUNTERS} counters"):
        DEFAULT_TIMING.microseconds([1, 2])
    profile = np.zeros((16, N_COUNTERS), dtype=np.int64)
    with pytest.raises(ArgumentError, match="last 0002 is before first 0003"):
        range_microseconds(profile, 3, 2)


def test_disassemble_refuses_what_is_not_a_word():
    from sigma2.disasm import disassemble
    with pytest.raises(ArgumentError, match="word must be an int 0..65535"):
        disassemble(0x10000 | isa.direct_word("RD", 0x70))    # was read as RD X'70'
    with pytest.raises(ArgumentTypeError):
        disassemble(1.5)


def test_run_frames_refuses_ragged_inputs():
    m = looping_machine()
    with pytest.raises(ArgumentTypeError, match="input_words must be a 2-D array of ints"):
        run_frames(m, 0, 1, [5], [[1], [1, 2]], [], budget_per_frame=10)
    with pytest.raises(ArgumentTypeError, match="fast must be True or False"):
        run_frames(m, 0, 1, [5], [[1]], [], budget_per_frame=10, fast=None)


def test_link_inputs():
    with pytest.raises(ArgumentTypeError, match="modules must be a list of Modules"):
        link(None, {})
    with pytest.raises(ArgumentTypeError, match="a module must be a Module"):
        link(["x"], {})
    with pytest.raises(ArgumentTypeError, match="placements must be a dict"):
        link([], [("K", 0x400)])
    with pytest.raises(ArgumentError, match="placement K 70000 is not an address"):
        link([], {"K": 70000})
    with pytest.raises(ArgumentTypeError, match="memory_words must be an int"):
        link([], {}, memory_words=1.5)
    with pytest.raises(ArgumentTypeError, match="paths must be a list of paths"):
        load_xrefs("x.asm")


# --------------------------------------------------- more edges (docs/reliability.md#api-arguments)
@pytest.mark.parametrize("call, error, message", [
    (lambda: isa.memory_word(1.5, 0), ArgumentTypeError, r"op must be an int, not 1\.5"),
    (lambda: isa.memory_word(99, 0), ArgumentError, "op must be 0..15, not 99"),  # was 62000
    (lambda: isa.memory_word(isa.OP_B, "a"), ArgumentTypeError, "displacement must be an int"),
    (lambda: isa.memory_word(isa.OP_B, 999, relative=True), ArgumentError,
     "P-relative displacement must be -256..255"),
    (lambda: isa.branch_word("XX", 0), ArgumentError, "no branch mnemonic 'XX'"),   # KeyError
    (lambda: isa.branch_word("BAN", 1.5), ArgumentTypeError, "branch displacement"),
    (lambda: isa.shift_word("ZZ", 1), ArgumentError, "no shift mnemonic 'ZZ'"),     # KeyError
    (lambda: isa.shift_word("SALD", None), ArgumentTypeError, "shift count must be an int"),
    (lambda: isa.direct_word("RD", None), ArgumentTypeError, "direct-control code"),
    (lambda: isa.direct_word(None, 0), ArgumentTypeError, "direct-control mnemonic"),
    (lambda: isa.copy_word(99, 0, 0), ArgumentError, "COPY code must be 0..31"),    # was 7180
    (lambda: isa.copy_word(0, 9, 0), ArgumentError, "dst must be 0..7, not 9"),     # was 7090
    (lambda: isa.copy_word(0, 0, "a"), ArgumentTypeError, "src must be an int"),
    (lambda: isa.smp_word(9, 9), ArgumentError, "SMP register must be 0..7"),
])
def test_the_encoders_check_their_fields(call, error, message):
    """The isa encoders raised KeyError / TypeError or returned a word of another field
    (docs/isa.md#classes: each field has its width); now one argument error each, also a
    ValueError/TypeError."""
    with pytest.raises(error, match=message):
        call()


def test_counts_from_array_takes_n_counters_ints():
    from sigma2.state import Counts
    with pytest.raises(ArgumentTypeError, match="a counts vector must be a list or array"):
        Counts.from_array(5)                                     # was TypeError (len)
    with pytest.raises(ArgumentError, match=f"has {N_COUNTERS} entries, not 1"):
        Counts.from_array([1])
    with pytest.raises(ArgumentTypeError, match="counts INSTRUCTIONS must be an int"):
        Counts.from_array(["a"] * N_COUNTERS)                    # was ValueError from int()
    with pytest.raises(ArgumentError, match="counts CYCLES must be 0..9223372036854775807"):
        Counts.from_array([0, -1] + [0] * (N_COUNTERS - 2))


def test_listing_text_takes_an_assembly():
    from sigma2.asm.listing import listing_text
    with pytest.raises(ArgumentTypeError, match="listing_text.. argument must be a Assembly"):
        listing_text(None)                                       # was AttributeError


def test_read_input_checks_its_path_and_limit():
    from sigma2 import files
    with pytest.raises(ArgumentTypeError, match="the input path must be a path"):
        files.read_input(5, 10)                                  # was TypeError from os.open
    with pytest.raises(ArgumentError, match="holds a NUL character"):
        files.read_input("a\0b", 10)                             # was ValueError
    with pytest.raises(ArgumentTypeError, match="limit must be an int"):
        files.read_input("README.md", "a")


def test_run_frames_takes_a_machine():
    with pytest.raises(ArgumentTypeError, match="machine must be a MachineState, not None"):
        run_frames(None, 0, 1, [5], [[1]], [])                   # was AttributeError


def object_module(**change):
    """A one-section module as ``read_object`` gives it: CSECT M of 2 words, entry M+0."""
    from sigma2.asm.objfile import Module, ObjSection, ObjSymbol, ObjWord
    good = Module("M", "m.asm", [ObjSection("M", "csect", 2, 1)], [], [],
                  [ObjWord("M", 0, 0x1234, None, 1), ObjWord("M", 1, 7, None, 2)],
                  ObjSymbol("", "M", 0, 0, 0))
    return good._replace(**change)


def test_link_checks_a_module_built_in_python_as_an_object_file():
    """link checked only that each module is a Module: a word 70000 or a location past its
    section went into the image (OBJECT-FORMAT.md: the same rules as a read object file)."""
    from sigma2.asm.objfile import ObjWord
    image = link([object_module()], {"M": 0x100})
    assert image.words == {0x100: 0x1234, 0x101: 7} and image.entry == 0x100
    with pytest.raises(ArgumentError, match=r"modules\[0\]\.words\[0\]\[2\]: expected 4 "
                                            "upper-case hex digits, found the number 70000"):
        link([object_module(words=[ObjWord("M", 0, 70000, None, 1)])], {"M": 0x100})
    with pytest.raises(ArgumentError, match="location 0005 is past the end of section M"):
        link([object_module(words=[ObjWord("M", 5, 1, None, 1)])], {"M": 0x100})
    with pytest.raises(ArgumentError, match=r"modules\[0\]\.sections: expected a list"):
        link([object_module(sections=None)], {"M": 0x100})


# ------------------------------------------------------------------ hypothesis over the API
NUMPY_SCALARS = st.sampled_from([np.uint16, np.int8, np.int64, np.uint64, np.float64,
                                 np.bool_]).flatmap(lambda t: hnp.from_dtype(np.dtype(t)))
EDGES = st.sampled_from([0, 1, 7, 0xFF, 0xFFFF, 0x10000, -1, -32768, 2**63 - 1, 2**63, 2**64,
                         -2**63 - 1, math.nan, math.inf, -math.inf, -0.0, 1.5, True, False, None,
                         "", "A", "x2", "Z", "RD", "WD", "\0", "README.md", ".", [], {}, ()])
SCALARS = st.one_of(st.integers(), st.integers(-2**70, 2**70), st.floats(), st.booleans(),
                    st.none(), st.text(max_size=8), st.binary(max_size=4), NUMPY_SCALARS, EDGES)
SHAPES = hnp.array_shapes(min_dims=0, max_dims=2, min_side=0, max_side=4)
ARRAYS = (st.sampled_from([np.uint16, np.int32, np.uint64, np.float64, np.bool_])
          .flatmap(lambda t: hnp.arrays(t, SHAPES))
          | hnp.arrays(np.int64, SHAPES, elements=st.integers(-2, 70000)))
VALUES = st.recursive(SCALARS | ARRAYS,
                      lambda inner: st.lists(inner, max_size=4) | st.tuples(inner, inner)
                      | st.dictionaries(st.text(max_size=3), inner, max_size=2),
                      max_leaves=8)

FUZZ = settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def bounded(budget):
    """Bound a run: a valid but large (or no) budget becomes 50, so the fuzz never hangs."""
    if budget is None or (isinstance(budget, (int, np.integer)) and not isinstance(budget, bool)
                          and budget > 50):
        return 50
    return budget


def calls(m: Machine, a, b, c):
    """Every public Machine / frame runner / timing entry point with arbitrary arguments."""
    return [
        lambda: Machine(a),
        lambda: Machine(MEMORY, a),
        lambda: setattr(m, "p", a),
        lambda: setattr(m, "ov", a),
        lambda: setattr(m, "c", a),
        lambda: setattr(m, "timing", a),
        lambda: m.register(a),
        lambda: m.set_register(a, b),
        lambda: m.on_direct(a, b, c),
        lambda: m.on_direct("WD", a, lambda machine: None),
        lambda: m.load_words(a, b),
        lambda: m.restore(a),
        lambda: m.restore(Snapshot(a, b, c, m.counts)),
        lambda: m.run(until=a, max_instructions=bounded(b), fast=False),
        lambda: m.run(until=a, max_instructions=bounded(b), fast=c),
        lambda: m.run(max_instructions=bounded(a), fast=False, on_step=b),
        lambda: m.load_image(a),
        lambda: TimingModel(a, b, c),
        lambda: DEFAULT_TIMING.microseconds(a),
        lambda: range_microseconds(a, b, c),
        lambda: range_microseconds(np.zeros((MEMORY, N_COUNTERS), dtype=np.int64), a, b, c),
        lambda: run_frames(m, a, b, c, [[0]], [], budget_per_frame=10, fast=False),
        lambda: run_frames(m, 0, 1, [5], a, b, ranges=c, budget_per_frame=10, fast=False),
        lambda: run_frames(m, 0, 1, [5], [[1]], [6], budget_per_frame=bounded(a), fast=b),
        lambda: run_frames(a, 0, 1, [5], [[1]], [], budget_per_frame=10, fast=False),
        lambda: isa.memory_word(a, b, relative=c),
        lambda: isa.branch_word(a, b),
        lambda: isa.shift_word(a, b, c),
        lambda: isa.direct_word(a, b),
        lambda: isa.copy_word(a, b, c),
        lambda: isa.smp_word(a, b),
        lambda: Counts.from_array(a),
        lambda: read_input(a, 100),      # a missing file too: a SourceError
    ]


def assert_result_or_documented_error(call, m: Machine) -> None:
    before = m.snapshot()
    try:
        call()
    except (ArgumentError, ArgumentTypeError):
        assert m.snapshot() == before, "a refused argument changed the machine"
    except Sigma2Error:
        pass                 # SourceError (a file), MachineFault (a run): documented too
    assert m.mem.dtype == np.uint16 and m.regs.dtype == np.uint16 and m.regs[isa.Z] == 0


@FUZZ
@given(VALUES, VALUES, VALUES)
def test_machine_api_raises_only_documented_errors(a, b, c):
    for which in range(len(calls(looping_machine(), a, b, c))):
        m = looping_machine()
        assert_result_or_documented_error(calls(m, a, b, c)[which], m)


@FUZZ
@given(VALUES, VALUES, VALUES, VALUES)
def test_asm_api_raises_only_documented_errors(a, b, c, d):
    m = looping_machine()
    for call in (lambda: assemble_lines(a, b, c, d), lambda: assemble_lines([a], "f.asm"),
                 lambda: assemble_lines(["         LDA  1", "         END"], "f.asm", a, b),
                 lambda: assemble_lines([f"*#XREF {a}", "         END"], "f.asm"),
                 lambda: assemble_file(a), lambda: assemble_file(pathlib.Path("nonexistent"), a),
                 lambda: check(a), lambda: load_xrefs(a), lambda: load_xrefs([a]),
                 lambda: link(a, b, c), lambda: link([], a, b),
                 lambda: link([object_module(words=a, entry=b)], {"M": 0x100}),
                 lambda: link([object_module(name=a, sections=b, symbols=c, externals=d)], {}),
                 lambda: listing_text(a)):
        assert_result_or_documented_error(call, m)


@FUZZ
@given(st.lists(st.integers(-70000, 140000) | st.floats() | NUMPY_SCALARS, max_size=6),
       st.integers(-3, MEMORY + 3))
def test_load_words_stores_exactly_or_refuses(words, address):
    """A load either stores every word as given or refuses and stores nothing."""
    m = Machine(memory_words=MEMORY)
    try:
        m.load_words(address, words)
    except (ArgumentError, ArgumentTypeError):
        assert not m.mem.any()
        return
    assert all(isinstance(w, (int, np.integer)) and not isinstance(w, (bool, np.bool_))
               and 0 <= w <= 0xFFFF for w in words)
    assert [int(w) for w in m.mem[address:address + len(words)]] == [int(w) for w in words]


@FUZZ
@given(SCALARS)
def test_p_and_registers_store_exactly_or_refuse(value):
    """P and A take a word exactly as given (never masked) or refuse it and stay 0."""
    m = Machine(memory_words=MEMORY)
    for write, read in ((lambda v: setattr(m, "p", v), lambda: m.p),
                        (lambda v: m.set_register("A", v), lambda: m.register("A"))):
        try:
            write(value)
        except (ArgumentError, ArgumentTypeError):
            assert read() == 0
            continue
        assert isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_))
        assert read() == value


def test_memory_word_mode_switches_are_bools():
    """Found by test_machine_api_raises_only_documented_errors: ``memory_word(0, [],
    relative=np.array([]))`` raised numpy's ValueError (the truth of an empty array); the mode
    switches (docs/isa.md#effective-address: R, I, X, S bits) are bools, anything else an
    ArgumentTypeError."""
    for switch in ("relative", "indirect", "indexed", "based"):
        with pytest.raises(ArgumentTypeError, match=f"{switch} must be True or False"):
            isa.memory_word(0, 0, **{switch: np.array([], dtype=np.uint16)})
    assert isa.memory_word(1, 5, indirect=True) == isa.memory_word(1, 5) | isa.MODE_I
