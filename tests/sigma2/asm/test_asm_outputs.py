"""``sigma2 asm`` never writes over a file it reads, nor two outputs into one file
(docs/reliability.md#outputs; docs/assembler.md#outputs: "an input file given as output is
refused"). Files are compared resolved (same device and inode, or the same real path), not as
strings."""
import os
import shutil
from pathlib import Path

import pytest
from click.testing import CliRunner

from sigma2.cli import main

REPO = Path(__file__).resolve().parents[3]
OK = "         LDA  1\n         END\n"


@pytest.fixture
def sources(tmp_path):
    """A copy of asm/ (the programs and the X-REF files their *#XREF lines name)."""
    shutil.copytree(REPO / "asm", tmp_path / "asm", ignore=shutil.ignore_patterns("original"))
    return tmp_path / "asm"


def contents(directory: Path) -> dict:
    return {p: p.read_bytes() for p in sorted(directory.rglob("*")) if p.is_file()}


@pytest.mark.parametrize("option, victim", [
    ("--listing", "MOTXREF.asm"), ("--words", "reconstructed/EXTXREF.asm"),
    ("-o", "reconstructed/FLTXREF.asm")])
def test_a_file_read_through_xref_is_refused_as_output(sources, option, victim):
    """`sigma2 asm asm/MAINMN1.asm --listing asm/MOTXREF.asm` overwrote MOTXREF.asm."""
    before = contents(sources)
    result = CliRunner().invoke(main, ["asm", str(sources / "MAINMN1.asm"),
                                       option, str(sources / victim)])
    assert result.exit_code == 1 and result.exception.__class__ is SystemExit
    assert result.stderr == (f"error: {sources / victim}: cannot write: it is one of the input "
                             "files\n")
    assert contents(sources) == before


def test_a_nested_xref_file_is_an_input_too(tmp_path):
    (tmp_path / "inner.asm").write_text(" ASECT\nV EQU 5\n END\n")
    (tmp_path / "outer.asm").write_text("*#XREF inner.asm\n ASECT\nW EQU 6\n END\n")
    (tmp_path / "p.asm").write_text("*#XREF outer.asm\n LDA V\n END\n")
    result = CliRunner().invoke(main, ["asm", str(tmp_path / "p.asm"),
                                       "--listing", str(tmp_path / "inner.asm")])
    assert result.exit_code == 1 and "inner.asm: cannot write: it is one of the input" \
        in result.stderr
    assert (tmp_path / "inner.asm").read_text() == " ASECT\nV EQU 5\n END\n"


def test_a_missing_xref_file_named_by_the_source_is_not_created(tmp_path):
    (tmp_path / "p.asm").write_text("*#XREF defs.asm\n" + OK)
    result = CliRunner().invoke(main, ["asm", str(tmp_path / "p.asm"),
                                       "--listing", str(tmp_path / "defs.asm")])
    assert result.exit_code == 1 and not (tmp_path / "defs.asm").exists()


@pytest.mark.parametrize("spelling", ["./{}", "sub/../{}", "link-{}", "hard-{}"])
def test_inputs_are_compared_resolved_not_as_strings(tmp_path, spelling):
    (tmp_path / "sub").mkdir()
    src = tmp_path / "ok.asm"
    src.write_text(OK)
    os.symlink(src, tmp_path / "link-ok.asm")
    os.link(src, tmp_path / "hard-ok.asm")
    result = CliRunner().invoke(main, ["asm", str(src), "-o",
                                       str(tmp_path / spelling.format("ok.asm"))])
    assert result.exit_code == 1 and "cannot write: it is one of the input files" in result.stderr
    assert src.read_text() == OK


@pytest.mark.parametrize("first, second, spelled", [
    ("--listing", "-o", "x"), ("--words", "--listing", "./x"), ("-o", "--words", "d/../x")])
def test_the_same_path_for_two_outputs_is_refused(tmp_path, first, second, spelled):
    """`--listing x -o x` silently kept only the object file."""
    (tmp_path / "d").mkdir()
    src = tmp_path / "ok.asm"
    src.write_text(OK)
    result = CliRunner().invoke(main, ["asm", str(src), first, str(tmp_path / "x"),
                                       second, str(tmp_path / spelled)])
    assert result.exit_code == 1 and not (tmp_path / "x").exists()
    a, b = sorted((first, second), key=["--listing", "--words", "-o"].index)   # checked in order
    earlier, later = (tmp_path / "x", tmp_path / spelled) if a == first else (
        tmp_path / spelled, tmp_path / "x")
    assert result.stderr == (f"error: {later}: cannot write: {earlier} names the same file for "
                             "another output\n")


@pytest.mark.parametrize("second", ["-", "/dev/stdout"])
def test_listing_and_words_cannot_both_go_to_stdout(tmp_path, second):
    """Standard output as an output (docs/reliability.md#outputs): `--listing - --words -`
    interleaved two outputs on stdout; it is a usage error, as two `-` outputs are for kss747 (also
    when one is /dev/stdout)."""
    src = tmp_path / "ok.asm"
    src.write_text(OK)
    result = CliRunner().invoke(main, ["asm", str(src), "--listing", "-", "--words", second])
    assert result.exit_code == 2 and result.stdout == ""
    assert "--listing and --words cannot both be - (standard output)" in result.stderr
    alone = CliRunner().invoke(main, ["asm", str(src), "--words", "-"])
    assert alone.exit_code == 0 and alone.stdout == "OK 0000 8001\n"


def test_link_refuses_an_object_file_as_its_output_however_spelled(tmp_path):
    src = tmp_path / "ok.asm"
    src.write_text(OK)
    obj = tmp_path / "ok.obj"
    assert CliRunner().invoke(main, ["asm", str(src), "-o", str(obj)]).exit_code == 0
    before = obj.read_bytes()
    os.symlink(obj, tmp_path / "alias.img")
    result = CliRunner().invoke(main, ["link", str(obj), "--place", "OK=100",
                                       "-o", str(tmp_path / "alias.img")])
    assert result.exit_code == 1 and "cannot write: it is one of the input files" in result.stderr
    assert obj.read_bytes() == before
