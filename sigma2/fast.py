"""The compiled interpreter: numba loops over the machine's own numpy arrays.

It produces the same memory, registers, indicators and counters as ``cpu.py`` (the differential
tests hold it to that). It decodes and dispatches on its own but computes with ``alu.py``'s
kernels, compiled inline. One compiled loop (``_run``, in ``LOOPS`` without and with the
per-address profile) serves both ``Machine.run`` (one "frame" that starts where P is) and
``frames.run_frames`` (a whole flight of frames, with per-frame inputs, recordings and counts
per address range). Words are decoded once into a decode cache (``decode_cache``); registers,
indicators and counters are local variables, written back on every return. The tables a
model change may touch (class kinds and cycles, branch predicates, shift types) come from
``isa.py`` as arguments; the fixed encoding constants are globals; the on-disk cache
(``cache=True``) is stamped with the contents of ``alu.py`` and ``isa.py`` too
(``KernelStampedLocator``, which ``blocks.py`` and ``translate.py`` use as well), so it never
runs a stale copy of them.

The loop body is written once, inside ``_run``: numba's inliner keeps reference counting on the
arrays of an inlined multi-branch step function, which made a shared ``_step`` kernel 10x slower.

Whatever the loop does not execute itself it hands back to Python *before* touching any state:
a direct-control code other than ``RD X'C0'`` (embedding programs' handlers), an undefined word,
memory-addressed I/O, or an address outside a memory smaller than 64K. ``tiers.run_machine``
then executes that one instruction with ``cpu.step``, which runs the handler or raises the very
same ``MachineFault``, and resumes the loop (``frames.py`` does the same inside a frame).
"""
from __future__ import annotations

import hashlib
from pathlib import Path
from typing import Callable

import numpy as np
from numba import njit
from numba.core import caching
from numba.extending import register_jitable

from sigma2 import alu, cpu, isa
from sigma2.state import N_COUNTERS, Counter, Flag, MachineState, StopReason

KINDS = (isa.KIND_DIRECT, isa.KIND_SHIFT, isa.KIND_MEMORY, isa.KIND_JUMP, isa.KIND_BRANCH,
         isa.KIND_COPY)
K_DIRECT, K_SHIFT, K_MEMORY, K_JUMP, K_BRANCH, K_COPY = range(len(KINDS))
STATUS_DONE, STATUS_BUDGET, STATUS_ESCAPE, STATUS_SLICE = range(4)
"""``_run``'s outcome: every frame reached its end address (for ``Machine.run``: the
breakpoint); a frame used up its budget; an instruction is handed back to Python; the call ran
its slice of instructions (call again to go on)."""

CACHE_IMPL = getattr(caching, "CacheImpl", None) or caching._CacheImpl   # numba < 0.60: private


class KernelStampedLocator(caching._CacheLocator):
    """Numba's cache of the functions of a registered file (``SOURCES``: the file -> the other
    files whose code is compiled into its functions), stamped also with the contents of those:
    numba stamps a cache with its own file only, so an edited kernel (``alu.py``, ``isa.py``)
    or callee (this loop, called from ``translate.py``) would otherwise run stale from it."""

    SOURCES: dict[Path, tuple[Path, ...]] = {}
    INNER = tuple(CACHE_IMPL._locator_classes)

    def __init__(self, inner, sources: tuple[Path, ...]):
        self._inner, self._sources = inner, sources

    @classmethod
    def register(cls, file: str, *modules) -> None:
        """Stamp the cache of ``file``'s compiled functions with these modules' sources."""
        cls.SOURCES[Path(file).resolve()] = tuple(Path(m.__file__) for m in modules)

    @classmethod
    def from_function(cls, py_func, py_file):
        sources = cls.SOURCES.get(Path(py_file).resolve())
        if sources is None:
            return None
        for locator_class in cls.INNER:
            inner = locator_class.from_function(py_func, py_file)
            if inner is not None:
                return cls(inner, sources)
        return None

    def get_cache_path(self):
        return self._inner.get_cache_path()

    def get_disambiguator(self):
        return self._inner.get_disambiguator()

    def get_source_stamp(self):
        contents = b"".join(path.read_bytes() for path in self._sources)
        return self._inner.get_source_stamp(), hashlib.sha256(contents).hexdigest()


