"""The two-pass assembler of the 1975 Sigma 2 dialect (ISA.md 9).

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

import dataclasses
import functools
import os
from dataclasses import dataclass, field
from typing import Callable

from sigma2 import isa
from sigma2.errors import SourceError, UnreadableSource

from . import opcodes
from .dec import DecError, dec_word
from .encode import ENCODERS, Context
from .expressions import Undefined, Value, evaluate
from .lexer import Field, Line, is_decimal, split_commas, split_line, symbol_key, tokenize
from .symbols import (ORIGIN_EQU, ORIGIN_EXTERNAL, ORIGIN_LABEL, ORIGIN_XREF, Symbol,
                      symbol_problem)

STATEMENT_COLUMNS = 72
CARD_COLUMNS = 80
SHOWN_CYCLE = 8
"""An EQU cycle message names at most this many of its symbols."""
XREF_LINE = "*#XREF"
CSECT, ASECT = "csect", "asect"


@dataclass
class Section:
    name: str
    kind: str              # CSECT (relocatable) or ASECT (absolute)
    line: int              # where it was opened
    loc: int = 0
    size: int = 0          # one past the highest location used (words and RES)

    def value(self, offset: int) -> Value:
        return Value(offset, self.name if self.kind == CSECT else None)


@dataclass
class Word:
    """One assembled word: where it goes and how the loader completes it."""

    section: str
    loc: int
    value: Value           # offset = the word as assembled; section / external = relocation
    line: int

    @property
    def word(self) -> int:
        return self.value.offset & isa.WORD_MASK


@dataclass
class Statement:
    number: int            # line number in the file
    text: str              # columns 1-72
    seq: int | None        # the card sequence number of columns 73-80, if decimal
    line: Line
    section: Section | None = None
    loc: int | None = None
    at: Value | None = None        # the value of $ on this line (None: before any section)
    words: list[Word] = field(default_factory=list)
    shown: Value | None = None     # EQU / END value printed in the word column
    errors: list[SourceError] = field(default_factory=list)
    warnings: list[SourceError] = field(default_factory=list)

    @property
    def flag(self) -> str:
        """The flag printed after the object word (A R E), or '' when nothing is printed."""
        if self.words:
            return self.words[0].value.flag
        return self.shown.flag if self.shown is not None else ""


@dataclass
class Assembly:
    """The result of assembling one source file (a module)."""

    name: str
    file: str
    statements: list[Statement]
    sections: dict[str, Section]
    symbols: dict[str, Symbol]
    defs: list[Symbol]
    entry: Value | None
    errors: list[SourceError]
    warnings: list[SourceError] = field(default_factory=list)
    inputs: list[str] = field(default_factory=list)
    """Every file this assembly read or named: its own and each ``*#XREF`` file (recursively)."""

    @property
    def words(self) -> list[Word]:
        return [w for s in self.statements for w in s.words]

    @functools.cached_property
    def _last_use(self) -> dict[str, int]:
        """Each external's last word (once for the whole table, not a scan per symbol)."""
        return {w.value.external: w.loc for w in self.words if w.value.external}

    def printed_value(self, symbol: Symbol) -> int:
        """The value a symbol table prints: an external shows its last ADRL word's location."""
        if symbol.origin == ORIGIN_EXTERNAL:
            return self._last_use.get(symbol.name, 0)
        return symbol.value.offset & isa.WORD_MASK

    def symbol_table(self) -> dict[str, tuple[int, str]]:
        """{name: (value, flag)} as the listing's symbol table prints them."""
        return {name: (self.printed_value(s), s.flag) for name, s in self.symbols.items()}


def module_name(path: str) -> str:
    """The default module / section name: the file's stem, upper case, 8 characters."""
    return symbol_key(os.path.splitext(os.path.basename(path))[0].upper()) or "MODULE"


XrefLoader = Callable[[list[str], frozenset[str], list["Assembly"]],
                      tuple[dict[str, Symbol], list[SourceError]]]
"""Reads X-REF files (paths, the files including them, a list to append each assembly made to)
into (symbols, errors): ``xref.load_xrefs``, passed in so that the assembler does not import the
module that imports it."""


