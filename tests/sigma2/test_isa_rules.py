"""One test (at least) per rule of docs/isa.md, run on both interpreters (``bench`` fixture).

Test names carry the section number and rule they check (docs/isa.md#citation-map).
"""
from __future__ import annotations

import pytest

from sigma2 import Machine, MachineFault, isa

AT = 0x0400


def page0(op, d, i=0, x=0):
    """Memory-reference word, page zero (R = 0, S = 0)."""
    return (op << 12) | (i << 10) | (x << 9) | d


def based(op, d, i=0, x=0):
    """Memory-reference word, X2 base (R = 0, S = 1)."""
    return (op << 12) | (i << 10) | (x << 9) | 0x100 | d


def rel(op, disp, i=0, x=0):
    """Memory-reference word, P-relative (R = 1) with a 9-bit displacement."""
    return (op << 12) | 0x800 | (i << 10) | (x << 9) | (disp & 0x1FF)


def copy(name, src, dst, complement=0):
    return isa.copy_word(isa.COPY_CODE_BY_NAME[name], isa.REGISTER_NAMES.index(dst),
                         isa.REGISTER_NAMES.index(src), complement)


def shift(name, count, x=0, b=0):
    return 0x2000 | (x << 9) | (b << 8) | (isa.SHIFT_BY_MNEMONIC[name].code << 5) | count


def branch(name, disp):
    return 0x6000 | (isa.BRANCH_BY_MNEMONIC[name].code << 9) | (disp & 0x1FF)


# ------------------------------------------------------------------ 2. classes: table shape
def test_2_sixteen_classes_in_order():
    assert [c.mnemonic for c in isa.CLASSES] == [
        "WD", "RD", "S", "MUL", "B", "DIV", "BC", "COPY",
        "LDA", "AND", "ADD", "SUB", "LDX", "CP", "STA", "IM"]
    assert [c.op for c in isa.CLASSES] == list(range(16))


def test_2_decode_names_every_class():
    assert isa.decode(0x8CC9).mnemonic == "LDA"
    assert isa.decode(0x67FB).mnemonic == "BIX"
    assert isa.decode(0x74D7).mnemonic == "RCPY"
    assert isa.decode(0x20A3).mnemonic == "SALD"
    assert isa.decode(0x10C0).mnemonic == "RD"
    assert not isa.decode(0x2C00).defined


# ------------------------------------------------------------------ 3. address modes
def test_3_page_zero(bench):
    m = bench.run([page0(isa.OP_LDA, 0xC9)], memory={0xC9: 0x1234})
    assert m.register("A") == 0x1234


def test_3_p_relative_forward_uses_p_instr(bench):
    m = bench.run([rel(isa.OP_LDA, 2)], memory={AT + 2: 0xBEEF})
    assert m.register("A") == 0xBEEF


def test_3_p_relative_backward_minus_256(bench):
    m = bench.run([rel(isa.OP_LDA, -256)], memory={AT - 256: 0x0042})
    assert m.register("A") == 0x0042


def test_3_p_relative_plus_255(bench):
    m = bench.run([rel(isa.OP_LDA, 255)], memory={AT + 255: 0x0043})
    assert m.register("A") == 0x0043


def test_3_p_relative_wraps_at_0000(bench):
    m = bench.run([rel(isa.OP_LDA, -2)], at=0x0000, memory={0xFFFE: 0x0777})
    assert m.register("A") == 0x0777


def test_3_p_relative_wraps_at_ffff(bench):
    m = bench.run([rel(isa.OP_LDA, 3)], at=0xFFFF, memory={0x0002: 0x0888})
    assert m.register("A") == 0x0888


def test_3_x2_base(bench):
    m = bench.run([based(isa.OP_LDA, 0xA8)], B=0x1000, memory={0x10A8: 0x5555})
    assert m.register("A") == 0x5555


def test_3_x2_base_wraps_mod_2_16(bench):
    m = bench.run([based(isa.OP_LDA, 0x10)], B=0xFFF8, memory={0x0008: 0x0101})
    assert m.register("A") == 0x0101


def test_3_indirect_one_level(bench):
    m = bench.run([page0(isa.OP_LDA, 0xC9, i=1)], memory={0xC9: 0x2000, 0x2000: 0x3000,
                                                             0x3000: 0x9999})
    assert m.register("A") == 0x3000


