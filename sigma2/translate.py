"""The block translator: a run as native code, exactly as the interpreters run it.

A 64K machine comes here once it has run ``machine.translate_after`` instructions, from the
frame runner and from ``Machine.run`` alike (``tiers.py``). The code
reachable from the frame's start (or from P) is cut into basic blocks (``blocks.discover``),
written out as LLVM IR (``codegen.generate``: a function per region of blocks), linked with
the kernel library (``kernels.py``: ``semantics.execute_counted`` compiled by numba) and
compiled by LLVM (llvmlite, numba's own binding). A machine with a per-address profile runs
other code, which also counts each instruction into ``profile`` and ``events`` as the profiled
interpreter does (``codegen.generate(profiled=True)``). Its object code, and the library's
IR, are kept on disk under ``cache_directory()``, named by the hash of the code, whether it is
profiled, the translator's and the kernels' sources, numba's and llvmlite's versions and the
host CPU, so the next run of the same code
loads it at once; the process runs that code, so the cache is used only as ``sigma2.files``
allows (a private directory, regular files of bounded size); it keeps at most
``cache_limit()`` bytes, the least recently used entries evicted first
(``sigma2.cache_entries``). A compiled numba loop (``_fly``: a ``job.Job``, as ``fast.py``'s
loop takes) calls those functions for runs of blocks and
interprets everything else.

Exactness (``tests/sigma2/test_translate.py`` holds it to ``cpu.py`` and ``fast.py``):
- a block runs only while each of its words still holds what it was translated from
  (``valid``): all are rechecked on entry to the compiled call (Python may have changed
  memory) and after an interpreted store; a translated store into a block's word, or a frame's
  input word written there, marks that block stale (rechecked before it runs again), and a
  store into the running block leaves it right after the store;
- a block runs only if it fits in the frame's budget and the call's slice; what does not (no
  block at P, a stale block, the budget's last instructions, an instruction handed back to
  Python) runs one instruction at a time in the interpreter (``fast.py``).
"""
from __future__ import annotations

import hashlib
import os
import re
import warnings
from collections import OrderedDict
from pathlib import Path
from typing import Callable, NamedTuple

import llvmlite
import llvmlite.binding as llvm
import numba
import numpy as np
from numba import njit
from numba.core import types
from numba.extending import intrinsic

from sigma2 import blocks, cache_entries, codegen, fast, files, isa, jit, kernels, notices, state
from sigma2 import job as layout
from sigma2.errors import CacheWarning, SettingError, SourceError
from sigma2.job import BUDGET, EXECUTED, FRAME, START, STATUS_DONE, STATUS_SLICE, UNTIL
from sigma2.state import N_COUNTERS, Counter, MachineState

MEMORY = blocks.MEMORY
ST_EXECUTED, ST_LIMIT, ST_ROW = codegen.EXECUTED, codegen.LIMIT, codegen.ROW
ST_REGISTERS = (isa.P, isa.L, isa.T, isa.X1, isa.X2, isa.E, isa.A)
"""``state[0..6]``: these machine registers (``codegen.STATE`` order); ``state[7..8]``: OV, C."""


