"""The two-pass assembler of the 1975 Sigma 2 dialect (docs/isa.md#assembler).

A source line is a card: columns 1-72 hold the statement, columns 73-80 the sequence field
(ignored by the assembly; ASCII digits there are the line number the listing prints; anything
past column 80 is ignored). Text in columns 73-80 that continues the statement gets a located
warning (``sequence_field``).
A CSECT or ASECT is named by its label; an unlabeled CSECT by the module (the file's stem), an
unlabeled ASECT ``ASECT``. A comment line ``*#XREF path`` (path relative to the including file)
assembles that definitions file and makes its absolute symbols known, flagged X, without
emitting its words.

Pass 1 splits every line into fields, assigns locations and defines labels; ``EQU`` with forward
references is settled after it, in topological order (linear time; a cycle is a located
error). Pass 2 encodes every statement with all symbols and all ``ADRL`` words known (the
automatic indirect reference needs them). Every error is collected, located
(file, line, column), attached to its statement for the listing, and the assembly goes on.
"""
from __future__ import annotations

import os

from sigma2.errors import SourceError, UnreadableSource

from . import opcodes
from .assembly import Assembly, Statement, module_name
from .directives import PASS1, PASS2, instruction, label_here
from .expressions import Undefined
from .lexer import Line, is_decimal, split_line, symbol_key
from .passes import PassState, XrefLoader
from .symbols import ORIGIN_EQU, ORIGIN_LABEL, ORIGIN_XREF, Symbol

STATEMENT_COLUMNS = 72
CARD_COLUMNS = 80
SHOWN_CYCLE = 8
"""An EQU cycle message names at most this many of its symbols."""
XREF_LINE = "*#XREF"


# ---------------------------------------------------------------- driver
def _card(text: str) -> tuple[str, str]:
    """The statement (columns 1-72) and the sequence field (columns 73-80) of a line."""
    text = text.rstrip("\r\n")
    return text[:STATEMENT_COLUMNS].rstrip(), text[STATEMENT_COLUMNS:CARD_COLUMNS]


def sequence_field(line: Line, field_: str) -> tuple[int | None, str | None]:
    """The sequence number in columns 73-80 (``field_``) of a card, and a warning, if any.

    Columns 73-80 hold operand text, not a sequence number, when
    - a field of the statement (label, mnemonic or operand) reaches column 72 and column 73 is
      not blank: the field runs on past the card (``DATA 11,12`` with the 2 in column 73);
    - or the mnemonic takes an operand, none is in columns 1-72, and columns 73-80 hold
      something other than ASCII digits (``END`` with its entry in column 73).
    Such text is ignored (the card rule) but never silently. Otherwise blanks, a comment
    reaching column 73 or a non-decimal card number give no warning.
    """
    number = field_.strip()
    seq = int(number) if is_decimal(number) else None
    if line.comment_only or not number:
        return seq, None
    name, last = next((name, f) for name, f in (("operand", line.operand),
                                                ("mnemonic", line.mnemonic),
                                                ("label", line.label)) if f.text)
    shown = field_.rstrip()
    if last.column + len(last.text) - 1 == STATEMENT_COLUMNS and field_[0] not in " \t":
        return None, f"the {name} runs on past column 72: {shown!r} in columns 73-80 is ignored"
    if seq is None and name != "operand" and line.mnemonic.text \
            and opcodes.takes_operand(line.op):
        return None, f"{line.op} has no operand in columns 1-72; {shown!r} " \
                     f"in columns 73-80 is ignored"
    return seq, None


def _include_xref(p: PassState, stmt: Statement) -> None:
    """``*#XREF path``: import the absolute symbols of a definitions file (flag X)."""
    column = len(XREF_LINE) + 1
    path = stmt.text[len(XREF_LINE):].strip()
    if not path:
        p.error(column, "*#XREF needs a file name")
    if p.load_xrefs is None:
        p.error(column, "*#XREF is not read here: assemble with sigma2.asm.assemble_lines or "
                        "assemble_file")
    path = os.path.join(os.path.dirname(p.file), path)
    p.inputs.append(path)
    chain = p.including | {os.path.abspath(p.file)}
    if os.path.abspath(path) in chain:
        p.error(column, f"{path} includes itself")
    loaded: list[Assembly] = []
    symbols, errors = p.load_xrefs([path], chain, loaded)
    for err in errors:
        if isinstance(err, UnreadableSource):           # the file itself could not be read
            err = SourceError(p.file, stmt.number, column, f"X-REF file {path}: {err.message}")
        p.errors.append(err)
    for assembly in loaded:
        p.inputs += assembly.inputs
        p.warnings += assembly.warnings
    for name, symbol in symbols.items():
        old = p.symbols.get(name) or p.xref.get(name)
        if old is not None and old.value != symbol.value:
            p.report(stmt, SourceError(p.file, stmt.number, column, f"{name} from {path} is "
                                       f"already defined at {old.file}:{old.line}"))
        elif old is None:
            p.xref[name] = symbol