def test_3_post_index_after_indirection(bench):
    # STA MOTION,1 through the ADRL word: EA = M[base] + X1
    m = bench.run([rel(isa.OP_STA, 5, i=1, x=1)], X=0xFFFA, A=0x00AB,
                  memory={AT + 5: 0x3006})
    assert m.mem[0x3000] == 0x00AB
    assert m.mem[AT + 5 + 0xFFFA & 0xFFFF] == 0


def test_3_x2_base_then_post_index(bench):
    # LDA X'A8',1,1 with B = 1000, X1 = -3 reads 10A5
    m = bench.run([0x83A8], B=0x1000, X=0xFFFD, memory={0x10A5: 0x0FED})
    assert m.register("A") == 0x0FED


def test_3_post_index_wraps(bench):
    m = bench.run([page0(isa.OP_LDA, 0x10, x=1)], X=0xFFF0, memory={0x0000: 0x0A0A})
    assert m.register("A") == 0x0A0A


# ------------------------------------------------------------------ 4. semantics table
def test_4_lda(bench):
    assert bench.run([page0(isa.OP_LDA, 0x20)], memory={0x20: 0x8001}).register("A") == 0x8001


def test_4_sta(bench):
    assert bench.run([page0(isa.OP_STA, 0x20)], A=0x4321).mem[0x20] == 0x4321


def test_4_ldx(bench):
    assert bench.run([page0(isa.OP_LDX, 0xD8)], memory={0xD8: 0xFFFD}).register("X") == 0xFFFD


def test_4_and(bench):
    assert bench.run([page0(isa.OP_AND, 0x20)], A=0x0FF0,
                     memory={0x20: 0x0880}).register("A") == 0x0880


@pytest.mark.parametrize("a, ew, result, c, ov", [
    (0x0001, 0x0002, 0x0003, 0, 0),
    (0xFFFF, 0x0001, 0x0000, 1, 0),
    (0x7FFF, 0x0001, 0x8000, 0, 1),
    (0x8000, 0x8000, 0x0000, 1, 1),
    (0x8000, 0xFFFF, 0x7FFF, 1, 1),
    (0x7FFE, 0x0001, 0x7FFF, 0, 0),      # the edges themselves: +32767 and -32768 fit
    (0x8001, 0xFFFF, 0x8000, 1, 0),
])
def test_4_add_carry_and_overflow(bench, a, ew, result, c, ov):
    m = bench.run([page0(isa.OP_ADD, 0x20)], A=a, memory={0x20: ew})
    assert (m.register("A"), m.c, m.ov) == (result, c, ov)


def test_4_ov_is_sticky_c_is_recomputed(bench):
    m = bench.run([page0(isa.OP_ADD, 0x20)], A=1, memory={0x20: 1}, ov=1, c=1)
    assert (m.ov, m.c) == (1, 0)


@pytest.mark.parametrize("a, ew, result, c, ov", [
    (0x0005, 0x0003, 0x0002, 1, 0),      # no borrow: C = 1
    (0x0003, 0x0005, 0xFFFE, 0, 0),      # borrow: C = 0
    (0x8000, 0x0001, 0x7FFF, 1, 1),
    (0x7FFF, 0xFFFF, 0x8000, 0, 1),
    (0x0000, 0x0000, 0x0000, 1, 0),
])
def test_4_sub(bench, a, ew, result, c, ov):
    m = bench.run([page0(isa.OP_SUB, 0x20)], A=a, memory={0x20: ew})
    assert (m.register("A"), m.c, m.ov) == (result, c, ov)


@pytest.mark.parametrize("a, ew, c, ov", [
    (0x0005, 0x0005, 1, 0), (0x0004, 0x0005, 0, 1), (0x0006, 0x0005, 0, 0),
    (0x8000, 0x7FFF, 0, 1), (0x7FFF, 0x8000, 0, 0),
])
def test_4_cp_c_equal_ov_less_replaces(bench, a, ew, c, ov):
    m = bench.run([page0(isa.OP_CP, 0x20)], A=a, memory={0x20: ew}, ov=1 - ov, c=1 - c)
    assert (m.register("A"), m.c, m.ov) == (a, c, ov)


