"""LLVM IR for the translated blocks (``blocks.py``): functions that run them.

``generate`` writes one module with a function per region of blocks (``regions``: at most
``REGION_BLOCKS`` blocks each), ``run_blocks_R``, in the C calling convention:

    int64 run_blocks_R(int64 *state, uint16 *mem, int64 *frame_counts, int64 *total,
                       int8 *valid, int32 *block_at)

``state`` holds P L T X1 X2 E A OV C (``STATE``), the frame's instructions so far
(``EXECUTED``), the number it may reach (``LIMIT``) and the offset of the frame's first row in
``frame_counts`` (``ROW``, in int64 elements). From P the function runs block after block of
its region while the next one is valid (``valid[b]``: its words still hold what they were
translated from) and fits under the limit, and returns, registers written back:

- ``AT_END``: P reached the frame's end address after a block;
- ``NO_BLOCK``: no valid block of this region starts at P, or it does not fit (the caller
  goes on in another region, or interprets one instruction);
- ``CODE_STORE``: a store hit a word of the running block (``block_at``: the block of each
  address, -1 for none); P is the word after it. A store into another block marks that one
  stale (``valid``).

Each block adds its static counts (instructions, cycles, MULs, DIVs, fixed shift positions) to
its range's row of ``frame_counts`` and to ``total`` as it ends; indexed shift counts are
added as they happen.

The arithmetic is ``alu.py``'s, written out as IR with each word's constant fields folded in:
``tests/test_codegen.py`` holds every emitted operation to its kernel (exhaustively where the
operands are 16-bit), and ``tests/test_translate.py`` whole programs to both interpreters.
Change a kernel, and those tests show what to change here.
"""
from __future__ import annotations

from llvmlite import ir

from sigma2 import blocks, fast, isa
from sigma2.state import N_COUNTERS

I8, I16, I32, I64 = ir.IntType(8), ir.IntType(16), ir.IntType(32), ir.IntType(64)
SIGNATURE = ir.FunctionType(I64, [I64.as_pointer(), I16.as_pointer(), I64.as_pointer(),
                                  I64.as_pointer(), I8.as_pointer(), I32.as_pointer()])
STATE = ("p", "l", "t", "x1", "x2", "e", "a", "ov", "c")
EXECUTED, LIMIT, ROW = len(STATE), len(STATE) + 1, len(STATE) + 2
STATE_WORDS = ROW + 1
AT_END, NO_BLOCK, CODE_STORE = range(3)
FUNCTION = "run_blocks"
ADDRESSED = frozenset(c.op for c in isa.CLASSES if c.kind in (isa.KIND_MEMORY, isa.KIND_JUMP))
"""The handlers with an operand address (the memory-reference classes and B)."""
REGISTER_NAMES = {isa.A: "a", isa.E: "e", isa.X1: "x1", isa.X2: "x2", isa.T: "t", isa.L: "l"}
"""COPY operand registers held in a variable (Z reads 0, P reads P_instr + 1)."""
N_INSTR, N_CYCLES, N_MUL, N_DIV, N_SHIFT = (fast.N_INSTR, fast.N_CYCLES, fast.N_MUL,
                                            fast.N_DIV, fast.N_SHIFT)


def _c(value: int) -> ir.Constant:
    return ir.Constant(I64, value)