class _Pass:
    """State shared by the two passes over one module."""

    def __init__(self, file: str, name: str, xref: dict[str, Symbol],
                 load_xrefs: XrefLoader | None):
        self.file, self.name = file, name
        self.load_xrefs = load_xrefs
        self.symbols: dict[str, Symbol] = {}
        self.xref = xref
        self.sections: dict[str, Section] = {}
        self.section: Section | None = None
        self.statements: list[Statement] = []
        self.errors: list[SourceError] = []
        self.warnings: list[SourceError] = []
        self.inputs: list[str] = [file]
        self.pending_equ: list[tuple[Statement, list[str]]] = []   # and the names it uses
        self.adrls: dict[Value, list[Value]] = {}     # ADRL value -> its words' locations
        self.defs: list[str] = []
        self.entry: Value | None = None
        self.stmt: Statement | None = None
        self.including: frozenset[str] = frozenset()   # files whose *#XREF led here
        self.base: Value | None = None
        self.final = False        # pass 2: undefined symbols are errors

    # ---------------------------------------------------------------- errors and symbols
    def error(self, column: int, message: str):
        raise SourceError(self.file, self.stmt.number, column, message)

    def report(self, stmt: Statement, err: SourceError) -> None:
        stmt.errors.append(err)
        self.errors.append(err)

    def find(self, name: str) -> Symbol | None:
        symbol = self.symbols.get(name)
        if symbol is None and name in self.xref:
            symbol = self.symbols[name] = dataclasses.replace(self.xref[name])
        return symbol

    def lookup(self, name: str, column: int) -> Value:
        symbol = self.find(name)
        if symbol is None:
            if self.final:
                self.error(column, f"undefined symbol {name}")
            raise Undefined(name, column)
        return symbol.value

    def try_lookup(self, name: str) -> Value | None:
        """The value of ``name`` if it is defined, else None (nothing is reported)."""
        symbol = self.find(symbol_key(name))
        return symbol.value if symbol else None

    def define(self, field_: Field, value: Value, origin: str) -> None:
        problem = symbol_problem(field_.text)
        if problem:
            self.error(field_.column, problem)
        name = symbol_key(field_.text)
        old = self.symbols.get(name) or self.xref.get(name)
        if old is not None:
            where = f"line {old.line}" if old.file == self.file else f"{old.file}:{old.line}"
            self.error(field_.column, f"duplicate definition of {name} (first defined at "
                                      f"{where})")
        self.symbols[name] = Symbol(name, value, origin, self.file, self.stmt.number,
                                    field_.column)

    def expression(self, field_: Field) -> Value:
        return evaluate(tokenize(field_, self.error), field_.column + len(field_.text),
                        self.here(), self.lookup, self.error)

    def known_now(self, field_: Field) -> Value:
        """An expression that pass 1 needs (ORG, RES): forward references are errors."""
        try:
            return self.expression(field_)
        except Undefined as u:
            self.error(u.column, f"{u.name} must be defined before this line")

    # ---------------------------------------------------------------- location counter
    def current(self) -> Section:
        if self.section is None:
            self.section = self.sections[self.name] = Section(self.name, CSECT, self.stmt.number)
        return self.section

    def here(self) -> Value:
        """The value of ``$``: once pass 1 has seen this line, the one it saw there."""
        if self.stmt.at is not None:
            return self.stmt.at
        if self.final:
            return (self.sections.get(self.name) or self.current()).value(0)
        section = self.current()
        return section.value(section.loc)

    def advance(self, count: int, column: int) -> None:
        section = self.current()
        stmt = self.stmt
        stmt.section, stmt.loc = section, section.loc
        stmt.at = section.value(section.loc)
        end = section.loc + count
        if end > isa.MEMORY_WORDS:
            self.error(column, f"location counter passes X'FFFF' in section {section.name}")
        section.loc = end
        section.size = max(section.size, end)

    def operand(self) -> Field:
        line = self.stmt.line
        if not line.operand.text:
            self.error(line.mnemonic.column + len(line.mnemonic.text),
                       f"{line.op} needs an operand")
        return line.operand


def _symbol_list(p: _Pass, field_: Field) -> list[tuple[str, int]]:
    names = []
    for tokens, column in split_commas(tokenize(field_, p.error), field_):
        if len(tokens) != 1 or tokens[0].kind != "name":
            p.error(column, "symbol expected")
        problem = symbol_problem(tokens[0].text)
        if problem:
            p.error(column, problem)
        names.append((symbol_key(tokens[0].text), column))
    return names


def _items(field_: Field) -> list[Field]:
    """Comma-separated items of a DATA / DEC operand field."""
    items, column = [], field_.column
    for text in field_.text.split(","):
        items.append(Field(text, column))
        column += len(text) + 1
    return items


