"""The assembled transcriptions held against Appendix B as printed (``appendix_b.py``).

``check_all(root)`` assembles the three sources of a checkout of the repository (``root``) and
compares every printed line-record and symbol-table entry with them; every difference must be
explained by a row of ``asm/ERRATA.md`` (same part, line, field, printed and assembled text).
It returns the tally per field, the rows that explain nothing and the structural problems.
``draft_rows(root)`` prints draft ERRATA rows, with a first reason, for what is unexplained.
"""
from __future__ import annotations

import difflib
from dataclasses import dataclass, field
from pathlib import Path

from kss747.transcription.appendix_b import SEED, Part, read_appendix_b
from sigma2 import isa
from sigma2.asm import assemble_file
from sigma2.asm.symbols import ebcdic_key
from sigma2.text import split_lines

# ------------------------------------------------------------------ comparison with the assembly
PART_SOURCES = {1: "asm/MAINMN1.asm", 2: "asm/MAINMN2.asm", 3: "asm/MOTXREF.asm"}
"""The transcription of each part, in a checkout of the repository."""
ERRATA = "asm/ERRATA.md"
XREF_FILES = ("asm/MOTXREF.asm", "asm/reconstructed/EXTXREF.asm",
              "asm/reconstructed/FLTXREF.asm")
CHECKED_FIELDS = ("word", "loc", "value", "flag", "symbol", "line")
"""ERRATA fields the comparison checks strictly; any other field (``text``, ``reconstructed``,
``table2``) documents a correction of the source text that no printed number can show."""


@dataclass(frozen=True)
class Diff:
    """One printed item: what the OCR shows against what we assemble."""

    part: int
    line: str        # the 1975 line number, or 'symtab' for a symbol-table entry
    loc: str         # printed location ('' if none); for 'symtab' the assembled symbol name
    field: str       # word | loc | value | flag | symbol
    printed: str
    assembled: str

    @property
    def key(self) -> tuple:
        return (self.part, self.line, self.field, self.printed, self.assembled)


@dataclass
class ErrataRow:
    """One row of ``asm/ERRATA.md``."""

    part: int
    line: str
    loc: str
    field: str
    printed: str
    assembled: str
    reason: str
    md_line: int

    @property
    def key(self) -> tuple:
        return (self.part, self.line, self.field, self.printed, self.assembled)


def _cell(text: str) -> str:
    return text.strip().strip("`").strip()


def load_errata(path: Path | str) -> list[ErrataRow]:
    """The rows of every table in ERRATA.md whose first cell is a part number."""
    rows = []
    for n, line in enumerate(split_lines(Path(path).read_text(encoding="utf-8")), start=1):
        if not line.startswith("|"):
            continue
        cells = [c for c in line.strip().strip("|").split("|")]
        if len(cells) < 7 or not _cell(cells[0]).isdigit():
            continue
        part, lno, loc, fld, printed, assembled = (_cell(c) for c in cells[:6])
        reason = "|".join(cells[6:]).strip()
        rows.append(ErrataRow(int(part), lno, loc, fld, printed, assembled, reason, n))
    return rows


def hex4(v: int | None) -> str:
    return "" if v is None else f"{v & isa.WORD_MASK:04X}"


def _canon(name: str) -> str:
    return name.upper().replace("0", "O")


@dataclass
class Comparison:
    """Every printed item of one part held against the assembly, before ERRATA is consulted."""

    part: int
    items: dict[str, list[Diff]] = field(default_factory=dict)   # field -> all items (equal too)
    problems: list[str] = field(default_factory=list)            # structural mismatches

    def add(self, d: Diff) -> None:
        self.items.setdefault(d.field, []).append(d)

    def diffs(self) -> list[Diff]:
        return [d for ds in self.items.values() for d in ds if d.printed != d.assembled]


def _statement_fields(st) -> tuple[str, str, str]:
    """(location, first word, flag) of an assembled statement as the listing prints them."""
    loc = hex4(st.loc) if st.words else ""
    word = hex4(st.words[0].word) if st.words else ""
    flag = st.words[0].value.flag if st.words else ""
    return loc, word, flag


