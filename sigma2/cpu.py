"""The readable reference interpreter: ``step()`` executes one instruction
(docs/isa.md#effective-address).

It decodes with ``isa.decode``, checks and finds the operand with one small function per kind
(``PREPARE``), and executes with ``semantics.execute``, the one statement of what each
instruction does, which the compiled engines compile in. The [A] rules of docs/isa.md#evidence are
tagged ``[A: <key>]`` at their one place here, in ``semantics.py`` or in ``alu.py`` (see
``isa.ASSUMPTIONS``). ``fast.py`` and the translator decode on their own (``predecode.py``) and
must agree with this module bit for bit; the differential tests hold them to that.

Fault discipline (docs/isa.md#fault-atomic): all checks that can fault (fetch, undefined word,
indirect pointer and operand address outside memory, direct-control code with no handler) happen
before any state changes, so a ``MachineFault`` leaves the machine exactly as it was.
"""
from __future__ import annotations

from typing import Callable

from sigma2 import alu, isa, semantics
from sigma2.disasm import disassemble
from sigma2.errors import MachineFault
from sigma2.state import Flag, MachineState, StopReason
from sigma2.timing import instruction_cycles

P, L, T, X1, X2, E, A = isa.P, isa.L, isa.T, isa.X1, isa.X2, isa.E, isa.A
REGISTERS = (P, L, T, X1, X2, E, A)
"""``semantics.execute``'s register order."""
OV, C = Flag.OV, Flag.C
StepCost = tuple[int, int, int, int, int]
"""What one instruction adds to each counter, in ``state.Counter`` order."""


def fault(p: int, word: int, reason: str) -> MachineFault:
    return MachineFault(p, word, disassemble(word), reason)


# ------------------------------------------------------- addressing (docs/isa.md#effective-address)
def effective_address(m: MachineState, p: int, dec: isa.Decoded) -> int:
    """EA of a memory-reference word at ``p``: base (P-relative, page zero or X2), one level of
    indirection [A: single-indirection], then post-indexing by X1; all mod 2^16."""
    base = alu.direct_base(dec.word, p, int(m.regs[X2]) if dec.s else 0)   # X2 read if used
    if dec.i:
        need_memory(m, p, dec.word, base, "indirect pointer")
        base = int(m.mem[base])
    return alu.post_index(base, dec.word, int(m.regs[X1])) if dec.x else base


def need_memory(m: MachineState, p: int, word: int, address: int, what: str) -> None:
    if address >= m.memory_words:
        raise fault(p, word, f"{what} address {address:04X} is outside memory "
                             f"(0..{m.memory_words - 1:04X})")


# ------------------------------------------------------------------ what each kind needs first
# (check and find the operand: may fault, changes nothing) -> (handler, EA or branch target)
def prepare_memory(m: MachineState, p: int, dec: isa.Decoded):
    """The EA of a memory-reference word, checked against the memory size."""
    ea = effective_address(m, p, dec)
    need_memory(m, p, dec.word, ea, "operand")
    return dec.op, ea


def prepare_jump(m: MachineState, p: int, dec: isa.Decoded):
    return dec.op, effective_address(m, p, dec)


def prepare_branch(m: MachineState, p: int, dec: isa.Decoded):
    return dec.op, isa.relative_target(dec, p)


def prepare_register(m: MachineState, p: int, dec: isa.Decoded):
    """A shift or a COPY: no operand address."""
    return dec.op, 0


def prepare_direct(m: MachineState, p: int, dec: isa.Decoded):
    """Validate an RD/WD before execution: ``RD X'C0'`` (``semantics.H_RESET_OV``), or the
    program's handler for its code (raises if none)."""
    if dec.word & isa.MODE_MASK:
        raise fault(p, dec.word, "memory-addressed I/O is not emulated in version 1")
    if (dec.op, dec.d) == (isa.OP_RD, isa.DIRECT_RESET_OV):
        return semantics.H_RESET_OV, 0
    if isa.is_smp(dec.word):
        raise fault(p, dec.word, isa.SMP_NOT_MODELLED)
    handler = m.direct_handlers.get((dec.op, dec.d))
    if handler is None:
        raise fault(p, dec.word, "direct-control function with no handler")
    return handler, 0


PREPARE = {isa.KIND_MEMORY: prepare_memory, isa.KIND_JUMP: prepare_jump,
           isa.KIND_BRANCH: prepare_branch, isa.KIND_COPY: prepare_register,
           isa.KIND_SHIFT: prepare_register, isa.KIND_DIRECT: prepare_direct}


# ------------------------------------------------------------------ the step
def _execute(m: MachineState, handler: int, word: int, ea: int) -> tuple[int, int]:
    """``semantics.execute_counted`` on the machine's registers (P already P_instr + 1), its
    store written; returns the shift positions (for the timing model) and the events (for a
    profile, ``semantics.EVENTS``)."""
    regs, flags = m.regs, m.flags
    ew = int(m.mem[ea]) if handler in semantics.READS else 0
    (regs[P], regs[L], regs[T], regs[X1], regs[X2], regs[E], regs[A], flags[OV], flags[C], store,
     positions, events) = semantics.execute_counted(
        handler, word, ea, ew, *(int(regs[r]) for r in REGISTERS), int(flags[OV]),
        int(flags[C]))
    if handler in semantics.STORES:
        m.mem[ea] = store
    return positions, events


def step(m: MachineState) -> StepCost:
    """Execute the instruction at P (docs/isa.md#p-advance: P ← P_instr + 1 before the instruction
    acts); return what it added to the counters (``Counter`` order)."""
    p = m.p
    if p >= m.memory_words:
        raise MachineFault(p, None, "", f"instruction fetch outside memory "
                                        f"(0..{m.memory_words - 1:04X})")
    word = int(m.mem[p])
    dec = isa.decode(word)
    if not dec.defined:
        raise fault(p, word, "undefined instruction")
    handler, ea = PREPARE[dec.kind](m, p, dec)
    m.regs[P] = (p + 1) & isa.WORD_MASK
    if callable(handler):               # the embedding program's direct-control handler
        handler(m)
        positions = events = 0
    else:
        positions, events = _execute(m, handler, word, ea)
    cost = (1, instruction_cycles(dec), dec.op == isa.OP_MUL, dec.op == isa.OP_DIV, positions)
    m.counts += cost
    if m.profile is not None:
        m.profile[p] += cost
        m.events[p] += [(events >> k) & 1 for k in range(semantics.N_EVENTS)]
    return cost


def run_reference(m: MachineState, until: int | None, budget: int | None,
                  on_step: Callable[[int, int | None], None] | None = None) -> StopReason:
    """``Machine.run(fast=False)``: step until the breakpoint (not checked before the first
    instruction) or the budget is reached; the breakpoint is tested first. ``on_step(p, word)``,
    if given, is called after each instruction (a tracer)."""
    executed = 0
    while True:
        p = m.p
        if until is not None and executed and p == until:
            return StopReason.BREAKPOINT
        if budget is not None and executed >= budget:
            return StopReason.BUDGET
        if on_step is None:
            step(m)
        else:
            word = int(m.mem[p]) if p < m.memory_words else None
            step(m)
            on_step(p, word)
        executed += 1