@pytest.mark.parametrize("ew, c_before, result, c, ov", [
    (0x0000, 0, 0x0001, 0, 0), (0x0000, 1, 0x0001, 0, 0), (0x7FFF, 1, 0x8000, 0, 1),
    (0xFFFF, 0, 0x0000, 1, 0)])
def test_4_im_recomputes_c(bench, ew, c_before, result, c, ov):
    m = bench.run([page0(isa.OP_IM, 0x20)], A=0x1111, memory={0x20: ew}, c=c_before)
    assert (m.mem[0x20], m.register("A"), m.c, m.ov) == (result, 0x1111, c, ov)


@pytest.mark.parametrize("a, ew", [
    (0x8000, 0x8000), (0x7FFF, 0x7FFF), (0x8000, 0x7FFF), (0xFFFF, 0xFFFF),
    (0x0003, 0xFFFE), (0x4000, 0x4000), (0x0000, 0x8000)])
def test_4_mul_signed_32_bit_product(bench, a, ew):
    m = bench.run([page0(isa.OP_MUL, 0x20)], A=a, memory={0x20: ew}, ov=0, c=1)
    product = (isa.signed(a) * isa.signed(ew)) & 0xFFFFFFFF
    assert (m.register("E"), m.register("A")) == (product >> 16, product & 0xFFFF)
    assert (m.ov, m.c) == (0, 1)


def test_4_mul_8000_times_8000_is_40000000(bench):
    m = bench.run([page0(isa.OP_MUL, 0x20)], A=0x8000, memory={0x20: 0x8000})
    assert (m.register("E"), m.register("A")) == (0x4000, 0x0000)


@pytest.mark.parametrize("dividend, divisor, q, r", [
    (100, 7, 14, 2), (-100, 7, -14, -2), (100, -7, -14, 2), (-100, -7, 14, -2),
    (0x7FFF * 3, 3, 0x7FFF, 0), (-0x8000 * 2, 2, -0x8000, 0),
    (-65537, 2, -0x8000, -1)])                  # truncation, not floor, at the -32768 edge
def test_4_div_truncates_remainder_sign_of_dividend(bench, dividend, divisor, q, r):
    d = dividend & 0xFFFFFFFF
    m = bench.run([page0(isa.OP_DIV, 0x20)], E=d >> 16, A=d & 0xFFFF, memory={0x20: divisor})
    assert (isa.signed(m.register("A")), isa.signed(m.register("E")), m.ov) == (q, r, 0)


@pytest.mark.parametrize("dividend, divisor", [(5, 0), (0x8000 * 2, 2), (-0x8001 * 2, 2),
                                               (0x7FFFFFFF, 1)])
def test_4_div_failure_sets_ov_keeps_e_a(bench, dividend, divisor):
    d = dividend & 0xFFFFFFFF
    m = bench.run([page0(isa.OP_DIV, 0x20)], E=d >> 16, A=d & 0xFFFF, memory={0x20: divisor})
    assert (m.register("E"), m.register("A"), m.ov) == (d >> 16, d & 0xFFFF, 1)


def test_4_b_direct_and_indirect(bench):
    assert bench.run([rel(isa.OP_B, -3)]).p == AT - 3
    assert bench.run([page0(isa.OP_B, 0xFD, i=1)], memory={0xFD: 0x2468}).p == 0x2468


# ------------------------------------------------------------------ 4.1 conditional branches
@pytest.mark.parametrize("name, state, taken", [
    ("BNO", {"ov": 0}, True), ("BNO", {"ov": 1}, False),
    ("BNC", {"c": 0}, True), ("BNC", {"c": 1}, False),
    ("BAZ", {"A": 0}, True), ("BAZ", {"A": 1}, False),
    ("BEN", {"E": 0x8000}, True), ("BEN", {"E": 0x7FFF}, False),
    ("BAN", {"A": 0xFFFF}, True), ("BAN", {"A": 0}, False),
])
def test_4_1_conditions(bench, name, state, taken):
    m = bench.run([branch(name, -4)], **state)
    assert m.p == (AT - 4 if taken else AT + 1)


def test_4_1_bno_leaves_ov(bench):
    assert bench.run([branch("BNO", 2)], ov=1).ov == 1