CACHE_IMPL._locator_classes.insert(0, KernelStampedLocator)
KernelStampedLocator.register(__file__, alu, isa)

# The shared kernels, made callable from compiled code and inlined into the loop.
for _kernel in (isa.signed, isa.sext9, alu.direct_base, alu.post_index, alu.add16, alu.compare,
                alu.multiply, alu.divide, alu.branch_taken, alu.copy_combine, alu.shift_count,
                alu.shift):
    register_jitable(inline="always")(_kernel)


def _tables() -> tuple[np.ndarray, ...]:
    """isa.py's tables as int64 arrays: class kind, class cycles, branch increment and
    predicate mask, shift double/left/circular."""
    as_array = lambda values: np.array(values, dtype=np.int64)  # noqa: E731
    return (as_array([KINDS.index(c.kind) for c in isa.CLASSES]),
            as_array([c.cycles for c in isa.CLASSES]),
            as_array([b.increments_x1 for b in isa.BRANCHES]),
            as_array([b.predicates for b in isa.BRANCHES]),
            as_array([s.double for s in isa.SHIFTS]),
            as_array([s.left for s in isa.SHIFTS]),
            as_array([s.circular for s in isa.SHIFTS]))


TABLES = _tables()
NO_PROFILE = np.zeros((1, N_COUNTERS), dtype=np.int64)
NO_SLOTS = np.zeros(1, dtype=np.int64)
NO_FRAME_COUNTS = np.zeros((1, 1, N_COUNTERS), dtype=np.int64)
NO_ADDRESSES = np.zeros(0, dtype=np.int64)
NO_WORDS = np.zeros((1, 0), dtype=np.uint16)
"""What ``Machine.run`` passes for the flight arguments: one frame, no inputs, no recordings."""
SLICE = 10_000_000
"""Instructions per compiled call at most: the loop returns to Python this often (about 30 ms)
so that a KeyboardInterrupt (SIGINT) stops a run promptly, at an instruction boundary."""
# Encoding constants are hardware facts: numba freezes these globals into the compiled code.
P, L, T, X1, X2, E, A = isa.P, isa.L, isa.T, isa.X1, isa.X2, isa.E, isa.A
OV, C = int(Flag.OV), int(Flag.C)
N_INSTR, N_CYCLES = int(Counter.INSTRUCTIONS), int(Counter.CYCLES)
N_MUL, N_DIV, N_SHIFT = int(Counter.MUL), int(Counter.DIV), int(Counter.SHIFT)
MASK = isa.WORD_MASK
DISP_MASK = isa.DISP_MASK
OP_RD, OP_MUL, OP_DIV = isa.OP_RD, isa.OP_MUL, isa.OP_DIV
OP_LDA, OP_AND, OP_ADD, OP_SUB = isa.OP_LDA, isa.OP_AND, isa.OP_ADD, isa.OP_SUB
OP_LDX, OP_CP, OP_STA, OP_IM = isa.OP_LDX, isa.OP_CP, isa.OP_STA, isa.OP_IM
OP_S, OP_B, OP_BC, OP_COPY = isa.OP_S, isa.OP_B, isa.OP_BC, isa.OP_COPY
RESET_OV, INDIRECT_CYCLES = isa.DIRECT_RESET_OV, isa.INDIRECT_CYCLES
MODE_R, MODE_I, MODE_X, MODE_S = isa.MODE_R, isa.MODE_I, isa.MODE_X, isa.MODE_S
MODE_MASK, SHIFT_ILLEGAL = isa.MODE_MASK, isa.SHIFT_ILLEGAL
COPY_PLUS_C, COPY_PLUS_ONE = isa.COPY_PLUS_C, isa.COPY_PLUS_ONE
COPY_CLEAR, COPY_COMPLEMENT = isa.COPY_CLEAR, isa.COPY_COMPLEMENT

