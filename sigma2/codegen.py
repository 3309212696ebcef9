"""LLVM IR for the translated blocks (``blocks.py``): functions that run them.

``generate`` writes one module with a function per region of blocks (``regions``: at most
``REGION_BLOCKS`` blocks each), ``run_blocks_R``, in the C calling convention:

    int64 run_blocks_R(int64 *state, uint16 *mem, int64 *frame_counts, int64 *total,
                       int8 *valid, int32 *block_at, int64 *profile, int64 *events)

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
added as they happen. A profiled module (``generate(profiled=True)``) also counts each
instruction as it runs into its address's rows of the machine's ``profile`` (the counters,
``state.Counter``) and ``events`` (``semantics.EVENTS``: the bits of ``execute_counted``'s
events), as the profiled interpreter does; an unprofiled one never touches them.

Nothing here computes what an instruction does: each instruction is a call of its handler's
``semantics.execute_counted`` from the kernel library (``kernels.py``, compiled by numba from
the source the interpreters run; its events 0 in an unprofiled module), with its word, its
static address and P_instr + 1 as constants,
and its operand address through the library's ``alu.direct_base`` / ``alu.post_index``. LLVM
inlines them and folds the constants; what this module writes is the block structure: operand
loads and stores, the checks that keep blocks exact, the counts, the transfers.
``tests/sigma2/test_codegen.py`` holds every handler, as emitted here, to ``semantics.execute`` and
``alu.py`` (exhaustively where the operands allow), and ``tests/sigma2/test_translate.py`` whole
programs to both interpreters.
"""
from __future__ import annotations

from llvmlite import ir

from sigma2 import alu, blocks, isa, kernels, semantics
from sigma2.predecode import AM_BASED, AM_STATIC, Fields
from sigma2.state import N_COUNTERS, Counter

I8, I16, I32, I64 = ir.IntType(8), ir.IntType(16), ir.IntType(32), ir.IntType(64)
SIGNATURE = ir.FunctionType(I64, [I64.as_pointer(), I16.as_pointer(), I64.as_pointer(),
                                  I64.as_pointer(), I8.as_pointer(), I32.as_pointer(),
                                  I64.as_pointer(), I64.as_pointer()])
STATE = ("p", "l", "t", "x1", "x2", "e", "a", "ov", "c")
EXECUTED, LIMIT, ROW = len(STATE), len(STATE) + 1, len(STATE) + 2
STATE_WORDS = ROW + 1
AT_END, NO_BLOCK, CODE_STORE = range(3)
FUNCTION = "run_blocks"
N_INSTR, N_CYCLES = int(Counter.INSTRUCTIONS), int(Counter.CYCLES)
N_MUL, N_DIV, N_SHIFT = int(Counter.MUL), int(Counter.DIV), int(Counter.SHIFT)


def _c(value: int) -> ir.Constant:
    return ir.Constant(I64, value)


class _Function:
    """The builder of one ``run_blocks_R``: variables in allocas (LLVM's mem2reg makes them
    registers), one exit that writes them back."""

    def __init__(self, module: ir.Module, name: str):
        self.fn = ir.Function(module, SIGNATURE, name)
        for arg in self.fn.args:
            arg.add_attribute("noalias")
        (self.state, self.mem, self.frame_counts, self.total, self.valid, self.block_at,
         self.profile, self.events) = self.fn.args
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
            self.add(base, offset, amount)

    def add(self, base: ir.Value, offset: ir.Value, amount: ir.Value) -> None:
        """``base[offset] += amount`` (int64 arrays)."""
        target = self.b.gep(base, [offset])
        self.b.store(self.b.add(self.b.load(target), amount), target)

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