class _Function:
    """The builder of one ``run_blocks_R``: variables in allocas (LLVM's mem2reg makes them
    registers), one exit that writes them back."""

    def __init__(self, module: ir.Module, name: str):
        self.fn = ir.Function(module, SIGNATURE, name)
        for arg in self.fn.args:
            arg.add_attribute("noalias")
        self.state, self.mem, self.frame_counts, self.total, self.valid, self.block_at = \
            self.fn.args
        self.b = ir.IRBuilder(self.fn.append_basic_block("entry"))
        self.var = {name: self.b.alloca(I64, name=name) for name in STATE + ("executed",
                                                                             "status")}
        for index, name in enumerate(STATE + ("executed",)):
            self.set(name, self.b.load(self.b.gep(self.state, [_c(index)])))
        self.limit = self.b.load(self.b.gep(self.state, [_c(LIMIT)]))
        self.row = self.b.load(self.b.gep(self.state, [_c(ROW)]))
        self.exit = self.fn.append_basic_block("exit")

    # ---- variables, memory
    def get(self, name: str) -> ir.Value:
        return self.b.load(self.var[name])

    def set(self, name: str, value: ir.Value) -> None:
        self.b.store(value, self.var[name])

    def assign(self, **values: ir.Value) -> None:
        """Set several variables."""
        for name, value in values.items():
            self.set(name, value)

    def load(self, address: ir.Value) -> ir.Value:
        return self.b.zext(self.b.load(self.b.gep(self.mem, [address])), I64)

    def store(self, address: ir.Value, value: ir.Value) -> None:
        self.b.store(self.b.trunc(value, I16), self.b.gep(self.mem, [address]))

    def count(self, slot: int, k: int, amount: ir.Value) -> None:
        """Add ``amount`` to counter ``k`` of range ``slot`` of the frame, and to the total."""
        b = self.b
        for base, offset in ((self.frame_counts, b.add(self.row, _c(slot * N_COUNTERS + k))),
                             (self.total, _c(k))):
            target = b.gep(base, [offset])
            b.store(b.add(b.load(target), amount), target)

    def leave(self, status: int, p: ir.Value | None = None) -> None:
        """Return ``status`` (after setting P to ``p``)."""
        if p is not None:
            self.set("p", p)
        self.set("status", _c(status))
        self.b.branch(self.exit)

    def finish(self) -> None:
        """The exit: registers and executed written back."""
        self.b.position_at_end(self.exit)
        for index, name in enumerate(STATE + ("executed",)):
            self.b.store(self.get(name), self.b.gep(self.state, [_c(index)]))
        self.b.ret(self.get("status"))

    # ---- arithmetic (alu.py)
    def mask(self, value: ir.Value) -> ir.Value:
        return self.b.and_(value, _c(isa.WORD_MASK))

    def signed(self, word: ir.Value) -> ir.Value:
        """isa.signed."""
        return self.b.sub(self.b.xor(word, _c(isa.SIGN_BIT)), _c(isa.SIGN_BIT))

    def flag(self, condition: ir.Value) -> ir.Value:
        return self.b.zext(condition, I64)

    def add16(self, a: ir.Value, b: ir.Value, carry_in: ir.Value
              ) -> tuple[ir.Value, ir.Value, ir.Value]:
        """alu.add16: (sum, carry, overflow)."""
        total = self.b.add(self.b.add(a, b), carry_in)
        true_sum = self.b.add(self.b.add(self.signed(a), self.signed(b)), carry_in)
        overflow = self.b.or_(self.b.icmp_signed("<", true_sum, _c(-0x8000)),
                              self.b.icmp_signed(">", true_sum, _c(0x7FFF)))
        return (self.mask(total), self.flag(self.b.icmp_unsigned(">", total, _c(isa.WORD_MASK))),
                self.flag(overflow))

    def sticky_ov(self, overflow: ir.Value) -> None:
        """OV := OV | overflow (rule sticky-ov)."""
        self.set("ov", self.b.or_(self.get("ov"), overflow))

    def multiply(self, a: ir.Value, ew: ir.Value) -> tuple[ir.Value, ir.Value]:
        """alu.multiply: (E, A)."""
        product = self.b.mul(self.signed(a), self.signed(ew))
        return self.mask(self.b.ashr(product, _c(16))), self.mask(product)

    def divide(self, e: ir.Value, a: ir.Value, ew: ir.Value
               ) -> tuple[ir.Value, ir.Value, ir.Value]:
        """alu.divide: (E, A, failed); the quotient toward zero (LLVM's sdiv), the remainder
        with the dividend's sign (srem)."""
        b = self.b
        raw = b.or_(b.shl(e, _c(16)), a)
        dividend = b.sub(b.xor(raw, _c(0x80000000)), _c(0x80000000))
        divisor = self.signed(ew)
        zero = b.icmp_signed("==", divisor, _c(0))
        safe = b.select(zero, _c(1), divisor)
        quotient = b.sdiv(dividend, safe)
        failed = b.or_(zero, b.or_(b.icmp_signed("<", quotient, _c(-0x8000)),
                                   b.icmp_signed(">", quotient, _c(0x7FFF))))
        remainder = b.sub(dividend, b.mul(quotient, safe))
        return (b.select(failed, e, self.mask(remainder)),
                b.select(failed, a, self.mask(quotient)), self.flag(failed))

    def compare(self, a: ir.Value, ew: ir.Value) -> tuple[ir.Value, ir.Value]:
        """alu.compare: (C, OV) (rule cp-indicators)."""
        return (self.flag(self.b.icmp_signed("==", a, ew)),
                self.flag(self.b.icmp_signed("<", self.signed(a), self.signed(ew))))

    def branch_taken(self, predicates: int) -> ir.Value:
        """alu.branch_taken for a constant predicate mask (an i1)."""
        b, sign = self.b, _c(isa.SIGN_BIT)
        tests = []
        if predicates & isa.PRED_NO_OV:
            tests.append(b.icmp_signed("==", self.get("ov"), _c(0)))
        if predicates & isa.PRED_NO_C:
            tests.append(b.icmp_signed("==", self.get("c"), _c(0)))
        if predicates & isa.PRED_A_ZERO:
            tests.append(b.icmp_signed("==", self.get("a"), _c(0)))
        for bit, name in ((isa.PRED_X_NEG, "x1"), (isa.PRED_E_NEG, "e"), (isa.PRED_A_NEG, "a")):
            if predicates & bit:
                tests.append(b.icmp_signed("!=", b.and_(self.get(name), sign), _c(0)))
        taken = ir.Constant(ir.IntType(1), 1)
        for test in tests:
            taken = b.and_(taken, test)
        return taken

    def shift(self, e: ir.Value, a: ir.Value, count: ir.Value, kind: isa.ShiftType
              ) -> tuple[ir.Value, ir.Value, ir.Value]:
        """alu.shift: (E, A, overflow) (rule shift-left-ov); ``count`` 0..31."""
        b = self.b
        width = 32 if kind.double else 16
        mask = _c((1 << width) - 1)
        value = b.or_(b.shl(e, _c(16)), a) if kind.double else a
        overflow = _c(0)
        if kind.circular:
            turn = b.urem(count, _c(width))
            if not kind.left:
                turn = b.urem(b.sub(_c(width), turn), _c(width))
            value = b.and_(b.or_(b.shl(value, turn), b.lshr(value, b.sub(_c(width), turn))),
                           mask)
        elif kind.left:
            # after i single shifts the sign position holds bit width-1-i (0 once i >= width):
            # overflow iff bits width-1 .. width-1-count (zeros below bit 0) are not all equal
            window = b.lshr(b.shl(value, _c(32)), b.sub(_c(31 + width), count))
            ones = b.sub(b.shl(_c(1), b.add(count, _c(1))), _c(1))
            negative = b.icmp_signed("!=", b.and_(value, _c(1 << (width - 1))), _c(0))
            overflow = self.flag(b.icmp_signed("!=", window, b.select(negative, ones, _c(0))))
            value = b.and_(b.shl(value, count), mask)
        else:
            top = _c(1 << (width - 1))
            value = b.and_(b.ashr(b.sub(b.xor(value, top), top), count), mask)
        if kind.double:
            return b.lshr(value, _c(16)), self.mask(value), overflow
        return e, value, overflow

    def copy_combine(self, function: int, s: ir.Value, d: ir.Value, carry_in: ir.Value
                     ) -> tuple[ir.Value, ir.Value | None, ir.Value | None]:
        """alu.copy_combine for a constant function: (r, carry, overflow), the indicators
        None where the function leaves them alone (rule copy-indicators)."""
        if function == isa.COPY_ADD:
            return self.add16(d, s, carry_in)
        combine = {isa.COPY_AND: self.b.and_, isa.COPY_OR: self.b.or_,
                   isa.COPY_EOR: self.b.xor}[function]
        return self.mask(self.b.add(combine(s, d), carry_in)), None, None