# ---- the decode cache: one int64 entry per address, a pure function of (address, word).
# bits 0-15 the word it was decoded from and bit 16 "decoded": an entry is used only while
# memory still holds that word, so any store into code (STA, IM, a handler, Python) makes the
# next fetch there decode afresh; bits 17-32 the static address (the EA of a page-zero or
# P-relative word without I and X, the X2 displacement of a based one, a branch target);
# bits 33-37 the handler (below); bits 38-39 the address mode; bits 40-43 memory cycles.
TAG_BITS, DECODED = 0x1FFFF, 0x10000
FIELD_SHIFT, HANDLER_SHIFT, AMODE_SHIFT, COST_SHIFT = 17, 33, 38, 40
AM_STATIC, AM_BASED, AM_GENERAL = range(3)
"""Address modes: the EA is the static field (or there is no operand address); X2 + the field;
computed at execution (P-relative or page zero with I or X, X2-based with I or X)."""
H_ESCAPE, H_RESET_OV, H_RCPY = 0, 1, 16
"""Handlers: the class op for shifts (2), branches (6), COPY (7) and every memory-reference
class (3-5, 8-15); H_RESET_OV for ``RD X'C0'``; H_RCPY for the plain register copy (``RCPY``,
OR with the destination taken as 0: r = s); H_ESCAPE for whatever goes back to Python."""
RCPY_CODE = isa.COPY_CODE_BY_NAME["RCPY"]
_CACHES: dict[int, np.ndarray] = {}


def decode_cache(memory_words: int) -> np.ndarray:
    """The decode cache for machines of ``memory_words`` (shared: an entry depends only on the
    address, the word and the memory size, and is checked against the word at every fetch)."""
    if memory_words not in _CACHES:
        _CACHES[memory_words] = np.zeros(memory_words, dtype=np.int64)
    return _CACHES[memory_words]


@njit(cache=True)
def _decode(p, w, n, kind, cost):
    """The cache entry of word ``w`` at address ``p`` in a memory of ``n`` words (``kind``,
    ``cost``: its class's kind and cycles)."""
    op = w >> 12
    handler, amode, field = op, AM_STATIC, 0
    if kind == K_MEMORY or kind == K_JUMP:
        if w & MODE_I:
            cost += INDIRECT_CYCLES
        if w & (MODE_I | MODE_X) == 0 and (w & MODE_R or w & MODE_S == 0):
            field = alu.direct_base(w, p, 0)
            if kind == K_MEMORY and field >= n:
                handler = H_ESCAPE
        elif w & (MODE_R | MODE_I | MODE_X) == 0:
            amode, field = AM_BASED, w & DISP_MASK
        else:
            amode = AM_GENERAL
    elif kind == K_DIRECT:
        ok = w & MODE_MASK == 0 and op == OP_RD and w & DISP_MASK == RESET_OV
        handler = H_RESET_OV if ok else H_ESCAPE
    elif kind == K_SHIFT:
        if w & SHIFT_ILLEGAL:
            handler = H_ESCAPE
    elif kind == K_BRANCH:
        field = (p + isa.sext9(w)) & MASK
    elif (w >> 7) & 0x1F == RCPY_CODE and not w & COPY_COMPLEMENT:     # COPY, the kind left
        handler = H_RCPY
    return (w | DECODED | (field << FIELD_SHIFT) | (handler << HANDLER_SHIFT)
            | (amode << AMODE_SHIFT) | (cost << COST_SHIFT))


@njit(cache=True, inline="always")
def _register(number, p, l, t, x1, x2, e, a):
    """A register by its number as a COPY operand: Z reads as 0, P as P_instr + 1."""
    if number == A:
        return a
    if number == E:
        return e
    if number == X1 or number == X2:
        return x1 if number == X1 else x2
    if number == T or number == L:
        return t if number == T else l
    return p if number == P else np.int64(0)


