"""Table 2 of the report against the assembled constants (docs/sources.md#table-2, Appendix A /
Table 2).

Every K-parameter of Table 2 with a numeric program value must be a DEC word of MAINMN1, MAINMN2
or the X-REF block (directly, or through an EQU) whose value, read at the word's own B scale
(``DEC xBn``: word / 2^(15+n)), is the program value to within half an LSB — or be listed in
ERRATA.md table 3 as realised by an instruction (a shift or an add) instead of a word.
"""
from __future__ import annotations

import re
from pathlib import Path

import pytest

from sigma2.asm import appendix_b as ab
from sigma2.asm import assemble_file
from sigma2.asm import transcription as tr
from sigma2.isa import signed

ROOT = Path(__file__).resolve().parents[2]
SEED = ROOT / ab.SEED
ERRATA = ROOT / tr.ERRATA

B_SCALE = re.compile(r"B(-?\d+)$")


@pytest.fixture(scope="module")
def programs():
    return {n: assemble_file(ROOT / p) for n, p in tr.PART_SOURCES.items()}


def dec_word(name: str, programs):
    """(statement, word) of the DEC line that holds parameter ``name``, or None."""
    for num in (1, 2, 3):
        asm = programs[num]
        table = asm.symbol_table()
        if name not in table:
            continue
        value, flag = table[name]
        holder = asm if flag == "R" else programs[3]     # X / A symbols live in the X-REF block
        for st in holder.statements:
            if st.words and st.loc == value and st.line.mnemonic.text == "DEC":
                return st, st.words[0].word
    return None


def params():
    return [p for p in ab.table2(SEED) if p.value is not None]


def test_table2_is_read():
    names = [p.name for p in ab.table2(SEED)]
    assert len(names) == len(set(names)) > 60


@pytest.mark.parametrize("param", params(), ids=lambda p: p.name)
def test_program_value_is_the_dec_word(param, programs):
    rows = {r.printed: r for r in tr.load_errata(ERRATA) if r.field == "table2"}
    found = dec_word(param.name, programs)
    if found is None:
        assert param.name in rows, f"{param.name}: no DEC word and no ERRATA table-3 row"
        assert not rows[param.name].assembled.startswith("DEC")
        return
    st, word = found
    factor = 1.0
    if param.name in rows:      # Table 2 prints a multiple of the DEC value (ERRATA table 3)
        row = rows[param.name]
        m = re.fullmatch(r"DEC (\S+)` × (\d+)", row.assembled.strip("`"))
        assert m and m.group(1) == st.line.operand.text, row
        factor = float(m.group(2))
    m = B_SCALE.search(st.line.operand.text)
    n = int(m.group(1)) if m else 0
    scale = 2.0 ** (15 + n) / factor
    assert abs(signed(word) / scale - param.value) <= 0.5 / scale + 1e-12, (
        f"{param.name}: word {word:04X} at B{n} = {signed(word) / scale}, Table 2 {param.value}")


def test_table3_rows_name_table2_parameters(programs):
    names = {p.name for p in ab.table2(SEED)}
    for r in tr.load_errata(ERRATA):
        if r.field == "table2":
            assert r.printed in names
            assert (dec_word(r.printed, programs) is None) != r.assembled.startswith("DEC")


def test_every_table2_parameter_is_walked(programs):
    """No Table 2 parameter is skipped: each has a DEC word or an ERRATA table-3 row, and a
    parameter whose program value is not a plain number ('0,5 (shift)') must have a row."""
    rows = {r.printed for r in tr.load_errata(ERRATA) if r.field == "table2"}
    for p in ab.table2(SEED):
        if p.value is None:
            assert p.name in rows, p
        else:
            assert dec_word(p.name, programs) is not None or p.name in rows, p.name


@pytest.mark.parametrize("row", [r for r in tr.load_errata(ERRATA) if r.field == "table2"
                                 and not r.assembled.strip("`").startswith("DEC")],
                         ids=lambda r: r.printed)
def test_table3_instruction_is_at_its_printed_line(row, programs):
    """A parameter realised as an instruction (ERRATA table 3): the named instruction is the
    statement of that 1975 line, at the printed location, and its word is the printed word."""
    st = next(s for s in programs[row.part].statements if str(s.seq) == row.line)
    text = f"{st.line.mnemonic.text} {st.line.operand.text}"
    assert " ".join(text.split()) == " ".join(row.assembled.strip("`").split())
    assert f"{st.loc:04X}" == row.loc
    printed = ab.parse(SEED)[row.part].numbered()[int(row.line)]
    assert printed.loc == row.loc and printed.word == f"{st.words[0].word:04X}"
