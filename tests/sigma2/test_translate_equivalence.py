"""Adversarial review of the block translator (``sigma2.translate``, ``blocks.py``,
``codegen.py``): each test is a case where a translated run could leave the machine other than
the reference interpreter (``cpu.py``) does, or a robustness problem of the translator, with
the rule it checks. The rule is absolute: memory, registers, indicators, counters (machine and
per frame and range), recordings, handler calls and errors exactly as ``fast=False``."""
from __future__ import annotations

import hashlib
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from helpers.frames import CODE, DATA, fly, page0
from helpers.translated import machine_with
from sigma2 import Machine, blocks, codegen, fast, isa, jit, kernels, state, translate
from sigma2 import job as layout
from sigma2.errors import CacheWarning, Sigma2Error
from sigma2.frames import run_frames


@pytest.fixture(autouse=True)
def translated(tmp_path, monkeypatch):
    """Every translation is compiled into tmp_path, from empty translation caches (and the
    machines of ``machine_with`` translate from their first instruction)."""
    monkeypatch.setenv("SIGMA2_TRANSLATE_DIR", str(tmp_path))
    monkeypatch.setattr(translate, "_TRANSLATIONS", translate.OrderedDict())
    monkeypatch.setattr(translate, "_LAST", translate.OrderedDict())


def made(monkeypatch) -> list[int]:
    """A list that gets an entry for each translation made (compiled or loaded)."""
    made: list[int] = []
    real = translate.Translation

    def counting(*args, **kwargs):
        made.append(1)
        return real(*args, **kwargs)
    monkeypatch.setattr(translate, "Translation", counting)
    return made


def agreed(program, inputs, words, records, *, end=None, ranges=None, budget=20, setup=None):
    """Fly ``program`` (at CODE, to ``end``, by default the word after it) fast and on the
    reference; assert that both leave the same error, recordings, counts per frame and
    range, handler calls and machine; return that outcome (error, recorded, counts, calls,
    snapshot)."""
    outcomes = []
    for how in ("fast", "reference"):
        log = []
        m = machine_with(program, log)
        if setup:
            setup(m)
        error, recorded, counts = fly(m, how, CODE + len(program) if end is None else end,
                                      inputs, words, records, ranges, budget)
        outcomes.append((error, None if error else recorded.tolist(),
                         None if error else counts.tolist(), log, m.snapshot()))
    assert outcomes[0] == outcomes[1]
    return outcomes[0]


def planted(outcome) -> None:
    """The flight ran to its end, and the words planted into its code made a difference."""
    assert outcome[0] is None and len(set(map(tuple, outcome[1]))) > 3


def loop_program(n_blocks: int) -> list[int]:
    """A loop of ``n_blocks`` blocks (LDA / ADD / STA, each block ended by a branch to the
    next word) and a jump back to its start."""
    program = []
    for k in range(n_blocks):
        program += [page0(isa.OP_LDA, DATA + k % 8), page0(isa.OP_ADD, DATA + 8),
                    page0(isa.OP_STA, DATA + k % 8), isa.branch_word("BAN", 1)]
    return program + [isa.memory_word(isa.OP_B, -len(program), relative=True)]


def test_a_long_machine_run_translates_its_code_once(monkeypatch):
    """``Machine.run`` goes on after each slice (``fast.SLICE``) from wherever P stopped, most
    often inside a block: the code must not be discovered and compiled anew from there each
    time (the KSS code takes about 0.6 s to compile, a slice about 50 ms to run); the run
    still ends exactly as the reference's."""
    monkeypatch.setattr(fast, "SLICE", 997)
    translations = made(monkeypatch)
    snapshots = []
    for fast_path in (True, False):
        m = Machine(translate_after=0)
        m.load_words(CODE, loop_program(12))
        m.mem[DATA:DATA + 9] = np.arange(1, 10) * 0x1234
        m.p = CODE
        m.run(max_instructions=20_000, fast=fast_path)
        snapshots.append(m.snapshot())
    assert snapshots[0] == snapshots[1]
    assert len(translations) == 1


