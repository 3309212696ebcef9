"""Every handler as the block translator emits it (``codegen.py`` with the kernel library of
``kernels.py`` linked in and LLVM's folding of each word's fields), and ``semantics.execute``
over ``alu.py`` as the interpreter compiles it, against ``oracle``: docs/isa.md (sections 3-6)
restated here with numpy, vectorised over the cases and by other algorithms than ``alu.py``'s
(overflow by the operands' and the result's signs, SUB as a signed difference, the left-shift
overflow in closed form, the divide by ``fmod``). Exhaustively over one 16-bit operand with the
others sampled, every shift count, every COPY code, every branch predicate over every indicator and
register sign case, every address mode.

Each instruction word is translated as a block of its own (``translate.Translation``), without
and with the per-address profile, and run directly (``translate._call_blocks``) for every case:
registers and indicators in, the operand word planted at its effective address; out come the
registers, P, the word at that address (a store), the block's counts and the instruction's
rows of ``profile`` and ``events`` (``semantics.EVENTS``: the overflow it raised itself, the
shift that lost bits; untouched without the profile). ``semantics.execute_counted`` runs the
same cases compiled by numba (the handler chosen at run time, nothing folded) and, for a random
sample, as plain Python, so that numba's integers are held to Python's too.

So a broken rule fails here three ways: a kernel of ``alu.py`` or a case of
``semantics.execute`` (both engines against the oracle), the translator's own part (the wiring
of each call: operand loads, registers in and out, the store, the count of indexed shift
positions, the branch's continuation, the address modes) and the kernel library (one wrapper
per handler, linked and inlined). ``test_isa_rules.py`` holds the rules to the examples of
docs/isa.md on every engine; ``test_translate.py`` holds whole programs to both interpreters.
"""
from __future__ import annotations

import hashlib

import numpy as np
import pytest
from numba import njit

# jit: registers alu.py's kernels with numba, for _expect
from sigma2 import blocks, codegen, isa, jit, predecode, semantics, translate  # noqa: F401
from sigma2.timing import instruction_cycles

CODE = 0x1000                 # word k at CODE + 2k: no block follows another
CELL, POINTER, STRAY = 0x80, 0x90, 0x70
"""Page-zero cells: the operand, an indirect pointer, a cell no instruction should touch."""
SAFE = (0x8000, 0xFF00)
"""X1, X2 and pointer values here keep every effective address out of the code."""
EDGES = np.array([0, 1, 2, 0x7FFE, 0x7FFF, 0x8000, 0x8001, 0xFFFE, 0xFFFF], dtype=np.int64)
REGISTERS = ("l", "t", "x1", "x2", "e", "a", "ov", "c")
# case columns: q, L T X1 X2 E A OV C, planted address and word, pointer address and word,
# execute's ea and ew, handler, word
Q, REGS, PLANT, PLANTED, PTR, PTR_WORD, EA, EW, HANDLER, WORD = 0, 1, 9, 10, 11, 12, 13, 14, 15, 16
COLUMNS = 17
# result columns: P L T X1 X2 E A OV C, the planted cell after, counts (5), executed, the
# instruction's profile row (5) and events row (overflow, shift loss)
PROFILE, EVENTS = 16, 21
RESULT = 23