def compare_part(part: Part, assembly, rows: list[ErrataRow]) -> Comparison:
    """Hold every printed line-record and symbol-table entry of ``part`` against ``assembly``."""
    cmp = Comparison(part.number)
    by_seq = {}
    for st in assembly.statements:
        if st.seq is not None:
            if st.seq in by_seq:
                cmp.problems.append(f"line number {st.seq} used twice in the source")
            by_seq[st.seq] = st
    renumbered = {r.printed: r.assembled for r in rows
                  if r.part == part.number and r.field == "line"}
    reconstructed: set[int] = set()
    for r in rows:
        if r.part == part.number and r.field == "reconstructed":
            lo, _, hi = r.line.partition("-")
            reconstructed.update(range(int(lo), int(hi or lo) + 1))
    seen: set[int] = set()
    for rec in part.records:
        seq = rec.line
        if not rec.in_sequence:
            if rec.kind == "none":
                continue                     # a stray number with no fields: nothing printed
            if str(rec.line) not in renumbered:
                cmp.problems.append(f"printed line {rec.line} (seed line {rec.seed_line}) is out "
                                    "of sequence and no ERRATA 'line' row places it")
                continue
            seq = int(renumbered[str(rec.line)])
            cmp.add(Diff(part.number, str(seq), rec.loc or "", "line", str(rec.line), str(seq)))
        st = by_seq.get(seq)
        if st is None:
            cmp.problems.append(f"printed line {seq} has no statement in the source")
            continue
        seen.add(seq)
        line = str(seq)
        loc, word, flag = _statement_fields(st)
        if rec.kind == "word":
            cmp.add(Diff(part.number, line, rec.loc, "loc", rec.loc, loc))
            cmp.add(Diff(part.number, line, rec.loc, "word", rec.word, word))
            cmp.add(Diff(part.number, line, rec.loc, "flag", rec.flag or "", flag))
        elif rec.kind == "loc":
            cmp.add(Diff(part.number, line, rec.loc, "loc", rec.loc, hex4(st.loc)))
            if st.words:
                cmp.problems.append(f"line {seq}: printed without a word, assembles {word}")
        elif rec.kind == "value":
            shown = st.shown
            cmp.add(Diff(part.number, line, "", "value", rec.loc,
                         hex4(shown.offset) if shown is not None else ""))
            cmp.add(Diff(part.number, line, "", "flag", rec.flag or "",
                         shown.flag if shown is not None else ""))
        elif st.words:
            cmp.problems.append(f"line {seq}: printed without a word, assembles {word}")
    for seq, st in by_seq.items():
        if seq in seen:
            continue
        if st.words and seq not in reconstructed and str(seq) not in renumbered.values():
            cmp.problems.append(f"line {seq} assembles words but is not printed in the OCR and no "
                                "ERRATA 'reconstructed' row covers it")
        elif not st.words and seq not in reconstructed:
            cmp.problems.append(f"line {seq} is not printed in the OCR")
    # symbol table: printed order is EBCDIC order; align by (O/0-blind) names
    if part.symbols:
        table = sorted(assembly.symbol_table().items(), key=lambda kv: ebcdic_key(kv[0]))
        sm = difflib.SequenceMatcher(a=[_canon(s.name) for s in part.symbols],
                                     b=[_canon(k) for k, _ in table], autojunk=False)
        for op, i1, i2, j1, j2 in sm.get_opcodes():
            if op != "equal" and (i2 - i1) != (j2 - j1):
                for s in part.symbols[i1:i2]:
                    cmp.add(Diff(part.number, "symtab", s.name, "symbol",
                                 f"{s.name} {s.value} {s.flag}", ""))
                for k, (v, fl) in table[j1:j2]:
                    cmp.add(Diff(part.number, "symtab", k, "symbol", "", f"{k} {hex4(v)} {fl}"))
                continue
            for i, j in zip(range(i1, i2), range(j1, j2)):
                s, (k, (v, fl)) = part.symbols[i], table[j]
                cmp.add(Diff(part.number, "symtab", k, "symbol",
                             f"{s.name} {s.value} {s.flag}", f"{k} {hex4(v)} {fl}"))
    return cmp