@pytest.mark.parametrize("function, compiled_in", [
    (blocks._entries, jit.KERNEL_MODULES),
    (translate._fly, (fast, codegen, layout, state, *jit.KERNEL_MODULES))],
    ids=["blocks._entries", "_fly"])
def test_numba_caches_are_stamped_with_the_code_they_compile_in(function, compiled_in,
                                                                monkeypatch):
    """numba stamps a cached function with its own file only and freezes other modules'
    globals (``jit.py``): ``blocks._entries`` compiles ``predecode.entry`` in, ``_fly`` the
    whole interpreter ``fast._run`` (the kernels inlined), the job and codegen's state layout.
    An edited fast.py otherwise kept running in translated flights from the stale cache (seen:
    a change to the interpreter's cycle count showed on ``fast.run_interpreted`` and not on a
    translated ``Machine.run``). Here: the stamp changes with the contents of each of those
    files."""
    locator = function._cache._impl._locator
    before = locator.get_source_stamp()
    real = Path.read_bytes
    for module in compiled_in:
        edited = Path(module.__file__)
        with monkeypatch.context() as patch:
            patch.setattr(Path, "read_bytes",
                          lambda self: real(self) + b"#" * (self == edited))
            assert locator.get_source_stamp() != before, module.__name__
    assert locator.get_source_stamp() == before


@pytest.mark.parametrize("module", ["alu", "semantics", "isa", "predecode", "jit", "kernels",
                                    "codegen", "blocks", "state"])
def test_the_translation_caches_are_named_by_every_source_they_depend_on(module, monkeypatch):
    """The object code and the kernel library kept on disk (``translate._stamp``) depend on
    the arithmetic (``alu.py``), the semantics, the tables and decoding, numba's set-up, the
    library's wrappers, the IR written around them and the counter layout: an edit to any
    of those files names other cache files, so that a flight never loads code compiled from
    the old one; so does another numba version (it compiles the kernels)."""
    import importlib

    import numba
    tm = kernels.target_machine()
    before = translate._stamp(b"key", tm)
    edited = Path(importlib.import_module(f"sigma2.{module}").__file__)
    real = Path.read_bytes
    with monkeypatch.context() as patch:
        patch.setattr(Path, "read_bytes", lambda self: real(self) + b"#" * (self == edited))
        assert translate._stamp(b"key", tm) != before
    with monkeypatch.context() as patch:
        patch.setattr(numba, "__version__", numba.__version__ + ".edited")
        assert translate._stamp(b"key", tm) != before
    assert translate._stamp(b"key", tm) == before != translate._stamp(b"other key", tm)


def test_a_long_straight_run_is_cut_into_blocks_of_at_most_max_words():
    """A straight run of code (data walked as code makes long ones) is one basic block to
    LLVM, whose code generation time grows with the square of its length (4,000 words: 23 s
    whole; 6 s in blocks of at most 64 to 256): discovery cuts it every ``MAX_WORDS`` words,
    and the flight through the cut blocks is the reference's."""
    n = 3 * blocks.MAX_WORDS + 5
    program = [page0(isa.OP_ADD, DATA + k % 16) for k in range(n)]
    m = Machine()
    m.load_words(CODE, program)
    runs = blocks.discover(blocks.Code(m.mem), CODE, CODE + n, np.zeros(65536, np.int64))
    assert [q for run in runs for q in run] == list(range(CODE, CODE + n))
    assert [len(run) for run in runs] == [blocks.MAX_WORDS] * 3 + [5]
    for budget in (n, blocks.MAX_WORDS + 7):
        agreed(program, [DATA], [[1], [0x7FFF], [0x8000]], [DATA + 3],
               ranges={"r": (CODE + 100, CODE + 300)}, budget=budget)


