"""hypothesis: random and mutated source text never raises anything but located errors (and
located warnings), and never hangs: every example is small, and settling EQUs is linear."""
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sigma2.asm import assemble_lines, check
from sigma2.asm.listing import listing_text, words_text
from sigma2.errors import SourceError, SourceErrors

SAMPLE = """\
         DEF      MAIN
         SREF     MZ
         CSECT
         ORG      X'0000'
MAIN     LDA      FAR           FAR: THROUGH ADRL
         AND      BIT4&8
         BAZ      $+2
         B        *X'FD'
         BASE     X'1000'
         LDA      X'10AA'+1,1
         RADDI    *E,T
         SALD     3,1
         BIX      MAIN
         STA      MZ,1
KP13     DEC      25E-2B1,-03E-2B3
KP14     EQU      KP13+1
BIT4&8   DATA     X'0880',-20,KP14-KP13
FAR      EQU      X'0FE0'
         ADRL     FAR
         ADRL     MZ
K        RES      2
         END      MAIN
"""

PIECES = st.sampled_from(list("ABXZ019$*+-,'() \t&E.#²٣") + [
    "\n", "LDA ", " DATA ", "X'", " EQU ", " ORG ", " RES ", " DEC ", " BIX ", "*#XREF ", " RCPY ",
    " END ", " BASE ", "9" * 40, " " * 30, " " * 60])
"""Also non-ASCII digits ('²'.isdigit() is true) and runs of blanks and digits that carry text
into columns 73-80 and beyond (docs/isa.md#cards)."""
SOURCE = st.lists(PIECES, max_size=60).map("".join)


def run(text: str) -> None:
    lines = text.split("\n")
    a = assemble_lines(lines, "fuzz.asm")
    listing = listing_text(a)
    words_text(a)
    for err in a.errors + a.warnings:
        assert isinstance(err, SourceError) and err.line >= 1 and err.column >= 1
        if err.file == "fuzz.asm":             # not an error inside an *#XREF file
            assert err.line <= len(lines) and err.column <= len(lines[err.line - 1]) + 1, err
    for w in a.warnings:      # only operand text in columns 73-80 and statements after END
        assert (w.column == 73 and len(lines[w.line - 1].rstrip("\r")) > 72) \
            or "after END" in w.message
    marks = [row for row in listing.split("\n") if row.startswith("*** ERROR")]
    assert len(marks) == len(a.errors) and f"\n{len(a.errors)} ERROR" in listing
    warned = [row for row in listing.split("\n") if row.startswith("*** WARNING")]
    assert len(warned) == len(a.warnings)
    try:
        check(a)
    except SourceErrors:
        pass


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(SOURCE)
def test_random_text(text):
    run(text)


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(st.integers(0, len(SAMPLE)), st.integers(0, 6),
                          st.lists(PIECES, max_size=3).map("".join)), max_size=6))
def test_mutated_sample(edits):
    text = SAMPLE
    for position, cut, insert in edits:
        text = text[:position] + insert + text[position + cut:]
    run(text)


def test_sample_is_clean():
    check(assemble_lines(SAMPLE.split("\n"), "sample.asm"))


@settings(max_examples=200, deadline=None)
@given(st.binary(max_size=200))
def test_random_bytes_in_a_file(tmp_path_factory, data):
    from sigma2.asm import assemble_file
    path = tmp_path_factory.mktemp("fuzz") / "bytes.asm"
    path.write_bytes(data)
    try:
        assemble_file(str(path))
    except SourceError as err:                 # not text: one error, at its first bad byte
        assert err.line >= 1 and err.column >= 1 and "not a source text file" in err.message
        return
    run("\n".join(data.decode("utf-8-sig").splitlines()))


def test_unreadable_xref_file_is_reported_at_its_line(tmp_path):
    """A ``*#XREF`` file that cannot be read (a directory, a missing file) is one error located
    at the including line, not a whole-file error of another file (found by test_random_text)."""
    from sigma2.asm import assemble_file
    for target, why in ((".", "it is a directory"), ("nothere.asm", "No such file")):
        path = tmp_path / "a.asm"
        path.write_text(f"*#XREF {target}\n         LDA  1\n         END\n")
        (err,) = assemble_file(str(path)).errors
        assert (err.file, err.line) == (str(path), 1) and why in err.message, err