@njit
def _run(functions, region_of, valid, block_at, mem, cases, out, profile, events):
    """Each case through its translated block (one instruction: the limit refuses a second),
    with the machine's ``profile`` and ``events``."""
    state = np.zeros(codegen.STATE_WORDS, dtype=np.int64)
    counts = np.zeros((1, 1, 5), dtype=np.int64)
    total = np.zeros(5, dtype=np.int64)
    for i in range(cases.shape[0]):
        q = cases[i, Q]
        state[0] = q
        for k in range(8):
            state[1 + k] = cases[i, REGS + k]
        state[codegen.EXECUTED], state[codegen.LIMIT], state[codegen.ROW] = 0, 1, 0
        mem[STRAY] = 0x5A5A
        mem[cases[i, PLANT]] = cases[i, PLANTED]
        if cases[i, PTR] >= 0:
            mem[cases[i, PTR]] = cases[i, PTR_WORD]
        counts[:] = 0
        profile[q], events[q] = 0, 0
        translate._call_blocks(functions[region_of[q]], state, mem, counts, total, valid,
                               block_at, profile, events)
        for k in range(9):
            out[i, k] = state[k]
        out[i, 9] = mem[cases[i, PLANT]]
        for k in range(5):
            out[i, 10 + k] = counts[0, 0, k]
        out[i, 15] = state[codegen.EXECUTED] if mem[STRAY] == 0x5A5A else -1
        out[i, PROFILE:EVENTS], out[i, EVENTS:] = profile[q], events[q]
        mem[cases[i, PLANT]] = 0
        if cases[i, PTR] >= 0:
            mem[cases[i, PTR]] = 0


@njit
def _expect(cases, cost, out, profiled):
    """What ``semantics.execute_counted`` (compiled as the profiled interpreter compiles it)
    says for each case; ``cost``: the memory cycles of each case's word
    (``timing.instruction_cycles``); the profile and events rows 0 unless ``profiled``."""
    for i in range(cases.shape[0]):
        c = cases[i]
        h, w = c[HANDLER], c[WORD]
        r = semantics.execute_counted(h, w, c[EA], c[EW], (c[Q] + 1) & 0xFFFF, c[REGS],
                                      c[REGS + 1], c[REGS + 2], c[REGS + 3], c[REGS + 4],
                                      c[REGS + 5], c[REGS + 6], c[REGS + 7])
        for k in range(9):
            out[i, k] = r[k]
        out[i, 9] = r[9] if (h == isa.OP_STA or h == isa.OP_IM) else c[PLANTED]
        out[i, 10], out[i, 11] = 1, cost[i]
        out[i, 12], out[i, 13] = h == isa.OP_MUL, h == isa.OP_DIV
        out[i, 14], out[i, 15] = r[10], 1
        if profiled:
            for k in range(5):
                out[i, PROFILE + k] = out[i, 10 + k]
            out[i, EVENTS], out[i, EVENTS + 1] = r[11] & 1, (r[11] >> 1) & 1


def python_expect(case) -> list[int]:
    """The same, in plain Python (``semantics.execute_counted`` over ``alu.py`` as they are):
    the registers, M[EA] and the events row."""
    c = [int(x) for x in case]
    h, w = c[HANDLER], c[WORD]
    r = semantics.execute_counted(h, w, c[EA], c[EW], (c[Q] + 1) & 0xFFFF, *c[REGS:REGS + 8])
    return [*r[:9], r[9] if h in semantics.STORES else c[PLANTED], r[11] & 1, r[11] >> 1]


# ------------------------------------------------------- the oracle (docs/isa.md, sections 3-6)
M16 = 0xFFFF


def bit(k: int) -> int:
    """Bit ``k`` of a word in Sigma numbering (bit 0 the most significant)."""
    return 0x8000 >> k


def signed16(v):
    return np.where(v & 0x8000, v - 0x10000, v)


def out_of_range(v):
    """A signed result outside -32768..32767: OV."""
    return ((v < -0x8000) | (v > 0x7FFF)).astype(np.int64)


def operand_address(w: int, q: int, x1, x2, pointer):
    """docs/isa.md#effective-address: R = 1: P_instr + sext9(bits 7-15), else D (+ X2 if S); I:
    M[base] (the word ``pointer`` planted there); X: + X1; all mod 2^16."""
    if w & bit(4):
        base = np.full_like(x1, (q + (w & 0x1FF) - (0x200 if w & bit(7) else 0)) & M16)
    else:
        base = (w & 0xFF) + (x2 if w & bit(7) else 0)
    base = np.where(w & bit(5), pointer, base & M16)
    return (base + (x1 if w & bit(6) else 0)) & M16