@dataclass
class Tally:
    matched: int = 0
    corrected: int = 0
    unexplained: list[Diff] = field(default_factory=list)

    def __str__(self) -> str:
        return (f"{self.matched} matched as printed / {self.corrected} corrected with a row / "
                f"{len(self.unexplained)} unexplained")


def explain(comparisons: list[Comparison], rows: list[ErrataRow]):
    """Tally per field; differences need a row with the same part, line, field, printed and
    assembled cells. Returns (tallies by field, unused rows)."""
    index = {r.key: r for r in rows if r.field in CHECKED_FIELDS}
    used: set[tuple] = set()
    tallies: dict[str, Tally] = {}
    for cmp in comparisons:
        for fld, items in cmp.items.items():
            t = tallies.setdefault(fld, Tally())
            for d in items:
                if d.printed == d.assembled:
                    t.matched += 1
                elif d.key in index:
                    t.corrected += 1
                    used.add(d.key)
                else:
                    t.unexplained.append(d)
    unused = [r for r in rows if r.field in CHECKED_FIELDS and r.key not in used]
    return tallies, unused


def check_all(root: Path | str, seed: Path | str | None = None,
              errata: Path | str | None = None):
    """Assemble the three sources of the checkout ``root`` and compare them with the OCR
    (``root/SEED`` unless ``seed`` is given; ERRATA ``root/ERRATA`` unless ``errata``):
    (tallies, unused rows, problems, comparisons)."""
    root = Path(root)
    parts = read_appendix_b(root / SEED if seed is None else seed)
    rows = load_errata(root / ERRATA if errata is None else errata)
    comparisons, problems = [], []
    for num, src in PART_SOURCES.items():
        asm = assemble_file(str(root / src))
        problems += [f"{src}: {e}" for e in asm.errors]
        cmp = compare_part(parts[num], asm, rows)
        problems += [f"part {num}: {p}" for p in cmp.problems]
        comparisons.append(cmp)
    tallies, unused = explain(comparisons, rows)
    return tallies, unused, problems, comparisons


# ------------------------------------------------------------------ draft rows for ERRATA.md
def glyphs(printed: str, assembled: str) -> str:
    """'B printed as 8; D printed as 0' for two equally long strings."""
    if len(printed) != len(assembled):
        return f"printed {printed!r}"
    pairs = []
    for a, p in zip(assembled, printed):
        if a != p and f"{a} printed as {p}" not in pairs:
            pairs.append(f"{a} printed as {p}")
    return "; ".join(pairs)


def _where(assemblies: dict, value: int, section: str | None) -> str:
    """'LABEL (Part n line m)' for a location in a section, or the X symbol with that value."""
    for num, asm in assemblies.items():
        for st in asm.statements:
            if st.words and st.loc == value and st.words[0].section == section and st.seq:
                lab = st.line.label.text or f"{st.line.mnemonic.text} {st.line.operand.text}"
                return f"{lab.strip()} (Part {num} line {st.seq})"
    return f"{value:04X}"


def _xref_definition(root: Path, name: str) -> str:
    for f in XREF_FILES:
        for st in assemble_file(str(root / f)).statements:
            if st.line.label.text.strip()[:8] == name:
                where = f"Part 3 line {st.seq}" if st.seq else f"{f}"
                val = hex4(st.loc) if st.words else (hex4(st.shown.offset) if st.shown else "")
                return f"{name} = {val}, {where}"
    return "an X-REF symbol"


def _hexdisp(v: int) -> str:
    return f"{'-' if v < 0 else '+'}{abs(v):X}"


