"""The compiled interpreter: one numba loop over a ``job.Job`` (the machine's own arrays).

It produces the same memory, registers, indicators and counters as ``cpu.py`` (the differential
tests hold it to that). It decodes with ``predecode.entry`` (each word once, into the decode
cache: an entry holds the word it was decoded from, so a store into code is seen at the next
fetch there) and executes with ``semantics.execute``, both compiled inline: its dispatch
(``_STEPS``) is made from ``semantics.HANDLERS``, one case per handler, each ``execute``
specialised to its handler; registers, indicators and counters are local variables, written
back on every return. One compiled loop (``_run``, in ``LOOPS`` without and with the
per-address profile, which also counts each address's ``semantics.EVENTS`` by
``semantics.execute_counted``) serves ``Machine.run`` and ``frames.run_frames`` alike
(``tiers.drive``).
Its on-disk cache is stamped with the sources compiled in (``jit.StampedLocator``), so it
never runs a stale copy of them.

Whatever the loop does not execute itself it hands back to Python *before* touching any state
(``job.STATUS_ESCAPE``): a direct-control code other than ``RD X'C0'`` (embedding programs'
handlers), an undefined word, memory-addressed I/O, or an address outside a memory smaller than
64K. ``tiers.drive`` then executes that one instruction with ``cpu.step``, which runs the
handler or raises the very same ``MachineFault``, and resumes the loop.
"""
from __future__ import annotations

import numpy as np
from numba import njit
from numba.extending import register_jitable

from sigma2 import alu, isa, jit, predecode, semantics, state
from sigma2 import job as layout
from sigma2.job import (
    BUDGET,
    EXECUTED,
    FRAME,
    RANGING,
    STATUS_BUDGET,
    STATUS_DONE,
    STATUS_ESCAPE,
    STATUS_SLICE,
    UNTIL,
)
from sigma2.state import N_COUNTERS, Counter, Flag, MachineState

jit.StampedLocator.register(__file__, *jit.KERNEL_MODULES, layout, state)
SLICE = 10_000_000
"""Instructions per compiled call at most: the loop returns to Python this often (about 30 ms)
so that a KeyboardInterrupt (SIGINT) stops a run promptly, at an instruction boundary."""
# numba freezes these globals into the compiled code (hardware facts and table layouts)
P, L, T, X1, X2, E, A = isa.P, isa.L, isa.T, isa.X1, isa.X2, isa.E, isa.A
OV, C = int(Flag.OV), int(Flag.C)
N_INSTR, N_CYCLES = int(Counter.INSTRUCTIONS), int(Counter.CYCLES)
N_MUL, N_DIV, N_SHIFT = int(Counter.MUL), int(Counter.DIV), int(Counter.SHIFT)
MASK = isa.WORD_MASK
TAG_BITS, DECODED = predecode.TAG_BITS, predecode.DECODED
AM_STATIC, AM_BASED = predecode.AM_STATIC, predecode.AM_BASED
H_ESCAPE = predecode.H_ESCAPE


@njit(cache=True, inline="always")
def _tally(table, row, cost, positions, op):
    """Add one instruction's counts to ``table[row]`` (``state.Counter`` columns)."""
    table[row, N_INSTR] += 1
    table[row, N_CYCLES] += cost
    table[row, N_MUL] += 1 if op == isa.OP_MUL else 0
    table[row, N_DIV] += 1 if op == isa.OP_DIV else 0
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


def _step(handlers: tuple[int, ...], counted: bool):
    """The loop's execution step, one case per handler of ``handlers`` (the loop's dispatch,
    made from ``semantics.HANDLERS``): ``semantics.execute`` with the handler a constant (so
    that LLVM folds it to that handler's case) and the counts it adds (MULs, DIVs, shift
    positions). ``step(handler, w, ea, ew, p, l, t, x1, x2, e, a, ov, c, muls, divs, shifts)``
    returns the registers, indicators and counts after the instruction, the word to store,
    whether to store it and, if ``counted`` (the profiled loop), the instruction's events
    (``semantics.execute_counted``; else 0). (No array goes through the cases: numba counts
    references to an array passed on, which costs more than the whole step.)"""
    h = handlers[0]
    stores = int(h in semantics.STORES)
    mul, div = int(h == isa.OP_MUL), int(h == isa.OP_DIV)
    rest = _step(handlers[1:], counted) if len(handlers) > 1 else None

    def step(handler, w, ea, ew, p, l, t, x1, x2, e, a, ov, c, muls, divs, shifts):
        if rest is None or handler == h:
            if counted:
                p, l, t, x1, x2, e, a, ov, c, store, positions, events = (
                    semantics.execute_counted(h, w, ea, ew, p, l, t, x1, x2, e, a, ov, c))
            else:
                p, l, t, x1, x2, e, a, ov, c, store, positions = semantics.execute(
                    h, w, ea, ew, p, l, t, x1, x2, e, a, ov, c)
                events = 0
            return (p, l, t, x1, x2, e, a, ov, c, muls + mul, divs + div, shifts + positions,
                    store, stores, events)
        return rest(handler, w, ea, ew, p, l, t, x1, x2, e, a, ov, c, muls, divs, shifts)
    return register_jitable(forceinline=True)(step)