def branch_target(w: int, q: int) -> int:
    """docs/isa.md#branches: P_instr + sext9(bits 7-15)."""
    return (q + (w & 0x1FF) - (0x200 if w & bit(7) else 0)) & M16


def _shift(w: int, e, a, x1, x2):
    """docs/isa.md#shifts (E, A, OV set, positions); the left-shift overflow in closed form: the
    count + 1 bits that pass through the sign position (the original's top ones, then the
    zeros shifted in) are not all the sign."""
    name = isa.SHIFTS[(w >> 5) & 7].mnemonic
    count = ((w & 0x1F) + (x1 if w & bit(6) else 0) + (x2 if w & bit(7) else 0)) % 32
    count = np.broadcast_to(count, a.shape).astype(np.uint64)
    width = np.uint64(32 if name.endswith("D") else 16)
    value = ((e << 16) | a if name.endswith("D") else a).astype(np.uint64)
    mask = (np.uint64(1) << width) - np.uint64(1)
    ov = np.zeros_like(a)
    if name.startswith("SC"):                        # rotate
        turn = count % width if name[2] == "L" else (width - count % width) % width
        value = ((value << turn) | (value >> (width - turn))) & mask
    elif name[2] == "L":                             # arithmetic left
        passed = (value << count) >> (width - np.uint64(1))
        ones = (np.uint64(1) << (count + np.uint64(1))) - np.uint64(1)
        sign = value >> (width - np.uint64(1))
        ov = (passed != np.where(sign == 1, ones, np.uint64(0))).astype(np.int64)
        value = (value << count) & mask
    else:                                            # arithmetic right: the sign copied
        signed = value.astype(np.int64) - np.where(value >> (width - np.uint64(1)),
                                                   np.int64(1) << width.astype(np.int64), 0)
        value = (signed >> count.astype(np.int64)).astype(np.uint64) & mask
    value = value.astype(np.int64)
    if width == 32:
        e = value >> 16
    return e, value & M16, ov, count.astype(np.int64)


def _copy(w: int, regs: dict, c):
    """docs/isa.md#copy: (destination, r, C, OV set or None)."""
    f, plus_c, plus_one, clear = (w >> 10) & 3, w & bit(6), w & bit(7), w & bit(8)
    dst, src = (w >> 4) & 7, w & 7
    order = ("z", "p", "l", "t", "x1", "x2", "e", "a")
    s = regs[order[src]]
    if w & bit(12):
        s = ~s & M16
    d = np.zeros_like(s) if clear else regs[order[dst]]
    carry_in = (c if plus_c else 0) + (1 if plus_one else 0)
    combined = (s & d, s | d, s ^ d, s + d)[f]
    r = (combined + carry_in) & M16
    if f != 3:
        return order[dst], r, None, None
    return (order[dst], r, (d + s + carry_in > M16) * 1,
            out_of_range(signed16(d) + signed16(s) + carry_in))