class _Blocks:
    """The blocks of one region (``numbers``: their indices among all blocks), emitted into
    ``_Function``."""

    def __init__(self, f: _Function, code: blocks.Code, runs: list[list[int]],
                 numbers: range, block_of_word: dict[int, int], until: int, slot_of):
        self.f, self.code, self.runs, self.numbers, self.until = f, code, runs, numbers, until
        self.slot_of, self.block_of_word = slot_of, block_of_word
        self.heads = {runs[n][0]: f.fn.append_basic_block(f"h{runs[n][0]:04X}") for n in numbers}
        self.dispatch = f.fn.append_basic_block("dispatch")
        self.check = f.fn.append_basic_block("check_end")

    def emit(self) -> None:
        f = self.f
        f.b.branch(self.dispatch)               # the frame's first block needs no end check
        f.b.position_at_end(self.check)         # after a computed transfer
        at_end = f.b.icmp_signed("==", f.get("p"), _c(self.until))
        stop, go = f.fn.append_basic_block("stop"), f.fn.append_basic_block("go")
        f.b.cbranch(at_end, stop, self.dispatch)
        f.b.position_at_end(stop)
        f.leave(AT_END)
        f.b.position_at_end(self.dispatch)
        switch = f.b.switch(f.get("p"), go)
        for address, head in self.heads.items():
            switch.add_case(_c(address), head)
        f.b.position_at_end(go)
        f.leave(NO_BLOCK)
        for number in self.numbers:
            self._block(number, self.runs[number])
        f.finish()

    def _goto(self, target: int) -> None:
        """Go on at a static address after a block."""
        if target == self.until:
            self.f.leave(AT_END, _c(target))
        elif target in self.heads:
            self.f.b.branch(self.heads[target])
        else:
            self.f.leave(NO_BLOCK, _c(target))

    def _account(self, slot: int, counts: list[int]) -> None:
        f = self.f
        for k, value in enumerate(counts):
            if value:
                f.count(slot, k, _c(value))
        f.set("executed", f.b.add(f.get("executed"), _c(counts[N_INSTR])))

    def _block(self, number: int, block: list[int]) -> None:
        f, b = self.f, self.f.b
        b.position_at_end(self.heads[block[0]])
        valid = b.load(b.gep(f.valid, [_c(number)]))
        fits = b.icmp_signed("<=", b.add(f.get("executed"), _c(len(block))), f.limit)
        ok = b.and_(b.icmp_signed("!=", valid, ir.Constant(I8, 0)), fits)
        body, refuse = f.fn.append_basic_block(), f.fn.append_basic_block()
        b.cbranch(ok, body, refuse)
        b.position_at_end(refuse)
        f.leave(NO_BLOCK, _c(block[0]))
        b.position_at_end(body)
        slot = int(self.slot_of[block[0]])
        counts = [0] * N_COUNTERS
        for q in block:
            d = self.code[q]
            counts[N_INSTR] += 1
            counts[N_CYCLES] += d.cost
            counts[N_MUL] += d.handler == isa.OP_MUL
            counts[N_DIV] += d.handler == isa.OP_DIV
            ea = self._address(q, d)
            if d.handler == isa.OP_S and not d.word & (isa.SHIFT_X | isa.SHIFT_B):
                counts[N_SHIFT] += d.word & isa.SHIFT_COUNT_MASK
            taken = self._execute(q, d, ea, slot)
            if blocks.stores(d):
                self._store_check(number, d, ea, slot, counts, q)
        self._account(slot, counts)
        q = block[-1]
        after = (q + 1) & isa.WORD_MASK
        if d.handler == isa.OP_BC:
            taken_block, not_taken = f.fn.append_basic_block(), f.fn.append_basic_block()
            b.cbranch(taken, taken_block, not_taken)
            b.position_at_end(taken_block)
            self._goto(d.field)
            b.position_at_end(not_taken)
            self._goto(after)
        elif blocks.transfers(d):
            target = blocks.static_target(d)
            if target is None:
                b.branch(self.check)            # P was set by the instruction
            else:
                self._goto(target)
        else:
            self._goto(after)

    def _store_check(self, number: int, d: blocks.Decoded, ea: ir.Value, slot: int,
                     counts: list[int], q: int) -> None:
        """After a store: a store into a word of a block marks that block stale (``valid``:
        ``translate.py`` rechecks it before it runs again); one into this block leaves. A
        static address is looked up here, a computed one in ``block_at``."""
        f, b = self.f, self.f.b
        if d.amode == fast.AM_STATIC:
            hit = self.block_of_word.get(d.field)
            if hit is None:
                return
            b.store(ir.Constant(I8, 0), b.gep(f.valid, [_c(hit)]))
            if hit != number:
                return
            self._account(slot, counts)
            f.leave(CODE_STORE, _c((q + 1) & isa.WORD_MASK))
            b.position_at_end(f.fn.append_basic_block())     # the rest: unreachable
            return
        hit = b.load(b.gep(f.block_at, [ea]))
        stale, stay, leave = (f.fn.append_basic_block() for _ in range(3))
        b.cbranch(b.icmp_signed(">=", hit, ir.Constant(I32, 0)), stale, stay)
        b.position_at_end(stale)
        b.store(ir.Constant(I8, 0), b.gep(f.valid, [hit]))
        b.cbranch(b.icmp_signed("==", hit, ir.Constant(I32, number)), leave, stay)
        b.position_at_end(leave)
        self._account(slot, counts)
        f.leave(CODE_STORE, _c((q + 1) & isa.WORD_MASK))
        b.position_at_end(stay)

    def _address(self, q: int, d: blocks.Decoded) -> ir.Value | None:
        """The operand address (ISA.md 3), folded where it is static."""
        f, w = self.f, d.word
        if d.handler not in ADDRESSED:
            return None
        if d.amode == fast.AM_STATIC:
            return _c(d.field)
        if d.amode == fast.AM_BASED:
            return f.mask(f.b.add(f.get("x2"), _c(d.field)))
        if w & isa.MODE_R:
            ea = _c((q + isa.sext9(w)) & isa.WORD_MASK)
        elif w & isa.MODE_S:
            ea = f.mask(f.b.add(f.get("x2"), _c(w & isa.DISP_MASK)))
        else:
            ea = _c(w & isa.DISP_MASK)
        if w & isa.MODE_I:
            ea = f.load(ea)
        if w & isa.MODE_X:
            ea = f.mask(f.b.add(ea, f.get("x1")))
        return ea

    def _execute(self, q: int, d: blocks.Decoded, ea, slot: int) -> ir.Value | None:
        """One instruction (P is set by the block's continuation, or here if it computes
        it); a branch returns its condition (an i1) for the continuation."""
        f, b, w, h = self.f, self.f.b, d.word, d.handler
        nxt = (q + 1) & isa.WORD_MASK
        if h == isa.OP_LDA:
            f.set("a", f.load(ea))
        elif h == isa.OP_LDX:
            f.set("x1", f.load(ea))
        elif h == isa.OP_AND:
            f.set("a", b.and_(f.get("a"), f.load(ea)))
        elif h == isa.OP_STA:
            f.store(ea, f.get("a"))
        elif h in (isa.OP_ADD, isa.OP_SUB):
            operand = f.load(ea)
            if h == isa.OP_SUB:
                operand = b.xor(operand, _c(isa.WORD_MASK))
            a, c, overflow = f.add16(f.get("a"), operand, _c(int(h == isa.OP_SUB)))
            f.assign(a=a, c=c)
            f.sticky_ov(overflow)
        elif h == isa.OP_IM:
            r, c, overflow = f.add16(f.load(ea), _c(0), _c(1))
            f.store(ea, r)
            f.assign(c=c)
            f.sticky_ov(overflow)
        elif h == isa.OP_MUL:
            e, a = f.multiply(f.get("a"), f.load(ea))
            f.assign(e=e, a=a)
        elif h == isa.OP_DIV:
            e, a, failed = f.divide(f.get("e"), f.get("a"), f.load(ea))
            f.assign(e=e, a=a)
            f.sticky_ov(failed)
        elif h == isa.OP_CP:
            c, ov = f.compare(f.get("a"), f.load(ea))
            f.assign(c=c, ov=ov)
        elif h == isa.OP_B:
            if d.amode != fast.AM_STATIC:
                f.set("p", ea)
        elif h == isa.OP_BC:
            cond = isa.BRANCHES[(w >> 9) & 7]
            if cond.increments_x1:
                f.set("x1", f.mask(b.add(f.get("x1"), _c(1))))
            return f.branch_taken(cond.predicates)
        elif h == fast.H_RESET_OV:
            f.set("ov", _c(0))
        elif h == isa.OP_S:
            self._shift(d, slot)
        else:                                   # COPY, RCPY
            self._copy(d, nxt)

    def _shift(self, d: blocks.Decoded, slot: int) -> None:
        f, b, w = self.f, self.f.b, d.word
        if w & (isa.SHIFT_X | isa.SHIFT_B):     # alu.shift_count (rule shift-count-index)
            count = _c(w & isa.SHIFT_COUNT_MASK)
            if w & isa.SHIFT_X:
                count = b.add(count, f.get("x1"))
            if w & isa.SHIFT_B:
                count = b.add(count, f.get("x2"))
            count = b.urem(count, _c(32))
            f.count(slot, N_SHIFT, count)
        else:
            count = _c(w & isa.SHIFT_COUNT_MASK)
        e, a, overflow = f.shift(f.get("e"), f.get("a"), count, isa.SHIFTS[(w >> 5) & 7])
        f.assign(e=e, a=a)
        f.sticky_ov(overflow)

    def _copy(self, d: blocks.Decoded, nxt: int) -> None:
        f, b, w = self.f, self.f.b, d.word
        fields = isa.copy_fields(w)
        r = self._register(fields.src, nxt)
        if d.handler == isa.OP_COPY:
            if fields.complement:
                r = b.xor(r, _c(isa.WORD_MASK))
            dst = _c(0) if fields.clear else self._register(fields.dst, nxt)
            carry_in = _c(fields.plus_one)
            if fields.plus_c:
                carry_in = b.add(carry_in, f.get("c"))
            r, carry, overflow = f.copy_combine(fields.function, r, dst, carry_in)
            if carry is not None:
                f.set("c", carry)
                f.sticky_ov(overflow)
        if fields.dst == isa.P:
            f.set("p", r)
        elif fields.dst in REGISTER_NAMES:
            f.set(REGISTER_NAMES[fields.dst], r)

    def _register(self, number: int, nxt: int) -> ir.Value:
        if number == isa.P:
            return _c(nxt)
        if number in REGISTER_NAMES:
            return self.f.get(REGISTER_NAMES[number])
        return _c(0)


REGION_BLOCKS = 64
"""Blocks per function at most: LLVM's time grows faster than linearly with a function's
size (a region of 64 blocks compiles in well under a second; one of 2,500, in minutes)."""


def regions(runs: list[list[int]]) -> list[range]:
    """The blocks of each function: runs of ``REGION_BLOCKS`` blocks in address order."""
    return [range(k, min(k + REGION_BLOCKS, len(runs)))
            for k in range(0, len(runs), REGION_BLOCKS)]


def generate(code: blocks.Code, runs: list[list[int]], until: int, slot_of) -> str:
    """The module's IR text for the blocks ``runs`` of ``code`` (``until``: the frame's end
    address; ``slot_of``: the range of each address): function ``f"{FUNCTION}_{r}"`` runs the
    blocks of ``regions(runs)[r]`` and leaves with ``NO_BLOCK`` for a block of another."""
    module = ir.Module(name="sigma2_blocks")
    block_of_word = {q: number for number, block in enumerate(runs) for q in block}
    for r, numbers in enumerate(regions(runs)):
        f = _Function(module, f"{FUNCTION}_{r}")
        _Blocks(f, code, runs, numbers, block_of_word, until, slot_of).emit()
    return str(module)
