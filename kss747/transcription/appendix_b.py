"""Appendix B (the 1975 listings) and Table 2, read out of the OCR text of the report.

The OCR of Appendix B is messy: columns separated by tabs on some pages and by runs of blanks
on others, markdown code fences and ``$...$`` maths wrapped around lines, pages where the OCR
emitted the numbered columns (line, location, word, flag) as one block and the source text as a
separate block further down, stray page numbers, bullets for ``*``, O/0 and I/1 and B/8
confusions.  This module does not repair any of it: it extracts, per part, exactly what is
printed, so that ``errata.py`` can hold the assembled transcriptions against it.  Every
difference must then be explained by a row of ``asm/ERRATA.md``.

What ``read_appendix_b(seed)`` extracts, per part (1 = MAINMN1, 2 = MAINMN2, 3 = the X-REF block):

* ``records``: one per printed listing line that begins with a line number: the line number,
  the printed location, object word and flag (as the raw 4-character tokens, e.g. ``'7486'``,
  not converted), the rest of the line (source text, if the OCR kept it on the same line), the
  line of the seed file it came from, and ``in_sequence`` (False for a number that does not
  continue the part's numbering, e.g. a stray page number or the console lines after Part 3).
  ``kind`` says what the hex fields are: ``'word'`` (location + object word), ``'loc'``
  (location only, e.g. ``RES``), ``'value'`` (a value + flag with no location: ``EQU``, ``END``)
  or ``'none'``.
* ``symbols``: the printed symbol table, one ``PrintedSymbol(name, value, flag, line)`` per
  entry, in printed order, names as printed (``MR0LLDL``, ``L00KYSIN``).

``table2(seed)`` reads Table 2: the K-parameters and their program values. The seed is the OCR
file (``SEED`` in a checkout of the repository); the command line is ``tools/appendix_b.py``.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

from sigma2.text import split_lines

SEED = "asm/original/baarspul-1975.txt"
"""Where a checkout of the repository keeps the OCR text of the report."""

PART_HEADER = re.compile(r"^\s*APPENDIX\s+B\s*,\s*PART\s+(\d)\s*$")
ERRORS_LINE = re.compile(r"^\s*\d+\s+ERRORS\s*$")
SYMTAB_START = re.compile(r"^\s*EQUALS\s+ERROR\b")
LINE_NUMBER = re.compile(r"^(\d{1,3})(?=\s|$)")
HEX4 = re.compile(r"^[0-9A-FO]{4}$")       # O kept: the OCR prints O for 0 in a few hex fields
FLAG = re.compile(r"^[ARXE]$")
SYMBOL_ENTRY = re.compile(r"(\S+)\s+([0-9A-FO]{4})\s+([ARXE])(?=\s|$)")
BULLETS = ("\u2022", "\u00b7")


@dataclass
class Record:
    part: int
    line: int            # the 1975 line number as printed
    kind: str            # 'word' | 'loc' | 'value' | 'none'
    loc: str | None      # printed location (raw token) — for kind 'value' the printed value
    word: str | None     # printed object word (raw token)
    flag: str | None     # printed flag A / R / X / E
    text: str            # the rest of the printed line (source text), normalised blanks
    seed_line: int       # 1-based line in the seed file
    in_sequence: bool = True


@dataclass
class PrintedSymbol:
    name: str
    value: str           # raw printed token
    flag: str
    seed_line: int


@dataclass
class Part:
    number: int
    records: list[Record] = field(default_factory=list)
    symbols: list[PrintedSymbol] = field(default_factory=list)
    lines: list[tuple[int, str]] = field(default_factory=list)   # (seed line, cleaned text)

    def numbered(self) -> dict[int, Record]:
        """In-sequence records by 1975 line number."""
        return {r.line: r for r in self.records if r.in_sequence}

    def words(self) -> list[Record]:
        return [r for r in self.records if r.in_sequence and r.kind == "word"]


def clean(line: str) -> str:
    """Strip the OCR wrapping of one line: fences, ``$`` maths, bullets for ``*``, tabs."""
    s = line.rstrip("\n")
    if s.strip().startswith("```"):
        return ""
    s = s.replace("\\$", "$")
    for b in BULLETS:
        s = s.replace(b, "*")
    s = s.replace("\t", " ")
    st = s.strip()
    if st.startswith("$") and st.endswith("$") and len(st) > 1:
        s = st.strip("$")
    return s.strip()


def is_hex(tok: str) -> bool:
    return bool(HEX4.match(tok))


def parse_record(part: int, text: str, seed_line: int) -> Record | None:
    """A listing line that starts with a line number, split into its printed fields."""
    m = LINE_NUMBER.match(text)
    if not m:
        return None
    number = int(m.group(1))
    toks = text[m.end():].split()
    kind, loc, word, flag = "none", None, None, None
    i = 0
    # a location must contain a digit (all printed locations do; labels never are 4 hex digits)
    if i < len(toks) and is_hex(toks[i]) and any(c.isdigit() for c in toks[i]):
        first = toks[i]
        i += 1
        if i < len(toks) and is_hex(toks[i]) and i + 1 < len(toks) and FLAG.match(toks[i + 1]):
            kind, loc, word, flag = "word", first, toks[i], toks[i + 1]
            i += 2
        elif i < len(toks) and is_hex(toks[i]) and i + 1 == len(toks):
            kind, loc, word = "word", first, toks[i]       # word with its flag torn off
            i += 1
        elif i < len(toks) and FLAG.match(toks[i]):
            kind, loc, flag = "value", first, toks[i]
            i += 1
        else:
            kind, loc = "loc", first
    rest = " ".join(toks[i:])
    return Record(part, number, kind, loc, word, flag, rest, seed_line)


def read_appendix_b(seed: Path | str) -> dict[int, Part]:
    """Parse the three parts of Appendix B from the seed text."""
    parts: dict[int, Part] = {}
    current: Part | None = None
    in_symtab = False
    for n, raw in enumerate(split_lines(Path(seed).read_text(encoding="utf-8")), start=1):
        m = PART_HEADER.match(raw.replace("\t", " "))
        if m:
            current = parts.setdefault(int(m.group(1)), Part(int(m.group(1))))
            in_symtab = False
            continue
        if current is None:
            continue
        text = clean(raw)
        if not text:
            continue
        current.lines.append((n, text))
        if ERRORS_LINE.match(text):
            in_symtab = True        # "0 ERRORS", then "EQUALS ERROR <name>", then the table
            continue
        if in_symtab:
            if SYMTAB_START.match(text):
                continue
            for sm in SYMBOL_ENTRY.finditer(text):
                current.symbols.append(PrintedSymbol(sm.group(1), sm.group(2), sm.group(3), n))
            continue
        rec = parse_record(current.number, text, n)
        if rec is not None:
            current.records.append(rec)
    for part in parts.values():
        mark_sequence(part.records)
    return parts


def mark_sequence(records: list[Record]) -> None:
    """Flag numbers that do not continue the numbering (longest increasing run by line).

    The 1975 numbering of a part is 1, 2, 3, ... with no gaps except the lost page. A stray page
    number or the console lines after Part 3 show up as a number smaller than (or equal to) one
    already seen, and are marked ``in_sequence = False``.
    """
    highest = 0
    for r in records:
        if r.line > highest and (r.line - highest) < 60:
            highest = r.line
        else:
            r.in_sequence = False


def hex_value(token: str | None) -> int | None:
    """The integer of a printed hex token, or None when the token is not clean hex (e.g. 'O')."""
    if token is None or not re.fullmatch(r"[0-9A-F]{4}", token):
        return None
    return int(token, 16)


# ------------------------------------------------------------------ Table 2 (parameter values)
TABLE2_HEADER = re.compile(r"^Parameter\tValue in SI units\tProgram value")
TABLE2_NAME = re.compile(r"^K[A-Z]+\d*$")
TABLE2_NUMBER = re.compile(r"^-?\d+(,\d+)?$")


@dataclass
class Table2Parameter:
    name: str
    si: str              # as printed, decimal comma
    program: str         # as printed, e.g. '0,625' or '0,5 (shift)'
    seed_line: int

    @property
    def value(self) -> float | None:
        """The program value as a number, or None when it is not a plain number."""
        p = self.program.strip()
        return float(p.replace(",", ".")) if TABLE2_NUMBER.match(p) else None


def table2(seed: Path | str) -> list[Table2Parameter]:
    """The K-parameters of Table 2 (both halves of both pages), in printed order."""
    out: list[Table2Parameter] = []
    in_table = False
    for n, raw in enumerate(split_lines(Path(seed).read_text(encoding="utf-8")), start=1):
        if TABLE2_HEADER.match(raw):
            in_table = True
            continue
        if in_table and (not raw.strip() or raw.startswith("Table 2")):
            in_table = False
            continue
        if not in_table:
            continue
        cells = [c.strip() for c in raw.split("\t")]
        for i in range(0, len(cells) - 2, 3):
            name, si, prog = cells[i:i + 3]
            if TABLE2_NAME.match(name):
                out.append(Table2Parameter(name, si, prog, n))
    return out
