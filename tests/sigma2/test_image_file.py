"""Image files (``sigma2.image``; docs/machine.md#image-files): one reader for
``Machine.load_image``, ``sigma2 run`` and ``sigma2 dasm``, one writer for ``sigma2 link``; a
doubtful line is an error, never a comment and never silently overridden
(docs/reliability.md#untrusted-files)."""
import pytest
from click.testing import CliRunner

from sigma2 import Machine
from sigma2.cli import main
from sigma2.errors import SourceError
from sigma2.image import image_text, parse_image, read_image

WORDS = "0400 2C00\n0401 10C0\n"


@pytest.mark.parametrize("line, column, message", [
    ("* entry 12345", 9, "'12345' is not 1 to 4 hexadecimal digits"),
    ("* entry zz", 9, "'zz' is not 1 to 4 hexadecimal digits"),
    ("* entry", 1, "expected '* entry LLLL'"),
    ("* entry 0400 0401", 1, "expected '* entry LLLL'"),
    ("*ENTRY +400", 8, "'+400' is not 1 to 4"),
    ("  * Entry point", 11, "'point' is not 1 to 4"),
    ("* entry ٤٠٠", 9, "is not 1 to 4 hexadecimal digits"),
])
def test_a_bad_entry_line_is_an_error_not_a_comment(line, column, message):
    """`* entry 12345` was read as a comment and the run started elsewhere."""
    with pytest.raises(SourceError) as info:
        parse_image(f"{line}\n{WORDS}", "p.img")
    assert (info.value.line, info.value.column) == (1, column)
    assert message in info.value.message


@pytest.mark.parametrize("text, line, message", [
    ("0400 0001\n0401 0002\n400 0003\n", 3, "address 0400 is given twice (first at line 1)"),
    ("* entry 0400\n" + WORDS + "* entry 0401\n", 4, "a second entry line (the first is line 1)"),
])
def test_something_given_twice_is_an_error_naming_both_lines(text, line, message):
    """An address given twice: the last won silently."""
    with pytest.raises(SourceError) as info:
        parse_image(text, "p.img")
    assert info.value.line == line and info.value.message == message


def test_an_entry_outside_memory_is_refused():
    with pytest.raises(SourceError, match="address 0400 is outside memory"):
        parse_image("* entry 0400\n0000 0001\n", memory_words=256)


def test_comments_entry_and_default_start():
    image = parse_image("* sigma2 image\n# a comment\n* entryway is a word\n\n0400 1 # x\n")
    assert image.cells == [(0x400, 1)] and image.entry is None and image.start == 0x400
    assert parse_image("* entry 401\n" + WORDS).start == 0x401


def test_a_non_ascii_byte_is_located(tmp_path):
    path = tmp_path / "p.img"
    path.write_bytes(b"0400 2C00\n0401 10\xc3\xa9\n")
    with pytest.raises(SourceError) as info:
        read_image(path)
    assert (info.value.line, info.value.column) == (2, 8)
    assert info.value.message == "cannot read image: byte X'C3' is not ASCII text"


def test_load_image_returns_the_image_and_run_starts_at_its_entry(tmp_path):
    path = tmp_path / "p.img"
    path.write_text("* entry 0401\n" + WORDS)
    m = Machine()
    image = m.load_image(path)
    assert image.entry == 0x401 and int(m.mem[0x400]) == 0x2C00
    result = CliRunner().invoke(main, ["run", str(path), "--max", "1"])
    assert result.exit_code == 0 and "stopped: budget at P=0402" in result.output


def test_the_writer_keeps_every_comment_on_one_ascii_line():
    """A file name with a line end or non-ASCII letters must not break the image it names."""
    text = image_text({0x401: 2, 0x400: 1}, 0x400, ["linked from a\nb.obj prög.obj"])
    assert text == ("* linked from a\\nb.obj pr\\xf6g.obj\n* entry 0400\n0400 0001\n"
                    "0401 0002\n")
    assert parse_image(text) == ([(0x400, 1), (0x401, 2)], 0x400)


def test_link_output_with_odd_object_names_reads_back(tmp_path):
    src = tmp_path / "ok.asm"
    src.write_text(" DATA 1\n END $\n")
    obj = tmp_path / "prög\nx.obj"
    assert CliRunner().invoke(main, ["asm", str(src), "-o", str(obj)]).exit_code == 0
    img = tmp_path / "ok.img"
    result = CliRunner().invoke(main, ["link", str(obj), "--place", "OK=300", "-o", str(img)])
    assert result.exit_code == 0, result.output
    assert read_image(img) == ([(0x300, 1)], 0x301)