class _Blocks:
    """The blocks of one region (``numbers``: their indices among all blocks), emitted into
    ``_Function``."""

    def __init__(self, f: _Function, code: blocks.Code, runs: list[list[int]],
                 numbers: range, block_of_word: dict[int, int], until: int, slot_of,
                 declared: kernels.Declared, profiled: bool):
        self.f, self.code, self.runs, self.numbers, self.until = f, code, runs, numbers, until
        self.slot_of, self.block_of_word, self.kernels = slot_of, block_of_word, declared
        self.profiled = profiled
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
            indexed = d.handler == isa.OP_S and d.word & (isa.SHIFT_X | isa.SHIFT_B)
            if d.handler == isa.OP_S and not indexed:
                counts[N_SHIFT] += alu.shift_count(d.word, 0, 0)
            ea = self._address(q, d)
            p = self._execute(q, d, ea, slot if indexed else None)
            if d.stores:
                self._store_check(number, d, ea, slot, counts, q)
        self._account(slot, counts)
        after = (q + 1) & isa.WORD_MASK
        if d.handler == isa.OP_BC:
            taken_block, not_taken = f.fn.append_basic_block(), f.fn.append_basic_block()
            b.cbranch(b.icmp_signed("==", p, _c(d.field)), taken_block, not_taken)
            b.position_at_end(taken_block)
            self._goto(d.field)
            b.position_at_end(not_taken)
            self._goto(after)
        elif blocks.transfers(d):
            target = blocks.static_target(d)
            if target is None:
                f.set("p", p)
                b.branch(self.check)            # P was computed by the instruction
            else:
                self._goto(target)
        else:
            self._goto(after)

    def _store_check(self, number: int, d: Fields, ea: ir.Value, slot: int,
                     counts: list[int], q: int) -> None:
        """After a store: a store into a word of a block marks that block stale (``valid``:
        ``translate.py`` rechecks it before it runs again); one into this block leaves. A
        static address is looked up here, a computed one in ``block_at``."""
        f, b = self.f, self.f.b
        if d.amode == AM_STATIC:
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

    def _address(self, q: int, d: Fields) -> ir.Value:
        """The operand address (docs/isa.md#effective-address) or branch target: the static field
        where it is static, else ``alu.direct_base``, the pointer read if I = 1,
        ``alu.post_index``."""
        f, k = self.f, self.kernels
        if d.amode == AM_STATIC:
            return _c(d.field)
        w = _c(d.word)
        ea = f.b.call(k.direct_base, [w, _c(q), f.get("x2")])
        if d.amode == AM_BASED:
            return ea
        if d.word & isa.MODE_I:
            ea = f.load(ea)
        return f.b.call(k.post_index, [ea, w, f.get("x1")])

    def _execute(self, q: int, d: Fields, ea: ir.Value, shift_slot: int | None) -> ir.Value:
        """One instruction: its handler's ``semantics.execute_counted`` (its operand word
        loaded first, its result stored after); the P it leaves (P_instr + 1 unless it
        transfers). An indexed shift counts its positions to ``shift_slot``; a profiled
        module counts the instruction per address (``_profile``)."""
        f, b = self.f, self.f.b
        ew = f.load(ea) if d.reads else _c(0)
        out = b.call(self.kernels.execute[d.handler],
                     [_c(d.word), ea, ew, _c((q + 1) & isa.WORD_MASK)]
                     + [f.get(name) for name in STATE[1:]])
        p, *registers, store, positions, events = (b.extract_value(out, k)
                                                   for k in range(kernels.RESULTS))
        f.assign(**dict(zip(STATE[1:], registers)))
        if d.stores:
            f.store(ea, store)
        if shift_slot is not None:
            f.count(shift_slot, N_SHIFT, positions)
        if self.profiled:
            self._profile(q, d, positions, events)
        return p

    def _profile(self, q: int, d: Fields, positions: ir.Value, events: ir.Value) -> None:
        """The instruction at ``q`` counted into its rows of ``profile`` (instructions,
        cycles, MULs, DIVs, shift positions: as ``_block`` counts it into its range) and
        ``events`` (bit k of ``semantics.execute_counted``'s events into column k)."""
        f, b = self.f, self.f.b
        counts = {N_INSTR: _c(1), N_CYCLES: _c(d.cost), N_MUL: _c(int(d.handler == isa.OP_MUL)),
                  N_DIV: _c(int(d.handler == isa.OP_DIV)),
                  N_SHIFT: positions if d.handler == isa.OP_S else _c(0)}
        for k, amount in counts.items():
            if not (isinstance(amount, ir.Constant) and amount.constant == 0):
                f.add(f.profile, _c(q * N_COUNTERS + k), amount)
        for k in range(semantics.N_EVENTS):         # LLVM drops the adds of a constant 0
            f.add(f.events, _c(q * semantics.N_EVENTS + k),
                  b.and_(b.lshr(events, _c(k)), _c(1)))


REGION_BLOCKS = 64
"""Blocks per function at most: LLVM's time grows faster than linearly with a function's
size (a region of 64 blocks compiles in well under a second; one of 2,500, in minutes)."""


def regions(runs: list[list[int]]) -> list[range]:
    """The blocks of each function: runs of ``REGION_BLOCKS`` blocks in address order."""
    return [range(k, min(k + REGION_BLOCKS, len(runs)))
            for k in range(0, len(runs), REGION_BLOCKS)]


def generate(code: blocks.Code, runs: list[list[int]], until: int, slot_of,
             profiled: bool = False) -> str:
    """The module's IR text for the blocks ``runs`` of ``code`` (``until``: the frame's end
    address; ``slot_of``: the range of each address; ``profiled``: counting per address):
    function ``f"{FUNCTION}_{r}"`` runs the blocks of ``regions(runs)[r]`` and leaves with
    ``NO_BLOCK`` for a block of another."""
    module = ir.Module(name="sigma2_blocks")
    declared = kernels.Declared(module, profiled)
    block_of_word = {q: number for number, block in enumerate(runs) for q in block}
    for r, numbers in enumerate(regions(runs)):
        f = _Function(module, f"{FUNCTION}_{r}")
        _Blocks(f, code, runs, numbers, block_of_word, until, slot_of, declared,
                profiled).emit()
    return str(module)
