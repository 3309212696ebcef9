"""What each instruction does to the registers: ``execute``, written once (docs/isa.md#semantics).

Every engine executes an instruction with this one function: ``cpu.py`` calls it as it is,
``fast.py`` compiles it inline into its loop (numba), and the block translator links it into
its code, compiled by numba to LLVM IR once per handler (``kernels.py``), with each word's
fields as constants. The engines differ only in how they fetch, decode, check and sequence
instructions; the arithmetic is ``alu.py``'s.

``execute(handler, w, ea, ew, p, l, t, x1, x2, e, a, ov, c)`` takes

- ``handler``: what to execute (``HANDLERS``): the class op of ``w``, ``H_RESET_OV`` (the op of
  RD, which only ``RD X'C0'`` reaches) or ``H_RCPY`` (the plain register copy, a shortcut the
  compiled engines decode); ``w`` the instruction word;
- ``ea``: the operand address (the memory-reference classes and B) or the branch target
  (BC, P_instr + sext9); ``ew``: the operand word M[EA] for the classes in ``READS``, else 0;
- the registers P L T X1 X2 E A and the indicators OV C, with P = P_instr + 1
(docs/isa.md#p-advance);

and returns ``(p, l, t, x1, x2, e, a, ov, c, store, positions)``: the registers after the
instruction, the word to store at EA (for the classes in ``STORES``) and the shift positions
(counted for the timing model). All are ints (words 0..FFFF, indicators 0/1).

``execute_counted`` is the same function with a twelfth result, ``events``: the bits of
``EVENTS`` that the instruction raised, what a per-address profile counts (``Machine.events``;
the profiled loop and the profiled translated code count them from it). ``execute`` is it with
``events`` dropped, so the engines that do not count (the unprofiled loop and translated code)
compile the events away.
"""
from __future__ import annotations

from sigma2 import alu, isa

H_ESCAPE, H_RESET_OV, H_RCPY = isa.OP_WD, isa.OP_RD, 16
"""Handlers besides the class ops: H_ESCAPE (the op of WD) for whatever the compiled engines
hand back to Python (direct control, faults), H_RESET_OV (the op of RD) for ``RD X'C0'``,
H_RCPY for ``RCPY`` (COPY with OR, the destination operand taken as 0, no complement: r = s)."""
HANDLERS = tuple(c.op for c in isa.CLASSES if c.kind != isa.KIND_DIRECT) + (H_RESET_OV, H_RCPY)
"""Every handler ``execute`` executes."""
READS = frozenset(c.op for c in isa.CLASSES if c.kind == isa.KIND_MEMORY)
"""Handlers that read their operand word M[EA] (``ew``)."""
STORES = frozenset((isa.OP_STA, isa.OP_IM))
"""Handlers that write their result to M[EA] (``store``)."""
RCPY_CODE = isa.COPY_CODE_BY_NAME["RCPY"]
EVENTS = ("overflow", "shift_loss")
"""What a profile counts per address, column k for bit ``1 << k`` of ``events``:
``overflow``: the instruction's own result set OV (an ADD/SUB/IM or COPY add whose signed sum
is outside -32768..32767, an arithmetic left shift that overflows, a failed DIV, a CP whose
comparison result A < EW is 1), whatever OV was before (OV is sticky: a count of OV rising
from 0 to 1 would miss an overflow while OV is still set); ``shift_loss``: a shift that lost
significant bits (an arithmetic left shift that moved a bit other than the sign out of the
sign position, ``alu.shift``; each of these is an ``overflow`` too, by alu.shift's rule)."""
EV_OVERFLOW, EV_SHIFT_LOSS = 1, 2
N_EVENTS = len(EVENTS)

# isa.py's tables as tuples of ints (what numba indexes at run time and freezes as constants)
BRANCH_INCREMENTS = tuple(int(b.increments_x1) for b in isa.BRANCHES)
BRANCH_PREDICATES = tuple(b.predicates for b in isa.BRANCHES)
SHIFT_DOUBLE = tuple(int(s.double) for s in isa.SHIFTS)
SHIFT_LEFT = tuple(int(s.left) for s in isa.SHIFTS)
SHIFT_CIRCULAR = tuple(int(s.circular) for s in isa.SHIFTS)
P, L, T, X1, X2, E, A = isa.P, isa.L, isa.T, isa.X1, isa.X2, isa.E, isa.A
MASK = isa.WORD_MASK


def read_register(number, p, l, t, x1, x2, e, a):
    """A register by its number as a COPY operand: Z reads as 0, P as P_instr + 1 (``p``)."""
    if number == A:
        return a
    if number == E:
        return e
    if number == X1 or number == X2:
        return x1 if number == X1 else x2
    if number == T or number == L:
        return t if number == T else l
    return p if number == P else 0