# ---------------------------------------------------------------- pass 1 handlers
def _p1_section(kind: str):
    def handler(p: _Pass, stmt: Statement) -> None:
        label = stmt.line.label
        name = symbol_key(label.text) if label.text else p.name if kind == CSECT else "ASECT"
        section = p.sections.get(name)
        if section is None:
            section = p.sections[name] = Section(name, kind, stmt.number)
        elif section.kind != kind:
            p.error(stmt.line.mnemonic.column, f"section {name} was opened as "
                                               f"{section.kind.upper()} at line {section.line}")
        p.section = section
        if label.text:
            p.define(label, section.value(section.loc), ORIGIN_LABEL)
    return handler


def _p1_org(p: _Pass, stmt: Statement) -> None:
    field_ = p.operand()
    value = p.known_now(field_)
    section = p.current()
    if value.external or value.section not in (None, section.name) \
            or (value.section and section.kind == ASECT):
        p.error(field_.column, f"ORG value must be absolute or in section {section.name}")
    if not 0 <= value.offset < isa.MEMORY_WORDS:
        p.error(field_.column, f"ORG X'{value.offset & 0xFFFFF:X}' is outside 0..X'FFFF'")
    section.loc = value.offset
    if stmt.line.label.text:
        p.define(stmt.line.label, section.value(section.loc), ORIGIN_LABEL)


def _p1_res(p: _Pass, stmt: Statement) -> None:
    field_ = p.operand()
    value = p.known_now(field_)
    if not value.absolute or value.offset < 0:
        p.error(field_.column, "RES needs an absolute count ≥ 0")
    _label_here(p, stmt)
    p.advance(value.offset, field_.column)


def _p1_equ(p: _Pass, stmt: Statement) -> None:
    label = stmt.line.label
    if not label.text:
        p.error(stmt.line.mnemonic.column, "EQU needs a label")
    field_ = p.operand()
    stmt.at = p.here()            # what $ means on this line when the EQU is settled later
    try:
        p.define(label, p.expression(field_), ORIGIN_EQU)
    except Undefined:
        problem = symbol_problem(label.text)
        if problem:
            p.error(label.column, problem)
        names = [symbol_key(t.text) for t in tokenize(field_, p.error) if t.kind == "name"]
        p.pending_equ.append((stmt, names))


def _p1_words(count_items: bool):
    def handler(p: _Pass, stmt: Statement) -> None:
        field_ = p.operand()
        _label_here(p, stmt)
        p.advance(len(_items(field_)) if count_items else 1, stmt.line.mnemonic.column)
    return handler


def _p1_extern(strength: str):
    def handler(p: _Pass, stmt: Statement) -> None:
        for name, column in _symbol_list(p, p.operand()):
            old = p.symbols.get(name)
            if old is not None and old.origin == ORIGIN_EXTERNAL:
                continue
            p.define(Field(name, column), Value(0, None, name), ORIGIN_EXTERNAL)
            p.symbols[name].strength = strength
    return handler


def _p1_def(p: _Pass, stmt: Statement) -> None:
    p.defs += [name for name, _ in _symbol_list(p, p.operand())]


def _label_here(p: _Pass, stmt: Statement) -> None:
    if stmt.line.label.text:
        p.define(stmt.line.label, p.here(), ORIGIN_LABEL)


PASS1 = {
    "CSECT": _p1_section(CSECT), "ASECT": _p1_section(ASECT), "ORG": _p1_org, "RES": _p1_res,
    "EQU": _p1_equ, "DATA": _p1_words(True), "DEC": _p1_words(True), "ADRL": _p1_words(False),
    "REF": _p1_extern("REF"), "SREF": _p1_extern("SREF"), "DEF": _p1_def,
    "BASE": _label_here, "PAGE": _label_here, "END": _label_here,
}


# ---------------------------------------------------------------- pass 2 handlers
def _emit(p: _Pass, stmt: Statement, values: list[Value]) -> None:
    for i, value in enumerate(values):
        if value.absolute and not -0x8000 <= value.offset <= isa.WORD_MASK:
            p.error(stmt.line.operand.column, f"value {value.offset} does not fit in a word")
        stmt.words.append(Word(stmt.section.name, stmt.loc + i, value, stmt.number))


def _p2_data(p: _Pass, stmt: Statement) -> None:
    _emit(p, stmt, [p.expression(item) for item in _items(stmt.line.operand)])


def _p2_dec(p: _Pass, stmt: Statement) -> None:
    values = []
    for item in _items(stmt.line.operand):
        try:
            values.append(Value(dec_word(item.text)))
        except DecError as e:
            p.error(item.column, str(e))
    _emit(p, stmt, values)