# ------------------------------------------------------------------ the disk cache
CACHED = [page0(isa.OP_LDA, DATA), page0(isa.OP_ADD, DATA + 1), isa.shift_word("SALD", 3),
          page0(isa.OP_STA, DATA + 2), isa.branch_word("BNO", 2), isa.RESET_OV_WORD,
          page0(isa.OP_IM, DATA + 3)]
FLIGHT = f"""
import numpy as np
from sigma2 import isa
from sigma2.frames import run_frames
from helpers.frames import machine_with
m = machine_with({CACHED}, [], 0)
run = run_frames(m, {CODE}, {CODE + len(CACHED)}, [{DATA}], np.arange(9).reshape(9, 1) * 4099,
                 [{DATA + 2}, {DATA + 3}], fast=True)
print(run.recorded.tolist(), run.counts.tolist(), m.snapshot().regs.tolist(),
      m.snapshot().flags.tolist())
"""


def cached_flight(fast_path: bool = True) -> tuple:
    """The flight of ``CACHED`` (``FLIGHT``, in this process): what it leaves."""
    m = machine_with(CACHED, [])
    run = run_frames(m, CODE, CODE + len(CACHED), [DATA], np.arange(9).reshape(9, 1) * 4099,
                     [DATA + 2, DATA + 3], fast=fast_path)
    return run.recorded.tolist(), run.counts.tolist(), m.snapshot()


def whole(path: Path) -> bool:
    """A cache file holds the SHA-256 of its contents, then the contents."""
    data = path.read_bytes()
    return len(data) > 32 and hashlib.sha256(data[32:]).digest() == data[:32]


def kept(directory: Path) -> list[str]:
    """The files of a translation cache directory, each checked whole: the object code and
    the kernel library (``kernels.py``), and nothing else (no partial file)."""
    files = sorted(directory.iterdir())
    assert all(whole(path) for path in files)
    return [path.name.split("-")[0] + path.suffix for path in files]