@pytest.mark.parametrize("name, x, flags, taken", [
    ("BIX", 0xFFFE, {}, True), ("BIX", 0xFFFF, {}, False), ("BIX", 0x7FFF, {}, True),
    ("BXNO", 0xFFFD, {"ov": 0}, True), ("BXNO", 0xFFFD, {"ov": 1}, False),
    ("BXNO", 0xFFFF, {"ov": 0}, False),
    ("BXNC", 0xFFFD, {"c": 0}, True), ("BXNC", 0xFFFD, {"c": 1}, False),
    ("BXNC", 0xFFFF, {"c": 0}, False),
])
def test_4_1_index_branches_increment_then_test_negative(bench, name, x, flags, taken):
    m = bench.run([branch(name, -5)], X=x, **flags)
    assert m.register("X") == (x + 1) & 0xFFFF
    assert m.p == (AT - 5 if taken else AT + 1)
    assert (m.ov, m.c) == (flags.get("ov", 0), flags.get("c", 0))


def test_4_1_bix_loop_counts_minus_3_to_0(bench):
    # LDX M3 style loop: X = -3, body 1 word, BIX $-1 runs the body 3 times
    m = bench.machine([page0(isa.OP_IM, 0x20), branch("BIX", -1)], X=0xFFFD)
    m.run(until=AT + 2, max_instructions=100, fast=bench.fast)
    assert m.mem[0x20] == 3 and m.register("X") == 0


# ------------------------------------------------------------------ 4.2 COPY
def test_4_2_thirty_two_codes_eighteen_names():
    assert len(isa.COPY_NAMES) == 32
    assert sorted(n for n in isa.COPY_NAMES if n) == sorted(
        "RAND RANDI RANDC ROR RORI RORC REOR REORI REORC RADD RADDI RADDC "
        "RCPY RCPYI RCPYC RCLA RCLAI RCLAC".split())


@pytest.mark.parametrize("name, s, d, c, result", [
    ("RAND", 0x0FF0, 0x00FF, 0, 0x00F0), ("RANDI", 0x0FF0, 0x00FF, 0, 0x00F1),
    ("RANDC", 0x0FF0, 0x00FF, 1, 0x00F1), ("ROR", 0x0F00, 0x00F0, 0, 0x0FF0),
    ("RORI", 0x0F00, 0x00F0, 0, 0x0FF1), ("RORC", 0x0F00, 0x00F0, 1, 0x0FF1),
    ("REOR", 0x0FF0, 0x00FF, 0, 0x0F0F), ("REORI", 0x0FF0, 0x00FF, 0, 0x0F10),
    ("REORC", 0x0FF0, 0x00FF, 1, 0x0F10), ("RADD", 0x0001, 0x0002, 1, 0x0003),
    ("RADDI", 0x0001, 0x0002, 0, 0x0004), ("RADDC", 0x0001, 0x0002, 1, 0x0004),
    ("RCPY", 0x1234, 0x5555, 1, 0x1234), ("RCPYI", 0x1234, 0x5555, 0, 0x1235),
    ("RCPYC", 0x1234, 0x5555, 1, 0x1235), ("RCLA", 0x1234, 0x5555, 1, 0x1234),
    ("RCLAI", 0x1234, 0x5555, 0, 0x1235), ("RCLAC", 0x1234, 0x5555, 1, 0x1235),
])
def test_4_2_formula_for_every_name(bench, name, s, d, c, result):
    m = bench.run([copy(name, "E", "T")], E=s, T=d, c=c)
    assert m.register("T") == result


@pytest.mark.parametrize("name", ["RAND", "ROR", "REOR", "RCPY", "RORI", "RCPYC"])
def test_4_2_only_add_changes_indicators(bench, name):
    m = bench.run([copy(name, "E", "A")], E=0xFFFF, A=0xFFFF, c=1, ov=0)
    assert (m.c, m.ov) == (1, 0)


def test_4_2_radd_indicators(bench):
    m = bench.run([copy("RADD", "A", "A")], A=0x8000)
    assert (m.register("A"), m.c, m.ov) == (0, 1, 1)


