"""The line rule (docs/reliability.md#lines): one line rule for every reader of text
(``sigma2.text.split_lines`` and ``line_column``): ``\\n`` ends a line, ``\\r\\n`` is one end, and
nothing else - form feed, ``\\x1c``-``\\x1e``, ``\\x85``, ``\\u2028`` and ``\\u2029`` (where
``str.splitlines()`` also splits) are characters of their line. So every error is reported on the
line that editors and ``grep -n`` show: in an assembler source, an X-REF file, an image file, a
scenario CSV, a sweep spec (JSON and TOML) and an object file."""
from __future__ import annotations

import re
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from kss747 import catalog, sweep
from kss747.errors import Kss747Error
from sigma2.asm import assemble_file, load_xrefs
from sigma2.asm.objfile import read_object
from sigma2.errors import SourceError
from sigma2.image import read_image
from sigma2.text import line_column, split_lines

REPO = Path(__file__).resolve().parents[2]
SPLIT_ONLY = ["\x0c", "\x1c", "\x1d", "\x1e", "\x85", "\u2028", "\u2029"]
"""Where ``str.splitlines()`` splits and the line rule does not."""
NOT_ASCII = {"\x85", "\u2028", "\u2029"}
NOT_IN_SOURCES = {"\x1c", "\x1d", "\x1e"}        # control characters: a source is refused


@given(st.text(alphabet="ab\n\r\x0c\x85\u2028", max_size=30))
def test_lines_end_at_newline_only_and_crlf_is_one_end(text):
    lines = split_lines(text)
    pieces = text.split("\n")
    if pieces[-1] == "":
        pieces.pop()
    assert lines == [p[:-1] if p.endswith("\r") else p for p in pieces]
    for index in range(len(text) + 1):
        line, column = line_column(text, index)
        assert line == text[:index].count("\n") + 1
        assert column == len(text[:index].split("\n")[-1]) + 1


def located(error) -> tuple[int, int]:
    match = re.search(r":(\d+):(\d+):", str(error)) or re.search(r"line (\d+), column (\d+)",
                                                                 str(error))
    assert match, str(error)
    return int(match.group(1)), int(match.group(2))


@pytest.mark.parametrize("sep", [s for s in SPLIT_ONLY if s not in NOT_IN_SOURCES] + ["\r"])
def test_assembler_and_xref_errors_are_on_their_grep_line(tmp_path, sep):
    src = tmp_path / "t.asm"
    src.write_text(f"* comment{sep}more\r\n         LDA  1\n         FOO  1\n         END\n",
                   newline="")
    a = assemble_file(str(src))
    assert [e.line for e in a.errors] == [3] and "FOO" in str(a.errors[0])
    _, errors = load_xrefs([str(src)])
    assert errors and errors[0].line == 3


@pytest.mark.parametrize("sep", [s for s in SPLIT_ONLY if s not in NOT_ASCII])
def test_image_errors_are_on_their_grep_line(tmp_path, sep):
    image = tmp_path / "t.img"
    image.write_text(f"* comment{sep}more\n0400 0000\nZZZZ 0000\n")
    with pytest.raises(SourceError) as info:
        read_image(image)
    assert info.value.line == 3


@pytest.mark.parametrize("sep", SPLIT_ONLY)
def test_scenario_csv_errors_are_on_their_grep_line(scenario_csv, sep):
    path = scenario_csv("s.csv")
    lines = path.read_text().split("\n")
    lines[3] = "x" + lines[3]                            # line 4 of the file: its 3rd data row
    path.write_text(f"# a comment{sep}on line 1\n" + "\n".join(lines))
    with pytest.raises(Kss747Error, match=r"s\.csv:5: column MFXWB: 'x"):
        catalog.get(str(path)).history(0.5)


def test_scenario_csv_rows_are_located_by_their_first_line_with_crlf(scenario_csv):
    path = scenario_csv("s.csv")
    lines = path.read_text().split("\n")
    lines[2] = lines[2].replace(",", ',"\n"', 1)            # a quoted field holding a line end
    path.write_text("\r\n".join(lines), newline="")
    with pytest.raises(Kss747Error, match=r"s\.csv:3: "):
        catalog.get(str(path)).history(0.5)


@pytest.mark.parametrize("sep", sorted(NOT_ASCII))
def test_spec_errors_are_on_their_grep_line(tmp_path, sep):
    """JSON (the parser's position, located by the line rule) and TOML (tomllib counts ``\\n``
    only as well)."""
    json_spec = tmp_path / "s.json"
    json_spec.write_text(f'{{"scenarios": ["rest"],\n "variants": [{{"name": "a{sep}b"}}],\n'
                         ' "seconds": }\n')
    with pytest.raises(sweep.SpecError) as info:
        sweep.load_spec(json_spec)
    assert located(info.value) == (3, 13)
    toml_spec = tmp_path / "s.toml"
    toml_spec.write_text(f'# a comment{sep}on line 1\nscenarios = ["rest"]\nseconds = \n')
    with pytest.raises(sweep.SpecError) as info:
        sweep.load_spec(toml_spec)
    assert located(info.value)[0] == 3


READERS = [(assemble_file, "t.asm", "* one\u2028still one\n*\x0c\n* here{sep}\n END\n", (3, 7),
            sorted(NOT_IN_SOURCES)),                 # a control character: refused where it is
           (read_object, "t.obj", '{{"format": "a{sep}b",\n\n  "modules": ]\n', (3, 14),
            sorted(NOT_ASCII))]


@pytest.mark.parametrize("reader, name, text, where, sep",
                         [(r, n, t, w, sep) for r, n, t, w, seps in READERS for sep in seps])
def test_a_refused_file_is_located_by_the_line_rule(tmp_path, reader, name, text, where, sep):
    path = tmp_path / name
    path.write_text(text.format(sep=sep))
    with pytest.raises(SourceError) as info:
        reader(str(path))
    assert (info.value.line, info.value.column) == where


def test_no_reader_splits_lines_any_other_way():
    """``str.splitlines`` appears nowhere in the packages: every reader goes through the one
    helper."""
    offenders = [f"{p.relative_to(REPO)}:{n}" for d in ("sigma2", "kss747")
                 for p in sorted((REPO / d).rglob("*.py"))
                 for n, line in enumerate(p.read_text().split("\n"), 1) if ".splitlines(" in line]
    assert offenders == []