def oracle(cases: np.ndarray, cost: np.ndarray, profiled: bool) -> np.ndarray:
    """What docs/isa.md says each case gives, in ``_run``'s result columns: the word M[EA] is the
    planted one (the EA column: where the case planted it, ``operand_address``'s); if
    ``profiled``, the instruction's profile row is its counts and its events row the overflow
    it raised itself (OV before it aside) and, for a shift, that overflow as a loss of bits."""
    out = np.zeros((len(cases), RESULT), dtype=np.int64)
    for w in np.unique(cases[:, WORD]):
        rows = cases[:, WORD] == w
        part = cases[rows]
        w, q = int(w), int(part[0, Q])
        regs = {name: part[:, REGS + k].copy() for k, name in enumerate(REGISTERS)}
        regs.update(z=np.zeros(len(part), dtype=np.int64), p=np.full(len(part), (q + 1) & M16))
        a, e, x1, ov, c = regs["a"], regs["e"], regs["x1"], regs["ov"], regs["c"]
        ea, ew = part[:, EA], part[:, PLANTED]
        cell, positions, op = ew.copy(), np.zeros(len(part), dtype=np.int64), w >> 12
        raised = np.zeros(len(part), dtype=np.int64)
        name = isa.CLASSES[op].mnemonic
        if name == "LDA":
            regs["a"] = ew
        elif name == "LDX":
            regs["x1"] = ew
        elif name == "STA":
            cell = a
        elif name == "AND":
            regs["a"] = a & ew
        elif name == "ADD":                 # OV: like signs in, the other sign out
            r = (a + ew) & M16
            regs["a"], regs["c"] = r, (a + ew) >> 16
            raised = ((~(a ^ ew) & (a ^ r) & 0x8000) != 0) * 1
            regs["ov"] = ov | raised
        elif name == "SUB":                 # the signed difference out of range
            regs["a"], regs["c"] = (a - ew) & M16, (a >= ew).astype(np.int64)
            raised = out_of_range(signed16(a) - signed16(ew))
            regs["ov"] = ov | raised
        elif name == "CP":
            regs["c"], regs["ov"] = (a == ew) * 1, (signed16(a) < signed16(ew)) * 1
            raised = regs["ov"]
        elif name == "IM":
            cell, regs["c"] = (ew + 1) & M16, (ew == M16) * 1
            raised = (ew == 0x7FFF) * 1
            regs["ov"] = ov | raised
        elif name == "MUL":                 # the unsigned product, corrected for the signs
            product = (a * ew - np.where(a & 0x8000, ew << 16, 0)
                       - np.where(ew & 0x8000, a << 16, 0)) & 0xFFFFFFFF
            regs["e"], regs["a"] = product >> 16, product & M16
        elif name == "DIV":                 # C's division: fmod has the dividend's sign
            dividend = (e << 16) | a
            dividend = np.where(dividend & 0x80000000, dividend - (1 << 32), dividend)
            divisor = signed16(ew)
            safe = np.where(divisor == 0, 1, divisor)
            remainder = np.fmod(dividend, safe)
            quotient = (dividend - remainder) // safe
            failed = (divisor == 0) | (quotient < -0x8000) | (quotient > 0x7FFF)
            regs["e"] = np.where(failed, e, remainder & M16)
            regs["a"] = np.where(failed, a, quotient & M16)
            raised = failed * 1
            regs["ov"] = ov | raised
        elif name == "B":
            regs["p"] = ea
        elif name == "BC":
            branch = isa.BRANCHES[(w >> 9) & 7].mnemonic
            if branch in ("BIX", "BXNO", "BXNC"):
                regs["x1"] = x1 = (x1 + 1) & M16
            taken = {"BNO": ov == 0, "BNC": c == 0, "BAZ": a == 0, "BEN": e >= 0x8000,
                     "BAN": a >= 0x8000, "BIX": x1 >= 0x8000,
                     "BXNO": (x1 >= 0x8000) & (ov == 0),
                     "BXNC": (x1 >= 0x8000) & (c == 0)}[branch]
            regs["p"] = np.where(taken, branch_target(w, q), regs["p"])
        elif name == "RD":                  # RD X'C0'
            assert w == isa.RESET_OV_WORD
            regs["ov"] = np.zeros_like(ov)
        elif name == "S":
            regs["e"], regs["a"], raised, positions = _shift(w, e, a, x1, regs["x2"])
            regs["ov"] = ov | raised
        else:
            dst, r, carry, overflow = _copy(w, regs, c)
            regs[dst] = r
            if carry is not None:
                regs["c"], regs["ov"], raised = carry, ov | overflow, overflow
        columns = [regs[name] for name in ("p",) + REGISTERS] + [cell]
        out[rows, :10] = np.stack([np.broadcast_to(v, a.shape) for v in columns], axis=1)
        out[rows, 10], out[rows, 11] = 1, cost[rows]
        out[rows, 12], out[rows, 13] = name == "MUL", name == "DIV"
        out[rows, 14], out[rows, 15] = positions, 1
        if profiled:
            out[rows, PROFILE:EVENTS] = out[rows, 10:15]
            out[rows, EVENTS], out[rows, EVENTS + 1] = raised, raised * (name == "S")
    return out