def cache_directory() -> Path:
    """Where compiled translations are kept: ``$SIGMA2_TRANSLATE_DIR``, else
    ``$XDG_CACHE_HOME/sigma2/translated`` (``~/.cache`` without it)."""
    if os.environ.get("SIGMA2_TRANSLATE_DIR"):
        return Path(os.environ["SIGMA2_TRANSLATE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "sigma2" / "translated"


# ------------------------------------------------------------------ LLVM
SOURCES = tuple(Path(module.__file__)
                for module in (blocks, codegen, kernels, state, *jit.KERNEL_MODULES))
"""The files whose contents decide the translation of a code (stamped into its cache key):
the block cutting and the IR (``blocks.py``, ``codegen.py``), the kernels linked in
(``kernels.py`` and the sources it compiles), the counter columns (``state.py``)."""


def _stamp(key: bytes, tm) -> str:
    """The disk-cache name of ``key``'s output: the translator's sources, numba's and
    llvmlite's versions and the host CPU it is compiled for."""
    stamp = hashlib.sha256(key)
    for path in SOURCES:
        stamp.update(path.read_bytes())
    for part in (numba.__version__, llvmlite.__version__, llvm.get_host_cpu_name(),
                 llvm.get_host_cpu_features().flatten(), tm.triple):
        stamp.update(part.encode())
    return stamp.hexdigest()[:32]


KEPT_LIMIT = 64 << 20
"""bytes: the largest translation-cache file read (the KSS code's object code is 36 KB, the
kernel library's IR 60 KB)."""
ENTRY = re.compile(r"(blocks-[0-9a-f]{32}\.o|kernels-[0-9a-f]{32}\.ll)")
"""The names of the translation cache's entries (``_stamp``): object code, kernel libraries."""
LIMIT = 100_000_000
"""bytes: what the translation cache keeps unless ``$SIGMA2_TRANSLATE_LIMIT`` says otherwise
(about 2,800 translations of the KSS code's size)."""
LIMIT_VARIABLE = "SIGMA2_TRANSLATE_LIMIT"


def cache_limit() -> int:
    """bytes: the translation cache's size limit, ``$SIGMA2_TRANSLATE_LIMIT``
    (``cache_entries.limit``: ``100M``, ``1G``; ``0`` keeps nothing), else ``LIMIT``; a
    ``SettingError`` if it holds no size."""
    return cache_entries.limit(LIMIT_VARIABLE, LIMIT)


def _kept_directory() -> str | None:
    """The translation cache (``files.private_directory`` of ``cache_directory()``), or None:
    no home directory, or a directory that cannot be made or is not private (a
    ``CacheWarning`` says so)."""
    try:
        return files.private_directory(str(cache_directory()))
    except RuntimeError:                # no home directory (Path.home): nowhere to keep it
        return None
    except SourceError as exc:
        warnings.warn(f"{exc}; translations are compiled every run", CacheWarning)
        return None


def _keep(directory: str, name: str, data: bytes) -> None:
    """Put ``data`` in the translation cache as ``name``, then evict the least recently used
    entries beyond ``cache_limit()`` (``0``: nothing is kept); a failure, or a limit that is
    no size (the default is used then), is a ``CacheWarning``."""
    try:
        limit = cache_limit()
    except SettingError as exc:
        warnings.warn(f"{exc}; the default {cache_entries.format_size(LIMIT)} is used",
                      CacheWarning)
        limit = LIMIT
    try:
        if limit:
            files.write_cache_entry(directory, name, data)
        cache_entries.evict(directory, ENTRY, limit, keep=frozenset([name]))
    except SourceError as exc:
        warnings.warn(str(exc), CacheWarning)


def _kept(name: str, build: Callable[[], bytes]) -> bytes:
    """``build()``, kept in the translation cache as entry ``name``: from there if an entry
    holds it whole (``files.read_cache_entry``: a regular file of this user's of at most
    ``KEPT_LIMIT`` bytes; then its SHA-256 first; its use recorded), else built and put there
    (``_keep``). An entry refused, or a cache that cannot be used, is a ``CacheWarning``; the
    entry is built again and replaced."""
    directory = _kept_directory()
    try:
        kept = (files.read_cache_entry(directory, name, KEPT_LIMIT, touch=True) if directory
                else None)
        if kept is not None and (len(kept) <= 32
                                 or hashlib.sha256(kept[32:]).digest() != kept[:32]):
            raise SourceError(os.path.join(directory, name), 0, 0, "cache entry refused: it "
                              "is not whole (its SHA-256 does not match)")
    except SourceError as exc:
        warnings.warn(f"{exc}; compiled again", CacheWarning)
        kept = None
    if kept is not None:
        return kept[32:]
    notices.compiling()
    data = build()
    if directory:
        _keep(directory, name, hashlib.sha256(data).digest() + data)
    return data


def _object_code(key: bytes, ir_text: Callable[[], str], tm) -> bytes:
    """The optimised object code of the IR ``ir_text()`` with the kernel library linked in
    (``kernels.py``; its IR kept in the cache too), kept in the cache by ``key``."""

    def build() -> bytes:
        module = llvm.parse_assembly(ir_text())
        library = _kept(f"kernels-{_stamp(b'kernels', tm)}.ll",
                        lambda: kernels.ir_text().encode())
        kernels.link_library(module, library.decode())
        kernels.optimise(module, tm)
        return tm.emit_object(module)

    return _kept(f"blocks-{_stamp(key, tm)}.o", build)


def _load(code: bytes, n_functions: int, tm):
    """An execution engine holding ``code``; (engine, addresses of its functions)."""
    engine = llvm.create_mcjit_compiler(llvm.parse_assembly(""), tm)
    engine.add_object_file(llvm.ObjectFileRef.from_data(code))
    engine.finalize_object()
    return engine, np.array([engine.get_function_address(f"{codegen.FUNCTION}_{r}")
                             for r in range(n_functions)], dtype=np.int64)


# ------------------------------------------------------------------ one translation
class Tables(NamedTuple):
    """A translation as the compiled driver (``_fly``) reads it."""

    functions: np.ndarray     # int64[regions]: the address of each run_blocks_R
    first: np.ndarray         # int64[blocks]: each block's first address
    length: np.ndarray        # int64[blocks]: its length in words
    offset: np.ndarray        # int64[blocks]: where its words start in ``words``
    words: np.ndarray         # uint16[words]: the words the blocks were translated from
    valid: np.ndarray         # int8[blocks]: 1 while the block's words hold them
    block_at: np.ndarray      # int32[65536]: the block of each address, -1 for none
    region_of: np.ndarray     # int32[65536]: the region of a block's first address, else -1


class Translation:
    """The compiled blocks of one code and the tables that keep them exact."""

    def __init__(self, code: blocks.Code, runs: list[list[int]], key: bytes, until: int,
                 slot_of: np.ndarray, profiled: bool = False):
        self.blocks = runs
        ir_text = lambda: codegen.generate(code, runs, until, slot_of, profiled)  # noqa: E731
        regions = codegen.regions(runs)
        self.engine, self.functions = _load(
            _object_code(key, ir_text, kernels.target_machine()), len(regions),
            kernels.target_machine())
        self.region_of = np.full(MEMORY, -1, dtype=np.int32)
        for r, numbers in enumerate(regions):
            self.region_of[[runs[n][0] for n in numbers]] = r
        self.first = np.array([b[0] for b in runs], dtype=np.int64)
        self.length = np.array([len(b) for b in runs], dtype=np.int64)
        self.offset = np.concatenate([[0], np.cumsum(self.length)[:-1]]).astype(np.int64)
        self.addresses = np.array([q for b in runs for q in b], dtype=np.int64)
        self.words = np.ascontiguousarray(code.mem[self.addresses], dtype=np.uint16)
        self.slots = slot_of[self.addresses].copy()
        self.block_at = np.full(MEMORY, -1, dtype=np.int32)
        for number, block in enumerate(runs):
            self.block_at[block] = number
        self.valid = np.zeros(max(len(runs), 1), dtype=np.int8)
        self.tables = Tables(self.functions, self.first, self.length, self.offset, self.words,
                             self.valid, self.block_at, self.region_of)

    def holds(self, mem: np.ndarray, slot_of: np.ndarray) -> bool:
        """Memory still holds every word of the blocks, and the ranges place them alike."""
        return (np.array_equal(mem[self.addresses], self.words)
                and np.array_equal(slot_of[self.addresses], self.slots))


KEPT = 32
"""Translations kept in a process (the least recently used goes first)."""
_TRANSLATIONS: OrderedDict[bytes, Translation] = OrderedDict()
_LAST: OrderedDict[tuple[int, int, int, bool], tuple[Translation, frozenset[int], int]] = \
    OrderedDict()
"""Per (start, until, ranges, profiled): the last translation, the words left out of
translations (``volatile``) and the machine's instruction count when the translation was
taken."""
SHORT_LIVED = 2 * fast.SLICE
"""Instructions: a translation whose words change sooner (self-modifying code, or a variable
among the code that no static store names) did not pay for its compile (about a second, the
time the interpreter takes for tens of millions of instructions); those words are left to the
interpreter from then on. Two slices: a long flight finds a change at its next call, one slice
later."""


def translation(mem: np.ndarray, start: int, until: int, slot_of: np.ndarray,
                n_slots: int, p: int = -1, now: int = 0, profiled: bool = False) -> Translation:
    """The translation of the code in ``mem`` from ``start`` (from ``p`` if ``start`` < 0:
    ``Machine.run``), counting per address if ``profiled``, kept per code (its blocks and their
    words), end address, ranges and profiling: a sweep that patches only data flies one. The
    last one for (start, until, ranges, profiled) is taken
    again at once while its words and ranges hold (each call of a long flight; for
    ``Machine.run``, while it has a block at ``p``, wherever the last slice stopped): a block
    holds its words however the rest of memory changed, and code that another discovery would
    have added runs interpreted. Words that no longer hold within ``SHORT_LIVED`` instructions
    (``now``: the machine's count) of the translation are self-modifying code: later
    translations leave them out (``blocks.discover``'s ``volatile``), so that code rewritten
    every frame, with a handler call in each, is not compiled every frame."""
    last, volatile, then = _LAST.get((start, until, n_slots, profiled),
                                     (None, frozenset(), 0))
    if last is not None:
        if last.holds(mem, slot_of) and (start >= 0 or last.block_at[p] >= 0):
            return last
        if now - then < SHORT_LIVED:
            rewritten = last.addresses[mem[last.addresses] != last.words]
            volatile = volatile | frozenset(rewritten.tolist())
    code = blocks.Code(mem)
    runs = blocks.discover(code, start if start >= 0 else p, until, slot_of, volatile)
    addresses = np.array([q for b in runs for q in b], dtype=np.int64)
    starts = np.array([b[0] for b in runs], dtype=np.int64)
    key = b"".join((np.array([until, n_slots, profiled], dtype=np.int64).tobytes(),
                    starts.tobytes(),
                    addresses.tobytes(), mem[addresses].tobytes(), slot_of[addresses].tobytes()))
    key = hashlib.sha256(key).digest()
    if key not in _TRANSLATIONS:
        _TRANSLATIONS[key] = Translation(code, runs, key, until, slot_of, profiled)
        while len(_TRANSLATIONS) > KEPT:
            _TRANSLATIONS.popitem(last=False)
    _TRANSLATIONS.move_to_end(key)
    _LAST[start, until, n_slots, profiled] = _TRANSLATIONS[key], volatile, now
    while len(_LAST) > KEPT:
        _LAST.popitem(last=False)
    return _TRANSLATIONS[key]


# ------------------------------------------------------------------ the compiled driver
@intrinsic
def _call_blocks(typingctx, address, state, mem, frame_counts, total, valid, block_at,
                 profile, events):
    """Call the ``run_blocks_R`` (``codegen.SIGNATURE``) at ``address`` with these arrays'
    data."""

    def emit(context, builder, signature, args):
        kind = codegen.SIGNATURE
        pointers = [builder.bitcast(context.make_array(t)(context, builder, v).data, p)
                    for t, v, p in zip(signature.args[1:], args[1:], kind.args)]
        return builder.call(builder.inttoptr(args[0], kind.as_pointer()), pointers)

    return (types.int64(address, state, mem, frame_counts, total, valid, block_at, profile,
                        events), emit)


@njit(cache=True)
def _recheck(mem, tables, b):
    """valid[b] := every word of block b still holds what it was translated from."""
    ok = 1
    for i in range(tables.length[b]):
        if mem[tables.first[b] + i] != tables.words[tables.offset[b] + i]:
            ok = 0
            break
    tables.valid[b] = ok


@njit(cache=True)
def _recheck_all(mem, tables):
    for b in range(tables.first.shape[0]):
        _recheck(mem, tables, b)


@njit(cache=True)
def _stale(addresses, tables):
    """Mark the blocks holding these (just written) addresses stale."""
    for j in range(addresses.shape[0]):
        b = tables.block_at[addresses[j]]
        if b >= 0:
            tables.valid[b] = 0


jit.StampedLocator.register(__file__, fast, codegen, layout, state,   # compiled into _fly
                            *jit.KERNEL_MODULES)


_INTERPRET, _INTERPRET_PROFILED = fast.LOOPS


@njit(cache=True)
def _fly(job, tables, slice_size, profiled):
    """``fast.py``'s loop (a ``job.Job`` for ``slice_size`` instructions at most; its status)
    through the compiled blocks (``tables``): runs of blocks from P while they fit; a frame's
    start and end as the interpreter does them (``job.begin_frame`` / ``end_frame``); and one
    instruction at a time in the interpreter (``fast.LOOPS[profiled]``: counting per address
    if ``profiled``, as the blocks of a profiled translation do) where no block starts, or at
    a block they refuse (stale, or past the limit)."""
    mem, regs, flags, control = job.mem, job.regs, job.flags, job.control
    inputs, block_at, region_of, valid = (job.input_addresses, tables.block_at,
                                          tables.region_of, tables.valid)
    until, budget = control[UNTIL], control[BUDGET]
    state = np.zeros(codegen.STATE_WORDS, dtype=np.int64)
    total = np.zeros(N_COUNTERS, dtype=np.int64)
    stride = job.frame_counts.shape[1] * job.frame_counts.shape[2]
    left = np.int64(slice_size)
    status = STATUS_DONE
    _recheck_all(mem, tables)
    frame, executed = control[FRAME], control[EXECUTED]
    while frame < job.input_words.shape[0]:
        if executed < 0:
            regs[isa.P] = layout.begin_frame(job, frame, regs[isa.P])
            _stale(inputs, tables)
            executed = 0
        elif executed > 0 and regs[isa.P] == until:
            layout.end_frame(job, frame)
            frame, executed = frame + 1, -1
            continue
        if left <= 0:
            status = STATUS_SLICE
            break
        p = regs[isa.P]
        region = region_of[p]
        if region >= 0:                         # a block starts at P: run from there
            if valid[block_at[p]] == 0:
                _recheck(mem, tables, block_at[p])
            limit = executed + left if budget < 0 or budget - executed > left else budget
            for k in range(7):
                state[k] = regs[ST_REGISTERS[k]]
            state[7], state[8] = flags[0], flags[1]
            state[ST_EXECUTED], state[ST_LIMIT] = executed, limit
            state[ST_ROW] = frame * stride
            outcome = _call_blocks(tables.functions[region], state, mem, job.frame_counts,
                                   total, valid, block_at, job.profile, job.events)
            for k in range(7):
                regs[ST_REGISTERS[k]] = state[k]
            flags[0], flags[1] = state[7], state[8]
            moved = state[ST_EXECUTED] - executed
            left -= moved
            executed = state[ST_EXECUTED]
            if outcome != codegen.NO_BLOCK or moved:
                continue
        # one instruction in the interpreter (which also ends the frame if P reaches until)
        op = mem[regs[isa.P]] >> 12
        control[FRAME], control[EXECUTED] = frame, executed
        status = _INTERPRET_PROFILED(job, 1) if profiled else _INTERPRET(job, 1)
        if op == isa.OP_STA or op == isa.OP_IM:
            _recheck_all(mem, tables)
        if control[FRAME] != frame:
            _stale(inputs, tables)
        frame, executed = control[FRAME], control[EXECUTED]
        left -= 1
        if status != STATUS_SLICE:
            break
        status = STATUS_DONE
    control[FRAME], control[EXECUTED] = frame, executed
    for k in range(N_COUNTERS):
        job.counts[k] += total[k]
    return status


def run_translated(m: MachineState, job: layout.Job, slice_size: int = fast.SLICE) -> int:
    """As ``fast.run_interpreted`` (a job, its status) on a 64K machine, through the blocks of
    the code at the job's start (at P if it has none), translated to count per address if ``m``
    has a profile."""
    control = job.control
    profiled = m.profile is not None
    tr = translation(m.mem, int(control[START]), int(control[UNTIL]), job.slot_of,
                     job.frame_counts.shape[1], m.p, int(m.counts[Counter.INSTRUCTIONS]),
                     profiled)
    return _fly(job, tr.tables, slice_size, profiled)