def write_register(number, r, p, l, t, x1, x2, e, a):
    """The registers P L T X1 X2 E A with register ``number`` set to ``r``; Z discards it."""
    return (r if number == P else p, r if number == L else l, r if number == T else t,
            r if number == X1 else x1, r if number == X2 else x2, r if number == E else e,
            r if number == A else a)


def execute(handler, w, ea, ew, p, l, t, x1, x2, e, a, ov, c):
    """Execute ``w`` (see the module docstring): ``execute_counted`` without its events."""
    p, l, t, x1, x2, e, a, ov, c, store, positions, _ = execute_counted(
        handler, w, ea, ew, p, l, t, x1, x2, e, a, ov, c)
    return p, l, t, x1, x2, e, a, ov, c, store, positions


def execute_counted(handler, w, ea, ew, p, l, t, x1, x2, e, a, ov, c):
    """Execute ``w`` (see the module docstring); the registers, store, positions and events.
    C is set or cleared by each instruction that produces it; OV is sticky: an instruction that
    can overflow sets it when it does, CP replaces it and ``RD X'C0'`` clears it
    [A: sticky-ov, recomputed-c]."""
    store = positions = events = 0
    if handler == isa.OP_LDA:
        a = ew
    elif handler == isa.OP_MUL:                   # E:A := A x EW (alu.multiply)
        e, a = alu.multiply(a, ew)
    elif handler == isa.OP_STA:
        store = a
    elif handler == isa.OP_COPY or handler == H_RCPY:
        # r = f(s, d) + m*C + c (alu.copy_combine); P reads as P_instr + 1, Z as 0
        r = read_register(w & 7, p, l, t, x1, x2, e, a)
        dst = (w >> 4) & 7
        if handler == isa.OP_COPY:
            if w & isa.COPY_COMPLEMENT:
                r = (~r) & MASK
            d = 0 if w & isa.COPY_CLEAR else read_register(dst, p, l, t, x1, x2, e, a)
            carry_in = (c if w & isa.COPY_PLUS_C else 0) + (1 if w & isa.COPY_PLUS_ONE else 0)
            r, sets_indicators, carry, overflow = alu.copy_combine((w >> 10) & 3, r, d,
                                                                   carry_in)
            if sets_indicators:
                c, ov, events = carry, ov | overflow, overflow * EV_OVERFLOW
        p, l, t, x1, x2, e, a = write_register(dst, r, p, l, t, x1, x2, e, a)
    elif handler == isa.OP_S:                     # A or E:A (alu.shift)
        k = (w >> 5) & 7
        positions = alu.shift_count(w, x1, x2)
        e, a, overflow = alu.shift(e, a, positions, SHIFT_DOUBLE[k] != 0, SHIFT_LEFT[k] != 0,
                                   SHIFT_CIRCULAR[k] != 0)
        ov |= overflow
        events = overflow * (EV_OVERFLOW | EV_SHIFT_LOSS)
    elif handler == isa.OP_ADD:
        a, c, overflow = alu.add16(a, ew, 0)
        ov |= overflow
        events = overflow * EV_OVERFLOW
    elif handler == isa.OP_SUB:                   # A + ~EW + 1: C = 1 means no borrow
        a, c, overflow = alu.add16(a, (~ew) & MASK, 1)
        ov |= overflow
        events = overflow * EV_OVERFLOW
    elif handler == isa.OP_IM:                    # M[EA] := EW + 1, the indicators of an add
        store, c, overflow = alu.add16(ew, 0, 1)
        ov |= overflow
        events = overflow * EV_OVERFLOW
    elif handler == isa.OP_BC:
        # BIX/BXNO/BXNC first add 1 to X1, changing no indicator; no branch changes OV
        # [A: bno-keeps-ov]
        k = (w >> 9) & 7
        if BRANCH_INCREMENTS[k]:
            x1 = (x1 + 1) & MASK
        if alu.branch_taken(BRANCH_PREDICATES[k], ov, c, a, x1, e):
            p = ea
    elif handler == H_RESET_OV:                   # RD X'C0': clear OV, nothing else [L]
        ov = 0
    elif handler == isa.OP_B:
        p = ea
    elif handler == isa.OP_LDX:
        x1 = ew
    elif handler == isa.OP_AND:
        a = a & ew
    elif handler == isa.OP_CP:                    # OV replaced (alu.compare)
        c, ov = alu.compare(a, ew)
        events = ov * EV_OVERFLOW
    else:                                         # DIV: a failed division sets OV, keeps E, A
        e, a, failed = alu.divide(e, a, ew)
        ov |= failed
        events = failed * EV_OVERFLOW
    return p, l, t, x1, x2, e, a, ov, c, store, positions, events