def translated(words: list[int], tmp_path, profiled: bool):
    """The words as single-word blocks at CODE + 2k, translated (compiled into tmp_path),
    counting per address if ``profiled``."""
    mem = np.zeros(65536, dtype=np.uint16)
    at = CODE + 2 * np.arange(len(words))
    mem[at] = words
    code = blocks.Code(mem)
    runs = [[int(q)] for q in at]
    slot_of = np.zeros(65536, dtype=np.int64)
    key = hashlib.sha256(mem.tobytes() + bytes([profiled])).digest()
    tr = translate.Translation(code, runs, key, 0xFFFF, slot_of, profiled)
    tr.valid[:] = 1
    return tr, mem, at


def check(words: list[int], make_cases, tmp_path, monkeypatch, sample: int = 2000) -> int:
    """Run every case of ``make_cases(k, q, fields) -> int64[n, COLUMNS]`` (columns as above,
    HANDLER and WORD filled in here) for each word through its translated block, without and
    with the profile, and through ``semantics.execute_counted``; assert that both give what
    ``oracle`` says and, for ``sample`` random cases, that plain Python's
    ``semantics.execute_counted`` gives what numba's does. Returns the number of cases."""
    monkeypatch.setenv("SIGMA2_TRANSLATE_DIR", str(tmp_path))
    at = CODE + 2 * np.arange(len(words))
    parts = []
    for k, (q, w) in enumerate(zip(at, words)):
        d = predecode.unpack(int(predecode.entry(int(q), w, 65536)))
        part = make_cases(k, int(q), d)
        part[:, Q], part[:, HANDLER], part[:, WORD] = q, d.handler, w
        parts.append(part)
    cases = np.concatenate(parts)
    cost = np.concatenate([np.full(len(p), instruction_cycles(isa.decode(w)))
                           for p, w in zip(parts, words)])
    for profiled in (False, True):
        tr, mem, _ = translated(words, tmp_path, profiled)
        profile = np.zeros((65536, 5), dtype=np.int64)
        events = np.zeros((65536, semantics.N_EVENTS), dtype=np.int64)
        ours = np.zeros((len(cases), RESULT), dtype=np.int64)
        interpreted = np.zeros_like(ours)
        _run(tr.functions, tr.region_of, tr.valid, tr.block_at, mem, cases, ours, profile,
             events)
        _expect(cases, cost, interpreted, profiled)
        expected = oracle(cases, cost, profiled)
        for engine, got in (("translated", ours), ("semantics.execute_counted", interpreted)):
            bad = np.flatnonzero((got != expected).any(axis=1))
            assert not len(bad), describe(f"{engine} (profiled: {profiled})", cases[bad[0]],
                                          got[bad[0]], expected[bad[0]], len(bad))
    rng = np.random.default_rng(len(cases))
    for i in rng.choice(len(cases), min(sample, len(cases)), replace=False):
        assert python_expect(cases[i]) == interpreted[i, :10].tolist() + \
            interpreted[i, EVENTS:].tolist(), cases[i]
    return len(cases)


def describe(engine: str, case, ours, expected, n) -> str:
    counters = ["instructions", "cycles", "MULs", "DIVs", "shifts"]
    names = (["P", "L", "T", "X1", "X2", "E", "A", "OV", "C", "M[EA]", *counters, "executed"]
             + [f"profile {name}" for name in counters]
             + [f"events {name}" for name in semantics.EVENTS])
    diff = ", ".join(f"{name} {o:X} (expected {e:X})" for name, o, e in zip(names, ours, expected)
                     if o != e)
    regs = " ".join(f"{name}={int(v):04X}" for name, v in zip(REGISTERS, case[REGS:REGS + 8]))
    return (f"{engine}: {n} cases differ from the oracle; first: word {int(case[WORD]):04X} "
            f"at {int(case[Q]):04X} ({regs}, EW {int(case[PLANTED]):04X}): {diff}")