@pytest.mark.parametrize("e, a, result, c, ov", [
    (0xFFFF, 0xFFFF, 0x0000, 1, 0),   # FFFF + FFFF + C + 1 = 2 0000: carry out of the whole sum
    (0xFFFF, 0x7FFF, 0x8000, 1, 1),   # 7FFF + (-1) + 2 = +32768: overflow of the true sum
])
def test_4_2_add_with_m_and_c_carries_two(bench, e, a, result, c, ov):
    """[A: copy-indicators] with both m and c set the carry-in is C + 1 = 2."""
    word = isa.copy_word(30, isa.A, isa.E)                  # f = ADD, m = c = 1, k = 0
    assert isa.COPY_NAMES[30] is None
    m = bench.run([word], E=e, A=a, c=1)
    assert (m.register("A"), m.c, m.ov) == (result, c, ov)


def test_4_2_raddc_with_c_1_carries_into_high_word(bench):
    m = bench.run([copy("RADDC", "E", "A")], E=0x0001, A=0x0002, c=1)
    assert (m.register("A"), m.c, m.ov) == (0x0004, 0, 0)


def test_4_2_raddc_carry_chain_ffff(bench):
    m = bench.run([copy("RADDC", "E", "A")], E=0xFFFF, A=0x0000, c=1)
    assert (m.register("A"), m.c, m.ov) == (0x0000, 1, 0)


def test_4_2_raddi_complement_is_subtract(bench):
    m = bench.run([copy("RADDI", "T", "A", complement=1)], T=5, A=3)
    assert (m.register("A"), m.c) == (0xFFFE, 0)


def test_4_2_rcpyi_complement_negates(bench):
    assert bench.run([copy("RCPYI", "T", "A", 1)], T=5).register("A") == 0xFFFB


def test_4_2_rcpy_complement_z_is_minus_one(bench):
    assert bench.run([copy("RCPY", "Z", "A", 1)], A=7).register("A") == 0xFFFF


def test_4_2_reading_p_gives_p_instr_plus_1(bench):
    # RCPYI P,L = link: L ← P_instr + 2
    assert bench.run([copy("RCPYI", "P", "L")]).register("L") == AT + 2


def test_4_2_writing_p_branches(bench):
    m = bench.run([copy("RCPY", "L", "P")], L=0x1357)
    assert m.p == 0x1357


def test_4_2_writing_z_is_discarded(bench):
    m = bench.run([copy("RCPY", "A", "Z")], A=0x1234)
    assert m.register("Z") == 0 and m.regs[0] == 0


def test_4_2_unnamed_code_executes_by_formula(bench):
    # code 1 = AND with k = 1: s & 0
    word = isa.copy_word(1, isa.A, isa.E)
    assert isa.COPY_NAMES[1] is None
    assert bench.run([word], E=0xFFFF, A=0x1234).register("A") == 0


# ------------------------------------------------------------------ 4.3 shifts
@pytest.mark.parametrize("name, count, a, result", [
    ("SARS", 1, 0x8004, 0xC002), ("SARS", 0, 0x8004, 0x8004), ("SARS", 16, 0x8000, 0xFFFF),
    ("SARS", 31, 0x4000, 0x0000), ("SALS", 1, 0x0003, 0x0006), ("SALS", 16, 0x0003, 0x0000),
    ("SCRS", 4, 0x1234, 0x4123), ("SCRS", 16, 0x1234, 0x1234), ("SCLS", 4, 0x1234, 0x2341),
    ("SCLS", 31, 0x1234, 0x091A),
])
def test_4_3_single_shifts(bench, name, count, a, result):
    m = bench.run([shift(name, count)], A=a, E=0x5A5A, c=1)
    assert (m.register("A"), m.register("E"), m.c) == (result, 0x5A5A, 1)


@pytest.mark.parametrize("name, count, ea, result", [
    ("SARD", 4, 0x80000010, 0xF8000001), ("SARD", 31, 0x80000000, 0xFFFFFFFF),
    ("SALD", 1, 0x00018000, 0x00030000), ("SALD", 16, 0x00001234, 0x12340000),
    ("SCRD", 8, 0x12345678, 0x78123456), ("SCLD", 8, 0x12345678, 0x34567812),
    ("SCLD", 0, 0x12345678, 0x12345678), ("SARD", 0, 0x80000001, 0x80000001),
])
def test_4_3_double_shifts_e_on_the_left(bench, name, count, ea, result):
    m = bench.run([shift(name, count)], E=ea >> 16, A=ea & 0xFFFF)
    assert (m.register("E") << 16 | m.register("A")) == result