_STEPS = (_step(semantics.HANDLERS, False), _step(semantics.HANDLERS, True))
"""The step of the loop without and with the profile."""


@njit(cache=True, inline="always")
def _tally_events(table, row, events):
    """Add one instruction's events (``semantics.EVENTS`` bits) to ``table[row]``."""
    for k in range(table.shape[1]):
        table[row, k] += (events >> k) & 1


def _compiled_loop(profiling: bool):
    """The compiled loop, with or without the per-address profile: ``profiling`` is a constant
    of the closure, so the loop without it has no test for it (numba keys its on-disk cache by
    the closure's values too)."""
    step = _STEPS[profiling]

    @njit(cache=True)
    def _run(job, slice_size):
        """Run ``job`` (``job.py``) for ``slice_size`` instructions at most; its status.

        Registers, indicators and counters live in local variables and are written back on every
        return; the counts per range are added up at each change of range (and frame end), not per
        instruction."""
        mem, regs, flags, cache, control = job.mem, job.regs, job.flags, job.cache, job.control
        slot_of, frame_counts, profile, events_of = (job.slot_of, job.frame_counts, job.profile,
                                                     job.events)
        until, budget = control[UNTIL], control[BUDGET]
        frame, executed, ranging = control[FRAME], control[EXECUTED], control[RANGING] != 0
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
        while frame < job.input_words.shape[0]:
            if executed < 0:
                p = np.int64(layout.begin_frame(job, frame, p))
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
                        entry = predecode.entry(p, w, n)
                        cache[np.uint64(p)] = entry
                    handler = (entry >> predecode.HANDLER_SHIFT) & 31
                    if handler == H_ESCAPE:
                        status = STATUS_ESCAPE
                        break
                    if ranging:
                        here = slot_of[np.uint64(p)]
                        if here != slot:
                            _end_segment(total, frame_counts, frame, slot, executed - first,
                                         n_cyc, n_mul, n_div, n_shift)
                            n_cyc = n_mul = n_div = n_shift = 0
                            slot, first = here, executed
                    # ---- operand address (docs/isa.md#effective-address)
                    ea = (entry >> predecode.FIELD_SHIFT) & MASK
                    amode = (entry >> predecode.AMODE_SHIFT) & 3
                    if amode == AM_STATIC:
                        pass
                    elif amode == AM_BASED:
                        ea = alu.direct_base(w, p, x2)
                        if ea >= n and handler != isa.OP_B:
                            status = STATUS_ESCAPE
                            break
                    else:
                        ea = alu.direct_base(w, p, x2)
                        if w & isa.MODE_I:
                            if ea >= n:
                                status = STATUS_ESCAPE
                                break
                            ea = np.int64(mem[np.uint64(ea)])
                        ea = alu.post_index(ea, w, x1)
                        if ea >= n and handler != isa.OP_B:
                            status = STATUS_ESCAPE
                            break
                    # ---- execute (docs/isa.md#p-advance: P := P_instr + 1 first)
                    here_p, shifted = p, n_shift
                    ew = np.int64(mem[np.uint64(ea if ea < n else 0)])  # (for READS handlers)
                    (p, l, t, x1, x2, e, a, ov, c, n_mul, n_div, n_shift, store, stores,
                     events) = step(handler, w, ea, ew, (p + 1) & MASK, l, t, x1, x2, e, a, ov,
                                    c, n_mul, n_div, n_shift)
                    if stores:
                        mem[np.uint64(ea)] = store
                    # ---- count
                    cost = (entry >> predecode.COST_SHIFT) & 15
                    n_cyc += cost
                    if profiling:
                        _tally(profile, here_p, cost, n_shift - shifted, w >> 12)
                        _tally_events(events_of, here_p, events)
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
                _end_segment(total, frame_counts, frame, slot, executed - first, n_cyc,
                             n_mul, n_div, n_shift)
                n_cyc = n_mul = n_div = n_shift = 0
                slot = -1
            layout.end_frame(job, frame)
            frame += 1
            executed = -1
        if status != STATUS_DONE:
            _end_segment(total, frame_counts, frame, slot, executed - first, n_cyc, n_mul,
                         n_div, n_shift)
        regs[P], regs[L], regs[T], regs[X1], regs[X2], regs[E], regs[A] = p, l, t, x1, x2, e, a
        flags[OV], flags[C] = ov, c
        for k in range(N_COUNTERS):
            job.counts[k] += total[k]
        control[FRAME], control[EXECUTED] = frame, executed
        return status

    return _run


LOOPS = (_compiled_loop(False), _compiled_loop(True))
"""The loop without and with the profile (``Machine.enable_profile``)."""


def run_interpreted(m: MachineState, job, slice_size: int = SLICE) -> int:
    """One compiled call (``LOOPS``) of ``job`` on machine ``m``: its status (``job.py``)."""
    return LOOPS[m.profile is not None](job, slice_size)