def cases(n: int, rng, **columns) -> np.ndarray:
    """``n`` cases: registers random (X1, X2 in SAFE), OV and C all four ways, the operand
    at CELL; ``columns`` override (name -> value or int64[n])."""
    out = np.zeros((n, COLUMNS), dtype=np.int64)
    out[:, REGS:REGS + 6] = rng.integers(0, 0x10000, (n, 6))
    out[:, REGS + 2:REGS + 4] = rng.integers(*SAFE, (n, 2))
    out[:, REGS + 6], out[:, REGS + 7] = np.arange(n) % 2, (np.arange(n) // 2) % 2
    out[:, PLANT], out[:, PTR], out[:, EA] = CELL, -1, CELL
    names = {"q": Q, "plant": PLANT, "planted": PLANTED, "ptr": PTR, "ptr_word": PTR_WORD,
             "ea": EA, "ew": EW, **{name: REGS + k for k, name in enumerate(REGISTERS)}}
    for name, value in columns.items():
        out[:, names[name]] = value
    return out


def sweep(values: np.ndarray, others: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Every value against every other: (value column, other column), len(values) x
    len(others)."""
    return np.repeat(values, len(others)), np.tile(others, len(values))


ALL_WORDS = np.arange(0x10000, dtype=np.int64)


def samples(rng, n: int = 16) -> np.ndarray:
    """The edge words and random ones, ``n`` in all."""
    return np.concatenate([EDGES, rng.integers(0, 0x10000, n - len(EDGES))])


# ------------------------------------------------------------------ memory reference (4)
TWO_OPERANDS = [isa.OP_AND, isa.OP_ADD, isa.OP_SUB, isa.OP_CP]


@pytest.mark.parametrize("op", TWO_OPERANDS, ids=[isa.CLASSES[op].mnemonic for op in
                                                 TWO_OPERANDS])
def test_a_and_every_operand_word(op, tmp_path, monkeypatch):
    """A op EW for every EW (65,536) against 16 A values (edges and random), OV and C all four
    ways: A, C, OV."""
    rng = np.random.default_rng(op)

    def make(k, q, d):
        ew, a = sweep(ALL_WORDS, samples(rng))
        return cases(len(ew), rng, planted=ew, ew=ew, a=a)
    assert check([isa.memory_word(op, CELL)], make, tmp_path, monkeypatch) == 65536 * 16


ONE_OPERAND = [isa.OP_LDA, isa.OP_LDX, isa.OP_IM, isa.OP_STA]


@pytest.mark.parametrize("op", ONE_OPERAND, ids=[isa.CLASSES[op].mnemonic for op in
                                                ONE_OPERAND])
def test_every_word_loaded_stored_or_incremented(op, tmp_path, monkeypatch):
    """LDA and LDX of every EW, IM of every EW (the indicators of an add), STA of every A,
    each with OV and C all four ways."""
    rng = np.random.default_rng(op)

    def make(k, q, d):
        words = np.repeat(ALL_WORDS, 4)
        if op == isa.OP_STA:
            return cases(len(words), rng, a=words, planted=rng.integers(0, 0x10000, len(words)))
        return cases(len(words), rng, planted=words, ew=words)
    check([isa.memory_word(op, CELL)], make, tmp_path, monkeypatch)


def test_mul_every_a_against_sampled_operands(tmp_path, monkeypatch):
    """MUL: every A against 16 EW (edges and random): E:A, the signed product."""
    rng = np.random.default_rng(3)

    def make(k, q, d):
        a, ew = sweep(ALL_WORDS, samples(rng))
        return cases(len(a), rng, a=a, planted=ew, ew=ew)
    check([isa.memory_word(isa.OP_MUL, CELL)], make, tmp_path, monkeypatch)


def test_div_every_divisor_against_sampled_dividends(tmp_path, monkeypatch):
    """DIV: every EW (0 included) against 24 dividends E:A (edges: 0, +-1, +-2^31 and near,
    quotients just in and out of range, and random): E, A, OV."""
    rng = np.random.default_rng(5)
    dividends = np.array([0, 1, -1, 0x7FFFFFFF, -0x80000000, -0x7FFFFFFF, 0x7FFF, 0x8000,
                          -0x8000, 0x7FFF8000, -0x80000000 + 0x8000, 0x10000, -0x10000,
                          0x3FFFC000, 0x40000000, 65535],
                         dtype=np.int64)
    dividends = np.concatenate([dividends, rng.integers(-2**31, 2**31, 8)]) & 0xFFFFFFFF

    def make(k, q, d):
        ew, dividend = sweep(ALL_WORDS, dividends)
        return cases(len(ew), rng, planted=ew, ew=ew, e=dividend >> 16, a=dividend & 0xFFFF)
    check([isa.memory_word(isa.OP_DIV, CELL)], make, tmp_path, monkeypatch)


# ------------------------------------------------------------------ address modes (3)
MODES = {"page zero": {}, "P-relative +": {"relative": True}, "P-relative -": {"relative": True},
         "based": {"based": True}, "indirect": {"indirect": True}, "indexed": {"indexed": True},
         "indirect indexed": {"indirect": True, "indexed": True},
         "based indirect indexed": {"based": True, "indirect": True, "indexed": True},
         "relative indirect indexed": {"relative": True, "indirect": True, "indexed": True}}


@pytest.mark.parametrize("op", [isa.OP_LDA, isa.OP_STA, isa.OP_IM, isa.OP_B])
def test_every_address_mode(op, tmp_path, monkeypatch):
    """Each address mode (docs/isa.md#effective-address: page zero, P-relative both ways, X2-based,
    one level of indirection, post-indexing by X1, and their combinations: ``operand_address``),
    over random X1 (0100..0EFF), X2 and pointers
    (8000..EFFF: no operand wraps into page zero or the code); B goes there."""
    rng = np.random.default_rng(op)
    words, fields = [], []
    for name, modes in MODES.items():
        field = {"P-relative +": 0x71, "P-relative -": -0x71}.get(name, POINTER)
        if modes.get("based") or (modes.get("indexed") and not modes.get("indirect")):
            field = 0x10
        words.append(isa.memory_word(op, field, **modes))
        fields.append(modes)

    def make(k, q, d):
        n = 4096
        out = cases(n, rng, ptr_word=rng.integers(0x8000, 0xF000, n),
                    x1=rng.integers(0x100, 0xF00, n))
        w = words[k]
        x1, x2, pointer = out[:, REGS + 2], out[:, REGS + 3], out[:, PTR_WORD]
        if w & isa.MODE_I:
            out[:, PTR] = operand_address(w & ~(isa.MODE_I | isa.MODE_X), q, x1, x2, pointer)
        ea = operand_address(w, q, x1, x2, pointer)
        out[:, PLANT], out[:, EA] = ea, ea
        out[:, PLANTED] = rng.integers(0, 0x10000, n)
        out[:, EW] = out[:, PLANTED] if d.reads else 0
        assert not ((CODE <= ea) & (ea < CODE + 2 * len(words))).any()
        return out[ea != out[:, PTR]]             # (the pointer is not the operand)
    check(words, make, tmp_path, monkeypatch)


# ------------------------------------------------------------------ shifts (4.3)
def test_every_shift_type_and_count(tmp_path, monkeypatch):
    """Each of the 8 shift types at every fixed count 0..31, over 512 E:A pairs (edges and
    random): E, A, OV, and the positions counted for the timing model."""
    rng = np.random.default_rng(43)
    words = [isa.shift_word(kind.mnemonic, n) for kind in isa.SHIFTS for n in range(32)]
    pairs = np.concatenate([np.stack(np.meshgrid(EDGES, EDGES), -1).reshape(-1, 2),
                            rng.integers(0, 0x10000, (512 - len(EDGES) ** 2, 2))])

    def make(k, q, d):
        return cases(512, rng, e=pairs[:, 0], a=pairs[:, 1], plant=STRAY, planted=0x5A5A)
    check(words, make, tmp_path, monkeypatch)


def test_indexed_shift_counts(tmp_path, monkeypatch):
    """Counts indexed by X1, X2 or both ((n + X1·x + X2·b) mod 32) for
    every type: X1 and X2 random over all 16 bits; the positions are counted as they run."""
    rng = np.random.default_rng(44)
    words = [isa.shift_word(kind.mnemonic, n, x=x, b=b) for kind in isa.SHIFTS
             for n in (0, 5, 31) for x, b in ((True, False), (False, True), (True, True))]

    def make(k, q, d):
        out = cases(1024, rng, plant=STRAY, planted=0x5A5A)
        out[:, REGS + 2:REGS + 4] = rng.integers(0, 0x10000, (1024, 2))
        return out
    check(words, make, tmp_path, monkeypatch)


# ------------------------------------------------------------------ COPY (4.2)
PAIRS = [(d, s) for d in range(8) for s in range(8) if s in (d, (d + 1) % 8, (d + 3) % 8)]
"""Destination and source pairs: each register (Z and P too) with itself and two others, on
both sides."""


def test_every_copy_code(tmp_path, monkeypatch):
    """All 32 COPY function codes, with and without the complement, over register pairs
    that put every register (Z and P included) on both sides, 64 register states each
    (edges and random, C both ways): the destination, C and OV;
    P reads as P_instr + 1 and a copy into P goes there."""
    rng = np.random.default_rng(42)
    words = [isa.copy_word(code, d, s, n) for code in range(32) for n in (0, 1)
             for d, s in PAIRS]

    def make(k, q, d):
        out = cases(64, rng, plant=STRAY, planted=0x5A5A)
        out[:9, REGS:REGS + 6] = EDGES[:, None]
        return out
    check(words, make, tmp_path, monkeypatch)


# ------------------------------------------------------------------ branches (4.1), RD X'C0'
def test_every_branch_over_every_sign_case(tmp_path, monkeypatch):
    """Each of the 8 conditions (both directions) over every combination of OV, C, A zero /
    positive / negative, X1 before its increment at the sign and wrap edges, and E's sign:
    taken or not, X1 incremented; nothing else changes."""
    rng = np.random.default_rng(41)
    a = np.array([0, 1, 0x7FFF, 0x8000, 0xFFFF])
    x1 = np.array([0, 1, 0x7FFE, 0x7FFF, 0x8000, 0xFFFE, 0xFFFF])
    e = np.array([0, 0x7FFF, 0x8000, 0xFFFF])
    grid = np.stack(np.meshgrid([0, 1], [0, 1], a, x1, e), -1).reshape(-1, 5)
    words = [isa.branch_word(b.mnemonic, disp) for b in isa.BRANCHES for disp in (3, -5)]

    def make(k, q, d):
        return cases(len(grid), rng, ov=grid[:, 0], c=grid[:, 1], a=grid[:, 2], x1=grid[:, 3],
                     e=grid[:, 4], ea=branch_target(words[k], q), plant=STRAY,
                     planted=0x5A5A)
    check(words, make, tmp_path, monkeypatch)


def test_reset_overflow(tmp_path, monkeypatch):
    """``RD X'C0'`` clears OV and nothing else."""
    rng = np.random.default_rng(40)
    check([isa.RESET_OV_WORD], lambda k, q, d: cases(64, rng, plant=STRAY, planted=0x5A5A),
          tmp_path, monkeypatch)


def test_every_handler_is_tested():
    """The handlers these tests translate are all of ``semantics.HANDLERS``."""
    tested = set(TWO_OPERANDS + ONE_OPERAND + [isa.OP_MUL, isa.OP_DIV, isa.OP_B, isa.OP_S,
                                               isa.OP_COPY, isa.OP_BC, semantics.H_RESET_OV])
    rcpy = predecode.unpack(int(predecode.entry(CODE, isa.copy_word(semantics.RCPY_CODE, 7, 6),
                                                65536))).handler
    assert tested | {rcpy} == set(semantics.HANDLERS)