@pytest.mark.parametrize("name, count, ea, ov", [
    ("SALD", 1, 0x40000000, 1), ("SALD", 1, 0x20000000, 0), ("SALD", 3, 0x0FFFFFFF, 0),
    ("SALD", 4, 0x0FFFFFFF, 1),
    ("SALD", 2, 0xE0000000, 0), ("SALD", 3, 0xE0000000, 1), ("SALD", 0, 0x40000000, 0),
    ("SALS", 1, 0x4000, 1), ("SALS", 16, 0x8000, 1), ("SALS", 16, 0x0000, 0),
    # a bit passes through the sign and leaves it again: the final sign alone would say no
    ("SALS", 2, 0x4000, 1), ("SALD", 2, 0x40000000, 1),
])
def test_4_3_arithmetic_left_overflow(bench, name, count, ea, ov):
    double = name.endswith("D")
    regs = {"E": ea >> 16, "A": ea & 0xFFFF} if double else {"A": ea}
    assert bench.run([shift(name, count)], **regs).ov == ov


def test_4_3_circular_and_right_shifts_leave_ov(bench):
    assert bench.run([shift("SCLD", 1)], E=0x4000, ov=0).ov == 0
    assert bench.run([shift("SARD", 5)], E=0x4000, ov=1).ov == 1


def test_4_3_indexed_count_mod_32(bench):
    m = bench.run([shift("SALS", 3, x=1, b=1)], A=1, X=0x0010, B=0x0011)
    # (3 + 16 + 17) mod 32 = 4
    assert m.register("A") == 0x0010


def test_4_3_op2_with_bits_4_5_is_illegal(bench):
    m = bench.machine([0x2C00])
    before = m.snapshot()
    with pytest.raises(MachineFault):
        m.run(max_instructions=1, fast=bench.fast)
    assert m.snapshot() == before


# ------------------------------------------------------------------ 5. fetch
def test_5_p_advances_before_the_instruction(bench):
    assert bench.run([page0(isa.OP_LDA, 0x20)]).p == AT + 1


# ------------------------------------------------------------------ 6. direct control
def test_6_rd_c0_clears_ov_keeps_c(bench):
    m = bench.run([0x10C0], ov=1, c=1, A=0x1234)
    assert (m.ov, m.c, m.register("A"), m.p) == (0, 1, 0x1234, AT + 1)


@pytest.mark.parametrize("word", [0x1041, 0x1042, 0x1044, 0x1048, 0x1050, 0x1081, 0x00C0,
                                  0x1001, 0x10C1])
def test_6_other_direct_codes_fault_without_handler(bench, word):
    m = bench.machine([word], ov=1)
    with pytest.raises(MachineFault) as info:
        m.run(max_instructions=1, fast=bench.fast)
    assert info.value.p == AT and info.value.word == word
    assert m.p == AT and m.ov == 1 and m.instructions == 0


@pytest.mark.parametrize("word", [0x1081, 0x109F, 0x10BF])
def test_6_smp_faults_as_not_modelled(bench, word):
    """docs/isa.md#smp: SMP (1081..10BF) is named but not emulated in version 1."""
    m = bench.machine([word], ov=1)
    with pytest.raises(MachineFault) as info:
        m.run(max_instructions=1, fast=bench.fast)
    assert info.value.reason == "SMP (multiple-precision mode) is not modelled (docs/isa.md#smp)"
    assert info.value.text == f"SMP {'ZPLTXBEA'[word & 7]},{(word >> 3) & 7}"
    assert m.p == AT and m.ov == 1 and m.instructions == 0


def test_6_on_direct_refuses_smp_and_rd_c0():
    m = Machine()
    for code in (0x81, 0x9F, 0xBF):
        with pytest.raises(ValueError, match="is SMP: SMP .multiple-precision mode. is not"):
            m.on_direct("RD", code, lambda mach: None)
    with pytest.raises(ValueError, match="built in"):
        m.on_direct("RD", 0xC0, lambda mach: None)
    for op, code in (("RD", 0x80), ("RD", 0xC1), ("WD", 0x81)):
        m.on_direct(op, code, lambda mach: None)
    assert m.direct_handlers.keys() == {(isa.OP_RD, 0x80), (isa.OP_RD, 0xC1), (isa.OP_WD, 0x81)}


