"""sigma2.files: the one bounded input reader of both packages (docs/reliability.md#inputs). The
outputs: tests/sigma2/test_outputs.py."""
from __future__ import annotations

import os

import pytest

from sigma2 import files
from sigma2.errors import ArgumentError, SourceError

# --- inputs: regular files of a stated size only -----------------------------------------------

def test_read_input_takes_a_regular_file_up_to_its_limit(tmp_path):
    path = tmp_path / "in.txt"
    path.write_bytes(b"x" * 100)
    assert files.read_input(str(path), 100, "source") == b"x" * 100
    with pytest.raises(SourceError, match=r"in.txt: cannot read source: larger than the limit "
                                          r"of 99 bytes"):
        files.read_input(str(path), 99, "source")
    # (a file that cannot be opened was the OSError, for each of six callers to word)
    with pytest.raises(SourceError, match=r"none: cannot read input: No such file or directory"):
        files.read_input(str(tmp_path / "none"), 100)


def test_read_text_locates_the_first_byte_that_is_not_text(tmp_path):
    """Defect: the sweep spec, scenario CSV and geometry readers each decoded on their own and
    named the file only (``not UTF-8 text (byte 9)``); read_text is the one decoder and names the
    line and column (characters from 1) of the first bad byte."""
    path = tmp_path / "t.txt"
    path.write_bytes("a\nbé".encode() + b"\xff\n")          # é: two bytes, one character
    with pytest.raises(SourceError) as info:
        files.read_text(str(path), 100, "spec")
    assert str(info.value) == f"{path}:2:3: cannot read spec: byte X'FF' is not UTF-8 text"
    path.write_bytes(b"\xef\xbb\xbfname\n")
    assert files.read_text(str(path), 100, "spec", "utf-8-sig") == "name\n"
    with pytest.raises(SourceError, match=r"t.txt:1:1: cannot read image: byte X'EF' is not ASCII"):
        files.read_text(str(path), 100, "image", "ascii")
    with pytest.raises(ArgumentError):
        files.read_text(str(path), 100, "spec", "latin-1")


def test_read_input_refuses_devices_fifos_and_directories_at_once(tmp_path):
    """Bounded inputs (docs/reliability.md#inputs): /dev/zero as an input gave MemoryError; a FIFO
    with no writer must not hang the reader either."""
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    for path, kind in (("/dev/zero", "a character device"), (str(fifo), "a FIFO"),
                       (str(tmp_path), "a directory")):
        with pytest.raises(SourceError) as info:
            files.read_input(path, 1 << 20, "image")
        assert info.value.line == 0 and str(info.value) == (
            f"{path}: cannot read image: it is {kind}, not a regular file")


@pytest.mark.parametrize("command", [["asm", "/dev/zero"], ["asm", "ok.asm", "-x", "/dev/zero"],
                                     ["asm", "xref.asm"], ["link", "/dev/zero", "-o", "x.img"],
                                     ["run", "/dev/zero"], ["dasm", "/dev/zero"]])
def test_every_sigma2_input_is_read_through_the_bounded_reader(tmp_path, monkeypatch, command):
    """Sources, X-REF files (by option and by *#XREF), object files and images."""
    from click.testing import CliRunner

    from sigma2.cli import main
    monkeypatch.chdir(tmp_path)
    (tmp_path / "ok.asm").write_text("         LDA  1\n         END\n")
    (tmp_path / "xref.asm").write_text("*#XREF /dev/zero\n         LDA  1\n         END\n")
    result = CliRunner().invoke(main, command)
    assert result.exit_code == 1 and isinstance(result.exception, SystemExit)
    assert "/dev/zero: cannot read " in result.output and "a character device" in result.output
    assert not (tmp_path / "x.img").exists()


def test_an_oversized_source_is_refused_with_the_limit(tmp_path, monkeypatch):
    from sigma2.asm import assemble_file
    path = tmp_path / "big.asm"
    path.write_text("* comment\n" * 100)
    monkeypatch.setattr("sigma2.asm.xref.SOURCE_LIMIT", 999)
    with pytest.raises(SourceError, match="cannot read source: larger than the limit of 999"):
        assemble_file(str(path))