def _p2_adrl(p: _Pass, stmt: Statement) -> None:
    _emit(p, stmt, [p.expression(p.operand())])


def _p2_equ(p: _Pass, stmt: Statement) -> None:
    symbol = p.symbols.get(symbol_key(stmt.line.label.text))
    stmt.shown = symbol.value if symbol else p.expression(stmt.line.operand)


def _p2_base(p: _Pass, stmt: Statement) -> None:
    p.base = p.expression(stmt.line.operand) if stmt.line.operand.text else None
    if p.base is not None and p.base.external:
        p.base = None
        p.error(stmt.line.operand.column, "BASE cannot be an external value")


def _p2_end(p: _Pass, stmt: Statement) -> None:
    p.entry = p.expression(stmt.line.operand) if stmt.line.operand.text else None
    stmt.shown = p.entry or Value(0)


def _p2_def(p: _Pass, stmt: Statement) -> None:
    for name, column in _symbol_list(p, p.operand()):
        symbol = p.symbols.get(name)
        if symbol is None or symbol.origin not in (ORIGIN_LABEL, ORIGIN_EQU):
            what = "an external" if symbol and symbol.origin == ORIGIN_EXTERNAL else "not defined"
            p.error(column, f"DEF {name}: the symbol is {what} in this program")
        if symbol.value.external:
            p.error(column, f"DEF {name}: its value depends on external {symbol.value.external}")


PASS2 = {"DATA": _p2_data, "DEC": _p2_dec, "ADRL": _p2_adrl, "EQU": _p2_equ,
         "BASE": _p2_base, "END": _p2_end, "DEF": _p2_def}


def _p2_instruction(p: _Pass, stmt: Statement, opcode: opcodes.Opcode) -> None:
    if opcode.form == "fixed":
        _emit(p, stmt, [Value(opcode.bits)])
        return
    ctx = Context(p.here(), p.base, p.adrls,
                  lambda tokens, column: evaluate(tokens, column, p.here(), p.lookup, p.error),
                  p.try_lookup, p.error)
    _emit(p, stmt, [Value(ENCODERS[opcode.form](opcode.bits, p.operand(), ctx))])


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


def _include_xref(p: _Pass, stmt: Statement) -> None:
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


def _pass1(p: _Pass, lines: list[str]) -> None:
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
                _label_here(p, stmt)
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


def _after_end(p: _Pass, lines: list[str], end: int) -> None:
    """Lines after END are ignored (the dialect's rule), but a statement there gets a warning:
    it is not assembled."""
    for number, raw in enumerate(lines[end:], end + 1):
        line = split_line(_card(raw)[0], opcodes.takes_operand)
        if not line.comment_only:
            column = (line.label if line.label.text else line.mnemonic).column
            p.warnings.append(SourceError(p.file, number, column, f"statements after END (line "
                                          f"{end}) are ignored, from this one on"))
            return


def _settle_equs(p: _Pass) -> None:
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


def _report_cycles(p: _Pass, stuck: list[int], needs: list[set[str]], users, definers) -> None:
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


def _collect_adrls(p: _Pass) -> None:
    for stmt in p.statements:
        if stmt.line.op == "ADRL" and stmt.section and not stmt.errors:
            p.stmt = stmt
            try:
                value = p.expression(stmt.line.operand)
                p.adrls.setdefault(value, []).append(stmt.section.value(stmt.loc))
            except (SourceError, Undefined):
                pass      # reported in pass 2


def _pass2(p: _Pass) -> None:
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
                _p2_instruction(p, stmt, opcodes.INSTRUCTIONS[mnemonic])
            for w in stmt.words:
                first = occupied.setdefault((w.section, w.loc), stmt.number)
                if first != stmt.number:
                    p.error(stmt.line.mnemonic.column, f"location X'{w.loc:04X}' of section "
                                                       f"{w.section} already holds line {first}")
        except SourceError as err:
            stmt.words.clear()
            p.report(stmt, err)


def assemble_lines(lines: list[str], file: str, name: str | None = None,
                   xref: dict[str, Symbol] | None = None,
                   including: frozenset[str] = frozenset(),
                   load_xrefs: XrefLoader | None = None) -> Assembly:
    """Assemble source lines; errors are collected in ``Assembly.errors`` (never raised).

    ``xref`` holds symbols of definitions files given by the caller; ``including`` the files
    whose ``*#XREF`` lines led to this one (to refuse a cycle); ``load_xrefs`` reads the files
    of ``*#XREF`` lines (without it such a line is an error).
    """
    p = _Pass(file, name or module_name(file), dict(xref or {}), load_xrefs)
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