@njit(cache=True, inline="always")
def _tally(table, row, cost, positions, op):
    """Add one instruction's counts to ``table[row]`` (``state.Counter`` columns)."""
    table[row, N_INSTR] += 1
    table[row, N_CYCLES] += cost
    table[row, N_MUL] += 1 if op == OP_MUL else 0
    table[row, N_DIV] += 1 if op == OP_DIV else 0
    table[row, N_SHIFT] += positions


@njit(cache=True, inline="always")
def _end_segment(total, frame_counts, frame, slot, instructions, cycles, muls, divs, shifts):
    """Add a segment's counts to ``total`` and, if it lies in a range (``slot`` >= 0), to
    ``frame_counts[frame, slot]``."""
    total[N_INSTR] += instructions
    total[N_CYCLES] += cycles
    total[N_MUL] += muls
    total[N_DIV] += divs
    total[N_SHIFT] += shifts
    if slot >= 0:
        row = frame_counts[frame, slot]
        row[N_INSTR] += instructions
        row[N_CYCLES] += cycles
        row[N_MUL] += muls
        row[N_DIV] += divs
        row[N_SHIFT] += shifts


def _compiled_loop(profiling: bool):
    """The compiled loop, with or without the per-address profile: ``profiling`` is a constant
    of the closure, so the loop without it has no test for it (numba keys its on-disk cache by
    the closure's values too)."""

    @njit(cache=True)
    def _run(mem, regs, flags, counts, profile, slot_of, frame_counts, ranging,
             input_addresses, input_words, record_addresses, recorded, start, until, budget, frame,
             executed, slice_size, cache, kinds, cycles, br_inc, br_pred, sh_double, sh_left,
             sh_circular):
        """Run frames ``frame`` .. ``len(input_words) - 1``; returns (status, frame, executed).

        A frame starts (when ``executed`` < 0) by writing ``input_words[frame]`` to
        ``input_addresses`` and, if ``start`` >= 0, P := start; it ends when P reaches ``until``
        (checked before each instruction but the frame's first; never if ``until`` < 0), then
        ``recorded[frame]`` gets memory at ``record_addresses``. ``executed`` >= 0 resumes frame
        ``frame`` after that many of its instructions; ``budget`` >= 0 bounds them. After
        ``slice_size`` instructions the call returns STATUS_SLICE (resume with the same arguments).
        ``counts`` is the (1, N_COUNTERS) view of the machine's counters; if ``ranging``,
        ``frame_counts[frame, slot_of[p]]`` gets the counts of the instruction at p, and if this is
        the ``profiling`` loop, ``profile[p]``. ``cache`` is ``decode_cache(len(mem))``.

        Registers, indicators and counters live in local variables and are written back on every
        return; the counts per range are added up at each change of range (and frame end), not per
        instruction."""
        n = mem.shape[0]
        p, l, t = np.int64(regs[P]), np.int64(regs[L]), np.int64(regs[T])
        x1, x2 = np.int64(regs[X1]), np.int64(regs[X2])
        e, a = np.int64(regs[E]), np.int64(regs[A])
        ov, c = np.int64(flags[OV]), np.int64(flags[C])
        # counts of the current segment (a run of instructions in one range of one frame, from its
        # instruction ``first`` on), added to the frame's range and to the totals when it ends
        n_cyc = n_mul = n_div = n_shift = np.int64(0)
        total = np.zeros(N_COUNTERS, dtype=np.int64)
        slot = np.int64(-1)
        left = np.int64(slice_size)                     # instructions this call may still run
        no_budget = budget < 0
        status = STATUS_DONE
        while frame < input_words.shape[0]:
            if executed < 0:
                for j in range(input_addresses.shape[0]):
                    mem[input_addresses[j]] = input_words[frame, j]
                if start >= 0:
                    p = np.int64(start)
                executed = 0
            elif executed > 0 and p == until:           # resumed at the end address
                executed = -1
            first = executed
            if executed >= 0:
                limit = executed + left if no_budget or budget - executed > left else budget
                if executed >= limit:
                    status = STATUS_SLICE if executed < budget or no_budget else STATUS_BUDGET
                    break
                begun = executed
                while True:
                    # ---- fetch (anything the loop does not execute goes back before any change)
                    if p >= n:
                        status = STATUS_ESCAPE
                        break
                    w = np.int64(mem[np.uint64(p)])
                    entry = cache[np.uint64(p)]
                    if entry & TAG_BITS != w | DECODED:
                        op = w >> 12
                        entry = _decode(p, w, n, kinds[op], cycles[op])
                        cache[np.uint64(p)] = entry
                    handler = (entry >> HANDLER_SHIFT) & 31
                    if handler == H_ESCAPE:
                        status = STATUS_ESCAPE
                        break
                    field = (entry >> FIELD_SHIFT) & MASK
                    amode = (entry >> AMODE_SHIFT) & 3
                    if ranging:
                        here = slot_of[np.uint64(p)]
                        if here != slot:
                            _end_segment(total, frame_counts, frame, slot, executed - first, n_cyc,
                                         n_mul, n_div, n_shift)
                            n_cyc = n_mul = n_div = n_shift = 0
                            slot, first = here, executed
                    # ---- operand address (ISA.md 3)
                    ea = field
                    if amode == AM_STATIC:
                        pass
                    elif amode == AM_BASED:
                        ea = (field + x2) & MASK            # alu.direct_base with S = 1, R = 0
                        if ea >= n and handler != OP_B:
                            status = STATUS_ESCAPE
                            break
                    else:
                        ea = alu.direct_base(w, p, x2)
                        if w & MODE_I:
                            if ea >= n:
                                status = STATUS_ESCAPE
                                break
                            ea = np.int64(mem[np.uint64(ea)])
                        ea = alu.post_index(ea, w, x1)
                        if ea >= n and handler != OP_B:
                            status = STATUS_ESCAPE
                            break
                    # ---- execute (ISA.md 5: P := P_instr + 1 first)
                    here_p = p
                    p = (p + 1) & MASK
                    positions = 0
                    if handler == OP_LDA:
                        a = np.int64(mem[np.uint64(ea)])
                    elif handler == OP_MUL:
                        e, a = alu.multiply(a, np.int64(mem[np.uint64(ea)]))
                        n_mul += 1
                    elif handler == OP_STA:
                        mem[np.uint64(ea)] = a
                    elif handler == OP_COPY or handler == H_RCPY:
                        dst = (w >> 4) & 7
                        r = _register(w & 7, p, l, t, x1, x2, e, a)
                        if handler == OP_COPY:
                            if w & COPY_COMPLEMENT:
                                r = (~r) & MASK
                            d = 0 if w & COPY_CLEAR else _register(dst, p, l, t, x1, x2, e, a)
                            carry_in = ((c if w & COPY_PLUS_C else 0)
                                        + (1 if w & COPY_PLUS_ONE else 0))
                            r, sets_indicators, carry, overflow = alu.copy_combine(
                                (w >> 10) & 3, r, d, carry_in)
                            if sets_indicators:
                                c = carry
                                if overflow:
                                    ov = 1
                        if dst == A:
                            a = r
                        elif dst == E:
                            e = r
                        elif dst == X1 or dst == X2:
                            x1, x2 = (r, x2) if dst == X1 else (x1, r)
                        elif dst == T:
                            t = r
                        elif dst == L:
                            l = r
                        elif dst == P:
                            p = r
                    elif handler == OP_S:
                        k = (w >> 5) & 7
                        positions = alu.shift_count(w, x1, x2)
                        e, a, overflow = alu.shift(e, a, positions, sh_double[k] != 0,
                                                   sh_left[k] != 0, sh_circular[k] != 0)
                        if overflow:
                            ov = 1
                        n_shift += positions
                    elif handler == OP_ADD or handler == OP_SUB or handler == OP_IM:
                        operand = np.int64(mem[np.uint64(ea)])
                        if handler == OP_ADD:
                            a, c, overflow = alu.add16(a, operand, 0)
                        elif handler == OP_SUB:
                            a, c, overflow = alu.add16(a, (~operand) & MASK, 1)
                        else:
                            r, c, overflow = alu.add16(operand, 0, 1)
                            mem[np.uint64(ea)] = r
                        if overflow:
                            ov = 1
                    elif handler == OP_BC:
                        k = (w >> 9) & 7
                        if br_inc[k]:
                            x1 = (x1 + 1) & MASK
                        if alu.branch_taken(br_pred[k], ov, c, a, x1, e):
                            p = field
                    elif handler == H_RESET_OV:
                        ov = 0
                    elif handler == OP_B:
                        p = ea
                    elif handler == OP_LDX:
                        x1 = np.int64(mem[np.uint64(ea)])
                    elif handler == OP_AND:
                        a = a & np.int64(mem[np.uint64(ea)])
                    elif handler == OP_CP:
                        c, ov = alu.compare(a, np.int64(mem[np.uint64(ea)]))
                    else:                                   # OP_DIV
                        e, a, failed = alu.divide(e, a, np.int64(mem[np.uint64(ea)]))
                        if failed:
                            ov = 1
                        n_div += 1
                    # ---- count
                    cost = (entry >> COST_SHIFT) & 15
                    n_cyc += cost
                    if profiling:
                        _tally(profile, here_p, cost, positions, w >> 12)
                    executed += 1
                    if p == until:
                        break
                    if executed >= limit:
                        status = STATUS_SLICE if executed < budget or no_budget else STATUS_BUDGET
                        break
                left -= executed - begun
                if status != STATUS_DONE:
                    break
            if executed >= 0:
                _end_segment(total, frame_counts, frame, slot, executed - first, n_cyc, n_mul,
                             n_div, n_shift)
                n_cyc = n_mul = n_div = n_shift = 0
                slot = -1
            for j in range(record_addresses.shape[0]):
                recorded[frame, j] = mem[record_addresses[j]]
            frame += 1
            executed = -1
        if status != STATUS_DONE:
            _end_segment(total, frame_counts, frame, slot, executed - first, n_cyc, n_mul, n_div,
                         n_shift)
        regs[P], regs[L], regs[T], regs[X1], regs[X2], regs[E], regs[A] = p, l, t, x1, x2, e, a
        flags[OV], flags[C] = ov, c
        for k in range(N_COUNTERS):
            counts[0, k] += total[k]
        return status, frame, executed

    return _run


