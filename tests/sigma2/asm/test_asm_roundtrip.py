"""Round trip: every one of the 65,536 words, disassembled and re-assembled at the same
address, gives the same word (docs/assembler.md#round-trip). One assembly of one source holding all
of them."""
import pytest

from sigma2.asm import assemble_lines
from sigma2.disasm import disassemble


def address_of(word: int) -> int:
    """A bijection word → address, so that every word sits at a different, unrelated place."""
    return (word * 40503 + 12345) & 0xFFFF


@pytest.mark.slow
def test_every_word_round_trips_through_disasm_and_asm():
    lines = ["RT CSECT"]
    for word in range(0x10000):
        lines += [f" ORG X'{address_of(word):04X}'", " " + disassemble(word)]
    lines.append(" END")
    a = assemble_lines(lines, "roundtrip.asm")
    assert [str(e) for e in a.errors[:5]] == []
    got = {w.loc: w.word for w in a.words}
    bad = [(w, disassemble(w), got.get(address_of(w))) for w in range(0x10000)
           if got.get(address_of(w)) != w]
    assert bad[:10] == [] and len(got) == 0x10000


def test_smp_assembles_to_the_word_it_disassembles_from():
    """``SMP r,n`` (docs/isa.md#smp) for every 1081..10BF, registers by name and by number;
    SMP Z,0 (= RD X'80') and counts outside 0..7 are located errors."""
    lines = ["SM CSECT"] + [" " + disassemble(word) for word in range(0x1081, 0x10C0)]
    lines += [" SMP 7,3", " SMP X2,1", " END"]
    a = assemble_lines(lines, "smp.asm")
    assert a.errors == []
    assert [w.word for w in a.words] == list(range(0x1081, 0x10C0)) + [0x109F, 0x108D]
    bad = assemble_lines([" SMP Z,0", " SMP A,8", " SMP A", " END"], "bad.asm")
    assert [str(e) for e in bad.errors] == [
        "bad.asm:1:6: SMP Z,0 is not an SMP word (it is RD X'80')",
        "bad.asm:2:8: SMP count must be absolute, 0..7",
        "bad.asm:3:6: SMP needs a register and a count: register,count"]