@pytest.mark.parametrize("file", ["blocks-*.o", "kernels-*.ll"])
@pytest.mark.parametrize("damage", ["empty", "truncated", "garbage", "flipped"])
def test_a_damaged_cache_file_is_compiled_again(tmp_path, monkeypatch, damage, file):
    """A cache file cut short (a full disk, a killed writer) or overwritten: loading it as
    object code crashed the process (LLVM reads it unchecked: a segmentation fault); it must
    be compiled again, rewritten whole, and the flight be the reference's. The same for the
    kernel library's IR (which a damaged file would corrupt)."""
    reference = cached_flight(fast_path=False)
    assert cached_flight() == reference
    (path,) = tmp_path.glob(file)
    if file.startswith("kernels"):
        next(tmp_path.glob("blocks-*.o")).unlink()      # so that the next flight compiles
    data = path.read_bytes()
    path.write_bytes({"empty": b"", "truncated": data[:len(data) // 2],
                      "garbage": bytes(range(256)) * 8,
                      "flipped": data[:-9] + bytes([data[-9] ^ 1]) + data[-8:]}[damage])
    monkeypatch.setattr(translate, "_TRANSLATIONS", translate.OrderedDict())
    monkeypatch.setattr(translate, "_LAST", translate.OrderedDict())
    with pytest.warns(CacheWarning, match=f"{path}: cache entry refused: .*; compiled again"):
        assert cached_flight() == reference
    assert whole(path) and kept(tmp_path) == ["blocks.o", "kernels.ll"]


def test_a_cache_directory_that_cannot_be_made_is_skipped(tmp_path, monkeypatch):
    """``SIGMA2_TRANSLATE_DIR`` under a regular file (as a read-only or missing directory):
    the translation is compiled and used, nothing is kept, the flight is the reference's."""
    (tmp_path / "file").write_text("not a directory")
    monkeypatch.setenv("SIGMA2_TRANSLATE_DIR", str(tmp_path / "file" / "translated"))
    with pytest.warns(CacheWarning, match="cannot create the cache directory: Not a directory; "
                                          "translations are compiled every run"):
        assert cached_flight() == cached_flight(fast_path=False)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file"]


def test_no_home_directory_means_no_disk_cache(tmp_path, monkeypatch):
    """A user with no home directory and no ``$XDG_CACHE_HOME`` (``Path.home()`` raises
    RuntimeError, as for a container's unnamed user without ``$HOME``): the flight runs,
    translated and compiled every time, instead of failing with a RuntimeError traceback
    two million instructions in."""
    monkeypatch.delenv("SIGMA2_TRANSLATE_DIR")
    monkeypatch.delenv("XDG_CACHE_HOME", raising=False)

    def no_home(cls):
        raise RuntimeError("Could not determine home directory.")
    monkeypatch.setattr(Path, "home", classmethod(no_home))
    assert cached_flight() == cached_flight(fast_path=False)


@pytest.mark.slow
def test_two_processes_compile_one_code_at_once(tmp_path):
    """Two processes translating the same new code into one cache directory at the same
    time: both fly it as this process's reference does, and the directory ends with one
    whole cache file and no partial one."""
    env = dict(os.environ, SIGMA2_TRANSLATE_DIR=str(tmp_path),
               PYTHONPATH=os.pathsep.join([str(Path(__file__).resolve().parents[1]), *sys.path]))
    runs = [subprocess.Popen([sys.executable, "-c", FLIGHT], env=env, stdout=subprocess.PIPE,
                             text=True) for _ in range(2)]
    outputs = [run.communicate(timeout=600)[0] for run in runs]
    assert [run.returncode for run in runs] == [0, 0]
    recorded, counts, snapshot = cached_flight(fast_path=False)
    expected = f"{recorded} {counts} {snapshot.regs.tolist()} {snapshot.flags.tolist()}\n"
    assert outputs == [expected, expected]
    assert kept(tmp_path) == ["blocks.o", "kernels.ll"]


def test_code_after_a_handler_call_at_the_start_is_translated():
    """A frame program that begins with a direct-control handler call (the embedding
    program's input, say): discovery took the start's unwalked predecessor for a second
    escape word in a row ("data") and stopped there, so nothing was translated and the whole
    flight crawled through the interpreter one instruction per call. The code after the
    handler call (a leader, docs/isa.md#direct-handlers) is found and flown as the reference flies
    it."""
    program = [isa.direct_word("WD", 0x42), page0(isa.OP_LDA, DATA), page0(isa.OP_ADD, DATA + 1),
               isa.branch_word("BNO", 2), isa.RESET_OV_WORD, page0(isa.OP_STA, DATA + 2)]
    m = machine_with(program, [])
    runs = blocks.discover(blocks.Code(m.mem), CODE, CODE + len(program),
                           np.zeros(65536, np.int64))
    assert runs == [[CODE + 1, CODE + 2, CODE + 3], [CODE + 4], [CODE + 5]]
    outcome = agreed(program, [DATA + 1], [[0x7000], [0x1234], [0x0FFF]], [DATA + 2])
    assert outcome[0] is None and len(outcome[3]) == 3          # the handler ran each frame


# ------------------------------------------------------------------ adversarial programs
RCPY = isa.COPY_CODE_BY_NAME["RCPY"]
RELATIVE_OPS = (isa.OP_LDA, isa.OP_ADD, isa.OP_STA, isa.OP_IM, isa.OP_LDX, isa.OP_CP)
JUMP_TABLE = DATA + 8         # DATA + 8 .. + 15 point into the program (frame inputs may move)


def adversarial_word(rng: np.random.Generator, n: int) -> int:
    """A word of the kinds that make translation hard: jumps through pointers (indexed or
    not), X2-based jumps, COPYs into P, P-relative stores and IMs into the program itself,
    indirect + indexed operands, handler calls, and any word at all."""
    near = int(np.clip(rng.integers(-n, n + 2), -256, 255))
    kind = int(rng.integers(0, 9))
    if kind == 0:
        return isa.memory_word(isa.OP_B, int(rng.integers(JUMP_TABLE, DATA + 16)),
                               indirect=True, indexed=bool(rng.integers(0, 2)))
    if kind == 1:
        return isa.memory_word(isa.OP_B, int(rng.integers(0, 8)), based=True, indirect=True)
    if kind == 2:
        return isa.copy_word(int(rng.choice([RCPY, isa.COPY_CODE_BY_NAME["RADDI"]])), isa.P,
                             int(rng.choice([isa.L, isa.X1, isa.P])))
    if kind == 3:
        return isa.memory_word(int(rng.choice(RELATIVE_OPS)), near, relative=True,
                               indexed=bool(rng.integers(0, 3) == 0))
    if kind == 4:
        return isa.memory_word(int(rng.choice(RELATIVE_OPS)), int(rng.integers(DATA, DATA + 16)),
                               indirect=bool(rng.integers(0, 2)), indexed=bool(rng.integers(0, 2)))
    if kind == 5:
        return isa.branch_word(isa.BRANCHES[int(rng.integers(0, 8))].mnemonic, near)
    if kind == 6:
        return int(rng.choice([isa.direct_word("WD", 0x42), isa.RESET_OV_WORD,
                               isa.copy_word(RCPY, isa.X2, isa.A)]))
    if kind == 7:
        return int(rng.integers(0, 0x10000))
    op = int(rng.choice([isa.OP_LDA, isa.OP_ADD, isa.OP_SUB, isa.OP_MUL, isa.OP_DIV, isa.OP_AND]))
    return isa.memory_word(op, int(rng.integers(DATA, DATA + 16)))



def adversarial_flight(seed: int, how: str, translate_after: int = 0):
    """Flight ``seed``: a program at 0400 or wrapping through FFFF, data with pointers into
    it, an end anywhere in it, inputs into data and code, a handler that rewrites a code word
    or moves P, ranges cutting the code, a budget; ``how``: "fast" (translated after
    ``translate_after`` instructions) or "reference"."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 28))
    base = int(rng.choice([CODE, (0x10000 - n // 2) & 0xFFFF, 0xFFFF]))
    program = [adversarial_word(rng, n) for _ in range(n)]
    data = rng.integers(0, 0x10000, 16)
    data[8:] = (base + rng.integers(0, n + 1, 8)) & 0xFFFF
    end = (base + int(rng.integers(0, n + 1))) & 0xFFFF
    inputs = sorted(set(rng.choice(np.arange(DATA, DATA + 16), 3).tolist()
                        + [(base + int(rng.integers(0, n))) & 0xFFFF] * int(rng.integers(0, 2))))
    words = rng.integers(0, 0x10000, (int(rng.integers(1, 6)), len(inputs)))
    for column, address in enumerate(inputs):
        if JUMP_TABLE <= address < DATA + 16:
            words[:, column] = (base + rng.integers(0, n + 1, len(words))) & 0xFFFF
        elif not DATA <= address < DATA + 16:           # a code word: another instruction
            words[:, column] = [page0(int(rng.choice(RELATIVE_OPS)), DATA + k % 8)
                                for k in rng.integers(0, 8, len(words))]
    first = (base + int(rng.integers(0, n))) & 0xFFFF
    ranges = {"cut": (first, min(0xFFFF, first + int(rng.integers(0, 4))))}
    rewrite = bool(rng.integers(0, 2))
    log = []
    m = Machine(translate_after=translate_after)
    m.mem[:] = isa.direct_word("WD", 0x43)        # strays end the frame (a handler)
    m.mem[[(base + k) & 0xFFFF for k in range(n)]] = program
    m.mem[DATA:DATA + 16] = data
    m.regs[isa.X2] = DATA + 8

    def handler(mach):
        log.append((mach.p, int(mach.regs[isa.A])))
        a = int(mach.regs[isa.A])
        if rewrite:
            mach.mem[(base + a % n) & 0xFFFF] = a
        else:
            mach.p = (base + a % (n + 1)) & 0xFFFF
        mach.regs[isa.A] = (a + 0x10) & 0xFFFF

    def stray(mach):
        log.append(("stray", mach.p))
        mach.p = end
    m.on_direct("WD", 0x42, handler)
    m.on_direct("WD", 0x43, stray)
    try:
        run = run_frames(m, base, end, inputs, words, [DATA, DATA + 1, end], ranges,
                         int(rng.integers(1, 200)), fast=how == "fast")
        outcome = (None, run.recorded.tolist(), run.counts.tolist())
    except Sigma2Error as error:
        outcome = (str(error), None, None)
    return outcome, log, m.snapshot()


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1),
       slice_size=st.sampled_from([1, 3, 10, 10**7, 10**7, 10**7]),
       after=st.sampled_from([0, 0, 7, 50]))
def test_adversarial_flights_agree_with_the_reference(seed, slice_size, after):
    """Random programs of the hard kinds (``adversarial_word``) near the top of memory and
    wrapping through FFFF, with code-rewriting and P-moving handlers, inputs into code,
    ranges cutting blocks and budgets ending anywhere, flown in slices of 1 to 10 instructions
    or whole and translated from the first instruction or from a threshold crossed mid-frame:
    everything as the reference leaves it (module docstring)."""
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(fast, "SLICE", slice_size)
        ours = adversarial_flight(seed, "fast", after)
    assert ours == adversarial_flight(seed, "reference")


@pytest.mark.parametrize("indirect", [False, True])
def test_code_rewritten_every_frame_is_not_compiled_every_frame(monkeypatch, indirect):
    """A frame program that rewrites one of its own instructions every frame (IM walks the
    address of an LDA, docs/isa.md#fetch-from-memory) and calls a handler every frame (each call
    goes back to Python, and the next compiled call looked for a translation whose words all hold):
    every frame compiled a new translation (100 frames: 100 compiles, 9 s). An IM at a static
    address (P-relative) names the word it rewrites: that word is left out of the first
    translation (``blocks.store_targets``), one translation. Through a pointer it is found rewritten
    after the first miss and left to the interpreter from then on: two translations. The flight
    is the reference's either way."""
    translations = made(monkeypatch)
    rewrite = (isa.memory_word(isa.OP_IM, DATA + 12, indirect=True) if indirect else
               isa.memory_word(isa.OP_IM, -3, relative=True))
    program = [isa.direct_word("WD", 0x42), page0(isa.OP_LDA, DATA),
               page0(isa.OP_ADD, DATA + 8), page0(isa.OP_STA, DATA + 9),
               rewrite, isa.branch_word("BAN", 2),
               page0(isa.OP_SUB, DATA + 10), page0(isa.OP_STA, DATA + 11)]
    outcome = agreed(program, [DATA + 8], np.arange(12).reshape(12, 1) * 0x1357,
                     [DATA + 9, DATA + 11], ranges={"r": (CODE + 2, CODE + 5)},
                     setup=lambda m: m.load_words(DATA + 12, [CODE + 1]))
    assert outcome[0] is None and len(translations) == (2 if indirect else 1)
    ((tr, volatile, _),) = translate._LAST.values()
    assert volatile == ({CODE + 1} if indirect else frozenset())
    assert CODE + 1 not in tr.addresses.tolist()


def test_a_program_replaced_after_a_long_flight_is_translated_whole(monkeypatch):
    """Python loads another program at the same addresses after a flight that ran the first
    one for ``SHORT_LIVED`` instructions or more (a sweep over program variants): that is no
    self-modifying code, and the new program is translated whole (no word left out), and flown
    as the reference flies it."""
    monkeypatch.setattr(translate, "SHORT_LIVED", 100)
    first = [page0(isa.OP_LDA, DATA), page0(isa.OP_ADD, DATA + 1), page0(isa.OP_STA, DATA + 2)]
    second = [page0(isa.OP_LDA, DATA), page0(isa.OP_SUB, DATA + 3), page0(isa.OP_STA, DATA + 2)]
    outcomes = []
    for how in ("fast", "reference"):
        m = machine_with(first, [])
        fly(m, how, CODE + 3, [DATA], np.arange(40).reshape(40, 1), [DATA + 2], None, 10)
        m.load_words(CODE, second)
        outcomes.append(fly(m, how, CODE + 3, [DATA], np.arange(5).reshape(5, 1), [DATA + 2],
                            None, 10)[1].tolist() + [m.snapshot()])
    assert outcomes[0] == outcomes[1]
    (tr, volatile, _), = translate._LAST.values()
    assert volatile == frozenset() and tr.addresses.tolist() == [CODE, CODE + 1, CODE + 2]


# ------------------------------------------------------------------ stale blocks
PLANTED = [page0(isa.OP_ADD, DATA + 3), page0(isa.OP_SUB, DATA + 3), page0(isa.OP_LDA, DATA + 4),
           isa.shift_word("SALS", 3), page0(isa.OP_AND, DATA + 3), page0(isa.OP_LDA, DATA + 2)]
"""Instruction words planted into the code, one per frame (docs/isa.md#fetch-from-memory: fetched
when executed)."""


@pytest.mark.parametrize("mode", ["indexed", "indirect", "based"])
@pytest.mark.parametrize("where", ["own block", "next block"])
def test_a_computed_store_into_code_is_seen(mode, where):
    """A store whose address is computed at run time (X1-indexed, through a pointer, X2-based:
    docs/isa.md#effective-address) plants a new instruction into the code, two words on, in the
    storing block or in the next one: the planted word runs, in every frame, as on the reference.
    (Neither this test file's other flights nor test_translate.py failed with the run-time
    ``block_at`` lookup of such stores removed from codegen.)"""
    target = CODE + 4
    store = {"indexed": isa.memory_word(isa.OP_STA, 0, indexed=True),
             "indirect": page0(isa.OP_STA, DATA + 6, indirect=True),
             "based": isa.memory_word(isa.OP_STA, 0, based=True)}[mode]
    middle = isa.RESET_OV_WORD if where == "own block" else isa.branch_word("BNO", 1)
    program = [page0(isa.OP_LDX, DATA + 1), page0(isa.OP_LDA, DATA), store, middle,
               page0(isa.OP_LDA, DATA + 2), page0(isa.OP_STA, DATA + 5)]

    def setup(m):
        m.mem[DATA + 1], m.mem[DATA + 6], m.regs[isa.X2] = target, target, target
    planted(agreed(program, [DATA], [[word] for word in PLANTED * 2], [DATA + 5], setup=setup))


def test_an_input_word_into_code_is_seen_in_one_call():
    """Frame inputs written into a word of a block (``run_frames``: before each frame), in a
    flight that never leaves the compiled call (no handler, no fault, one slice): each
    frame runs its own planted word, as on the reference. (No other test failed with the
    marking of such blocks stale removed from ``_fly``.)"""
    program = [page0(isa.OP_LDA, DATA + 2), page0(isa.OP_ADD, DATA + 1),
               page0(isa.OP_STA, DATA + 5)]
    planted(agreed(program, [CODE + 1], [[word] for word in PLANTED * 2], [DATA + 5]))


def test_an_interpreted_store_into_a_translated_block_is_seen():
    """A store the interpreter executes (reached mid-block through a jump table that the
    frame's inputs re-point after discovery, docs/isa.md#effective-address) plants an instruction
    into a word of a later translated block, within one compiled call: that block runs the planted
    word, as on the reference. (No other test failed with the recheck after interpreted stores
    removed from ``_fly``.)"""
    program = [page0(isa.OP_LDA, DATA), page0(isa.OP_B, DATA + 6, indirect=True),
               isa.RESET_OV_WORD, isa.memory_word(isa.OP_STA, 3, relative=True),
               isa.branch_word("BNO", 1), isa.RESET_OV_WORD, page0(isa.OP_LDA, DATA + 2),
               page0(isa.OP_STA, DATA + 5)]

    def setup(m):
        m.mem[DATA + 6] = CODE + 2                    # discovery's jump target: a block head
    planted(agreed(program, [DATA, DATA + 6], [[word, CODE + 3] for word in PLANTED * 2],
                   [DATA + 5], setup=setup))


def test_inputs_into_code_after_an_interpreted_frame_end_are_seen():
    """The frame's last instruction runs interpreted (a jump table the inputs re-point lands
    mid-block), so the interpreter ends the frame and writes the next frame's inputs, one of
    them into the first block's code: that block runs its new word, as on the reference.
    (No other test failed with the stale marking after an interpreted frame end removed.)"""
    program = [page0(isa.OP_LDA, DATA + 2), page0(isa.OP_STA, DATA + 5),
               page0(isa.OP_B, DATA + 6, indirect=True), isa.RESET_OV_WORD, isa.RESET_OV_WORD]

    def setup(m):
        m.mem[DATA + 6] = CODE + 3                    # discovery's jump target: a block head
    planted(agreed(program, [CODE, DATA + 6], [[word, CODE + 4] for word in PLANTED * 2],
                   [DATA + 5], setup=setup))


@pytest.mark.parametrize("transfer", ["B *pointer", "RCPY L,P"])
def test_a_computed_transfer_onto_the_end_ends_the_frame(transfer):
    """A frame ends when P reaches its end address (frames.py), also when a computed transfer
    (a jump through a pointer, a COPY into P: docs/isa.md#effective-address) puts it there and
    translated code follows the end address: that code must not run in the frame. (No test failed
    with the end check after computed transfers removed from codegen.)"""
    end = CODE + 4
    jump = (page0(isa.OP_B, DATA + 6, indirect=True) if transfer == "B *pointer"
            else isa.copy_word(RCPY, isa.P, isa.L))
    program = [page0(isa.OP_LDA, DATA), page0(isa.OP_ADD, DATA + 1), page0(isa.OP_STA, DATA + 1),
               jump, page0(isa.OP_IM, DATA + 7), isa.memory_word(isa.OP_B, -5, relative=True)]

    def setup(m):
        m.mem[DATA + 6], m.regs[isa.L] = end, end
    outcome = agreed(program, [DATA], [[k] for k in range(6)], [DATA + 1, DATA + 7], end=end,
                     setup=setup)
    assert outcome[0] is None
    assert outcome[1][-1][1] == machine_with(program, []).mem[DATA + 7]       # no IM ran


def test_the_same_code_with_other_ranges_counts_to_the_new_ranges():
    """Two flights of one code on one machine with ranges that place its words in other
    slots (same number of ranges): the second flight's counts per range are those of its own
    ranges (frames.py), as on the reference. (No test failed with the ranges check of a kept
    translation removed.)"""
    program = [page0(isa.OP_LDA, DATA), page0(isa.OP_MUL, DATA + 1), isa.shift_word("SALD", 3),
               page0(isa.OP_STA, DATA + 2)]
    outcomes = []
    for how in ("fast", "reference"):
        m = machine_with(program, [])
        for ranges in ({"a": (CODE, CODE + 1)}, {"a": (CODE + 2, CODE + 3)}):
            error, recorded, counts = fly(m, how, CODE + len(program), [DATA],
                                          [[k] for k in range(5)], [DATA + 2], ranges, 20)
            outcomes.append((error, counts.tolist()))
        outcomes.append(m.snapshot())
    assert outcomes[:3] == outcomes[3:] and outcomes[0][1] != outcomes[1][1]