LOOPS = (_compiled_loop(False), _compiled_loop(True))
"""The loop without and with the profile (``Machine.enable_profile``)."""


def run(m: MachineState, *, start: int = -1, until: int = -1, budget: int = -1, frame: int = 0,
        executed: int = 0, input_addresses: np.ndarray = NO_ADDRESSES,
        input_words: np.ndarray = NO_WORDS, record_addresses: np.ndarray = NO_ADDRESSES,
        recorded: np.ndarray = NO_WORDS, slot_of: np.ndarray | None = None,
        frame_counts: np.ndarray = NO_FRAME_COUNTS, slice_size: int | None = None
        ) -> tuple[int, int, int]:
    """One compiled ``_run`` call (``LOOPS``) over machine ``m`` (arguments as there; -1 =
    none). The arrays must be C-contiguous int64 (addresses, slots, counts) and uint16
    (words); the caller (``tiers.run_machine``, ``frames.run_frames``) has checked them."""
    profiling = m.profile is not None
    return LOOPS[profiling](
        m.mem, m.regs, m.flags, m.counts.reshape(1, N_COUNTERS),
        m.profile if profiling else NO_PROFILE, NO_SLOTS if slot_of is None else slot_of,
        frame_counts, slot_of is not None, input_addresses, input_words, record_addresses,
        recorded, start, until, budget, frame, executed,
        SLICE if slice_size is None else slice_size, decode_cache(m.memory_words), *TABLES)