def _pass1(p: PassState, lines: list[str]) -> None:
    ended = False
    for number, raw in enumerate(lines, 1):
        text, columns73 = _card(raw)
        line = split_line(text, opcodes.takes_operand)
        seq, warning = sequence_field(line, columns73)
        stmt = p.stmt = Statement(number, text, seq, line)
        p.statements.append(stmt)
        if warning:
            stmt.warnings.append(SourceError(p.file, number, STATEMENT_COLUMNS + 1, warning))
            p.warnings.append(stmt.warnings[-1])
        if line.comment_only:
            if text.startswith(XREF_LINE):
                try:
                    _include_xref(p, stmt)
                except SourceError as err:
                    p.report(stmt, err)
            continue
        if p.section is not None:
            stmt.at = p.section.value(p.section.loc)
        try:
            mnemonic = line.op
            if not mnemonic:
                p.error(line.label.column, "mnemonic expected after the label")
            if mnemonic in PASS1:
                PASS1[mnemonic](p, stmt)
            elif mnemonic in opcodes.INSTRUCTIONS:
                label_here(p, stmt)
                p.advance(1, line.mnemonic.column)
            else:
                p.error(line.mnemonic.column, f"unknown mnemonic {line.mnemonic.text}")
        except SourceError as err:
            p.report(stmt, err)
        if mnemonic == "END":
            ended = True
            _after_end(p, lines, number)
            break
    if not ended:
        p.errors.append(SourceError(p.file, len(lines) or 1, 1, "END missing"))


def _after_end(p: PassState, lines: list[str], end: int) -> None:
    """Lines after END are ignored (the dialect's rule), but a statement there gets a warning:
    it is not assembled."""
    for number, raw in enumerate(lines[end:], end + 1):
        line = split_line(_card(raw)[0], opcodes.takes_operand)
        if not line.comment_only:
            column = (line.label if line.label.text else line.mnemonic).column
            p.warnings.append(SourceError(p.file, number, column, f"statements after END (line "
                                          f"{end}) are ignored, from this one on"))
            return


def _settle_equs(p: PassState) -> None:
    """Define the EQUs pass 1 could not, each once, in topological order of their forward
    references (linear in their number); an EQU on a cycle is a located error naming it.
    An EQU whose value needs a symbol nobody defines stays undefined: pass 2 reports it."""
    pending = p.pending_equ
    definers: dict[str, list[int]] = {}           # label -> the pending EQUs defining it
    for i, (stmt, _) in enumerate(pending):
        definers.setdefault(symbol_key(stmt.line.label.text), []).append(i)
    users: dict[str, list[int]] = {}              # label -> the pending EQUs waiting for it
    needs: list[set[str]] = []
    for i, (_, names) in enumerate(pending):
        needs.append({n for n in names if n in definers and p.find(n) is None})
        for name in needs[i]:
            users.setdefault(name, []).append(i)
    blocked = [len(n) for n in needs]
    ready = [i for i, count in enumerate(blocked) if count == 0]
    while ready:
        stmt = p.stmt = pending[ready.pop()][0]
        try:
            p.define(stmt.line.label, p.expression(stmt.line.operand), ORIGIN_EQU)
        except Undefined:
            pass
        except SourceError as err:
            p.report(stmt, err)
        for j in users.pop(symbol_key(stmt.line.label.text), ()):
            blocked[j] -= 1
            if blocked[j] == 0:
                ready.append(j)
    _report_cycles(p, [i for i, count in enumerate(blocked) if count], needs, users, definers)