def draft_reason(root: Path, d: Diff, assemblies: dict, comparisons: list[Comparison]) -> str:
    """A first reason a reader can check; the maintainer edits it before committing."""
    asm = assemblies[d.part]
    g = glyphs(d.printed, d.assembled)
    if d.field == "symbol":
        name, val, fl = d.assembled.split()
        pname, pval, pfl = (d.printed.split() + ["", "", ""])[:3]
        bits = []
        if pname != name:
            bits.append(f"name: {glyphs(pname, name) or pname}")
        if pval != val:
            bits.append(f"value: {glyphs(pval, val)}")
        src = ""
        for st in asm.statements:
            if st.line.label.text.strip()[:8] == name and st.seq:
                src = f"defined at line {st.seq}" + (f", location {hex4(st.loc)}"
                                                     if st.words else "")
                break
        if not src and fl == "X":
            src = _xref_definition(root, name)
        return "; ".join(bits) + (f" ({src})" if src else "")
    st = next((s for s in asm.statements if str(s.seq) == d.line), None)
    text = (f"`{st.line.mnemonic.text} {st.line.operand.text}`".replace(" `", "`")
            if st is not None else "")
    if d.field == "loc":
        prev = None
        for s in asm.statements:
            if s is st:
                break
            if s.words:
                prev = s
        base = (f"follows line {prev.seq} at {hex4(prev.loc)}" if prev is not None and prev.seq
                else "first word")
        return f"{g}; {base}"
    if d.field == "value":
        return f"{g}; {text} = {d.assembled}"
    if d.field == "word" and st is not None:
        w = int(d.assembled, 16)
        dec = isa.decode(w)
        # the same instruction printed correctly elsewhere
        for cmp in comparisons:
            for other in cmp.items.get("word", []):
                if other.printed == other.assembled == d.assembled:
                    o_asm = assemblies[cmp.part]
                    o_st = next((s for s in o_asm.statements if str(s.seq) == other.line), None)
                    if (o_st is not None and o_st.line.mnemonic.text == st.line.mnemonic.text
                            and o_st.line.operand.text == st.line.operand.text):
                        return (f"{g}; {text} encodes {d.assembled}, as printed at Part "
                                f"{cmp.part} line {other.line}")
        mn = st.line.mnemonic.text
        if mn == "DEC":
            return f"{g}; {text} = {d.assembled} (DEC rounding, docs/isa.md#dec)"
        target = isa.relative_target(dec, st.loc)
        if dec.kind in (isa.KIND_MEMORY, isa.KIND_JUMP) and dec.r:
            sec = st.words[0].section
            how = "indirect through" if dec.i else "at"
            return (f"{g}; {text} at {hex4(st.loc)} is P-relative {how} "
                    f"{_where(assemblies, target, sec)} = {target:04X}: displacement "
                    f"{_hexdisp(dec.disp)}")
        if dec.kind in (isa.KIND_MEMORY, isa.KIND_JUMP) and dec.s:
            opnd = st.line.operand.text.split(",")[0].split("+")[0]
            return f"{g}; {text} is B-relative (D = {dec.d:02X}): {_xref_definition(root, opnd)}"
        if dec.kind in (isa.KIND_MEMORY, isa.KIND_JUMP):
            return f"{g}; {text} addresses page zero {dec.d:02X}"
        if dec.kind == isa.KIND_BRANCH:
            return f"{g}; {text} branches to {target:04X}"
        return f"{g}; {text} encodes {d.assembled} (docs/isa.md#classes)"
    return g


def draft_rows(root: Path | str, seed: Path | str | None = None,
               errata: Path | str | None = None) -> list[str]:
    """Draft ERRATA.md rows for the unexplained differences of ``check_all``."""
    root = Path(root)
    tallies, _, _, comparisons = check_all(root, seed, errata)
    assemblies = {n: assemble_file(str(root / s)) for n, s in PART_SOURCES.items()}
    out = []
    for t in tallies.values():
        for d in t.unexplained:
            out.append(f"| {d.part} | {d.line} | {d.loc} | {d.field} | `{d.printed}` | "
                       f"`{d.assembled}` | {draft_reason(root, d, assemblies, comparisons)} |")
    return out