def test_6_registered_handler_runs(bench):
    m = bench.machine([0x0042, page0(isa.OP_LDA, 0x20)])
    seen = []
    m.on_direct("WD", 0x42, lambda mach: seen.append((mach.p, mach.register("A"))))
    m.run(max_instructions=2, fast=bench.fast)
    assert seen == [(AT + 1, 0)] and m.p == AT + 2 and m.instructions == 2


def test_6_memory_addressed_io_faults(bench):
    m = bench.machine([0x1800 | 0x05])
    with pytest.raises(MachineFault):
        m.run(max_instructions=1, fast=bench.fast)


# ------------------------------------------------------------------ 7. faults
def test_7_fault_names_p_word_disassembly_and_keeps_state(bench):
    m = bench.machine([0x2C05], A=5, ov=1, c=1)
    before = m.snapshot()
    with pytest.raises(MachineFault) as info:
        m.run(max_instructions=5, fast=bench.fast)
    fault = info.value
    assert (fault.p, fault.word, fault.text) == (AT, 0x2C05, "DATA X'2C05'")
    assert "0400" in str(fault) and "2C05" in str(fault)
    assert m.snapshot() == before


def test_7_small_memory_operand_outside_faults(bench):
    m = bench.machine([page0(isa.OP_LDA, 0x20, i=1)], at=0x10, memory_words=256,
                      memory={0x20: 0x4000})
    with pytest.raises(MachineFault, match="outside memory"):
        m.run(max_instructions=1, fast=bench.fast)
    assert m.p == 0x10


def test_7_small_memory_fetch_outside_faults(bench):
    m = bench.machine([page0(isa.OP_B, 0x20, i=1)], at=0x10, memory_words=256,
                      memory={0x20: 0x4000})
    with pytest.raises(MachineFault, match="fetch"):
        m.run(max_instructions=2, fast=bench.fast)
    assert m.p == 0x4000 and m.instructions == 1


def test_7_breakpoint_and_budget_are_not_faults(bench):
    m = bench.machine([rel(isa.OP_B, 0)])                    # B $ : a tight loop
    assert m.run(max_instructions=10, fast=bench.fast).value == "budget"
    assert m.instructions == 10
    m = bench.machine([0x10C0, 0x10C0, rel(isa.OP_B, -2)])
    assert m.run(until=AT + 2, max_instructions=10, fast=bench.fast).value == "breakpoint"
    assert m.instructions == 2 and m.p == AT + 2


# ------------------------------------------------------------------ 8. timing
@pytest.mark.parametrize("word, cycles", [
    (page0(isa.OP_LDA, 0x20), 2), (page0(isa.OP_LDA, 0x20, i=1), 3), (page0(isa.OP_STA, 0x20), 2),
    (page0(isa.OP_IM, 0x20), 3), (page0(isa.OP_B, 0x20), 1), (page0(isa.OP_B, 0x20, i=1), 2),
    (branch("BAZ", 3), 1), (copy("RCPY", "A", "E"), 1), (0x10C0, 2), (page0(isa.OP_MUL, 0x20), 2),
    (page0(isa.OP_DIV, 0x20), 2), (shift("SALD", 3), 1)])
def test_8_cycles_per_instruction(bench, word, cycles):
    assert bench.run([word], memory={0x20: 0x0020}).cycles == cycles


def test_8_microseconds_extras(bench):
    m = bench.run([page0(isa.OP_MUL, 0x20), page0(isa.OP_DIV, 0x20), shift("SALD", 3)], steps=3,
                  memory={0x20: 3})
    assert m.microseconds == pytest.approx(5 * 0.9 + 6.3 + 11.7 + 0.3)


# ------------------------------------------------------------------ encoders agree with decode
def test_encoders_round_trip_through_decode():
    word = isa.memory_word(isa.OP_STA, -3, relative=True, indirect=True, indexed=True)
    dec = isa.decode(word)
    assert (dec.mnemonic, dec.r, dec.i, dec.x, dec.disp) == ("STA", 1, 1, 1, -3)
    assert isa.memory_word(isa.OP_LDA, 0xAB, indexed=True, based=True) == 0x83AB
    assert isa.branch_word("BIX", -5) == 0x67FB
    assert isa.shift_word("SALD", 3) == 0x20A3
    with pytest.raises(ValueError):
        isa.memory_word(isa.OP_LDA, 256, relative=True)