def _report_cycles(p: PassState, stuck: list[int], needs: list[set[str]], users, definers) -> None:
    """Each EQU on a cycle of forward references gets an error naming the cycle. Every stuck
    EQU waits for a label whose definers are stuck too, so each walk ends on a cycle."""
    pending, state = p.pending_equ, {}            # index -> "walking" / "done"
    for start in stuck:
        path, i = [], start
        while i not in state:
            state[i] = "walking"
            path.append(i)
            i = definers[min(name for name in needs[i] if name in users)][0]
        if state[i] == "walking":
            cycle = path[path.index(i):]
            first = min(range(len(cycle)), key=lambda k: pending[cycle[k]][0].number)
            cycle = cycle[first:] + cycle[:first]
            names = [symbol_key(pending[m][0].line.label.text) for m in cycle]
            if len(names) > SHOWN_CYCLE:
                names[SHOWN_CYCLE - 1:] = [f"... ({len(cycle)} EQUs)"]
            message = f"EQU cycle: {' -> '.join(names + names[:1])}"
            for member in cycle:
                stmt = pending[member][0]
                p.report(stmt, SourceError(p.file, stmt.number, stmt.line.operand.column,
                                           message))
        for member in path:
            state[member] = "done"


def _collect_adrls(p: PassState) -> None:
    for stmt in p.statements:
        if stmt.line.op == "ADRL" and stmt.section and not stmt.errors:
            p.stmt = stmt
            try:
                value = p.expression(stmt.line.operand)
                p.adrls.setdefault(value, []).append(stmt.section.value(stmt.loc))
            except (SourceError, Undefined):
                pass      # reported in pass 2


def _pass2(p: PassState) -> None:
    p.final, p.base = True, None
    occupied: dict[tuple[str, int], int] = {}
    for stmt in p.statements:
        if stmt.line.comment_only or stmt.errors:
            continue
        p.stmt = stmt
        mnemonic = stmt.line.op
        try:
            if mnemonic in PASS2:
                PASS2[mnemonic](p, stmt)
            elif mnemonic in opcodes.INSTRUCTIONS:
                instruction(p, stmt, opcodes.INSTRUCTIONS[mnemonic])
            for w in stmt.words:
                first = occupied.setdefault((w.section, w.loc), stmt.number)
                if first != stmt.number:
                    p.error(stmt.line.mnemonic.column, f"location X'{w.loc:04X}' of section "
                                                       f"{w.section} already holds line {first}")
        except SourceError as err:
            stmt.words.clear()
            p.report(stmt, err)


def run_passes(lines: list[str], file: str, name: str | None = None,
               xref: dict[str, Symbol] | None = None,
               including: frozenset[str] = frozenset(),
               load_xrefs: XrefLoader | None = None) -> Assembly:
    """The two passes over source lines; errors are collected in ``Assembly.errors`` (never
    raised; ``sigma2.asm.assemble_lines`` is this with its arguments checked).

    ``xref`` holds symbols of definitions files given by the caller; ``including`` the files
    whose ``*#XREF`` lines led to this one (to refuse a cycle); ``load_xrefs`` reads the files
    of ``*#XREF`` lines (without it such a line is an error).
    """
    p = PassState(file, name or module_name(file), dict(xref or {}), load_xrefs)
    p.including = including
    _pass1(p, lines)
    _settle_equs(p)
    _collect_adrls(p)
    _pass2(p)
    defs = [p.symbols[n] for n in dict.fromkeys(p.defs) if n in p.symbols
            and p.symbols[n].origin in (ORIGIN_LABEL, ORIGIN_EQU)
            and not p.symbols[n].value.external]
    errors = sorted(p.errors, key=lambda e: (e.line, e.column))
    return Assembly(p.name, file, p.statements, p.sections, p.symbols, defs, p.entry, errors,
                    p.warnings, list(dict.fromkeys(p.inputs)))


def xref_symbols(assembly: Assembly) -> tuple[dict[str, Symbol], list[SourceError]]:
    """The definitions an X-REF file gives the programs assembled with it (absolute only)."""
    symbols, errors = {}, []
    for symbol in assembly.symbols.values():
        if symbol.origin not in (ORIGIN_LABEL, ORIGIN_EQU):
            continue
        if not symbol.value.absolute:
            errors.append(SourceError(symbol.file, symbol.line, symbol.column,
                                      f"X-REF symbol {symbol.name} is not absolute (use ASECT)"))
            continue
        symbols[symbol.name] = Symbol(symbol.name, symbol.value, ORIGIN_XREF, symbol.file,
                                      symbol.line, symbol.column)
    return symbols, errors
