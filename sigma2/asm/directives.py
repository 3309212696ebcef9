"""The directives and instructions of the dialect, statement by statement (docs/isa.md#assembler):
what pass 1 does with each (``PASS1``: sections, locations, labels, EQU, REF/DEF) and what pass 2
makes of it (``PASS2``, ``instruction``: the words). Each handler takes the passes' state
(``passes.PassState``) and one ``Statement``; an error is raised located (``p.error``)."""
from __future__ import annotations

from sigma2 import isa

from . import opcodes
from .assembly import ASECT, CSECT, Section, Statement, Word
from .dec import DecError, dec_word
from .encode import ENCODERS, Context
from .expressions import Undefined, Value, evaluate
from .lexer import Field, split_commas, symbol_key, tokenize
from .passes import PassState
from .symbols import ORIGIN_EQU, ORIGIN_EXTERNAL, ORIGIN_LABEL, symbol_problem


def _symbol_list(p: PassState, field_: Field) -> list[tuple[str, int]]:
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
    def handler(p: PassState, stmt: Statement) -> None:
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


def _p1_org(p: PassState, stmt: Statement) -> None:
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


def _p1_res(p: PassState, stmt: Statement) -> None:
    field_ = p.operand()
    value = p.known_now(field_)
    if not value.absolute or value.offset < 0:
        p.error(field_.column, "RES needs an absolute count ≥ 0")
    label_here(p, stmt)
    p.advance(value.offset, field_.column)


def _p1_equ(p: PassState, stmt: Statement) -> None:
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
    def handler(p: PassState, stmt: Statement) -> None:
        field_ = p.operand()
        label_here(p, stmt)
        p.advance(len(_items(field_)) if count_items else 1, stmt.line.mnemonic.column)
    return handler


def _p1_extern(strength: str):
    def handler(p: PassState, stmt: Statement) -> None:
        for name, column in _symbol_list(p, p.operand()):
            old = p.symbols.get(name)
            if old is not None and old.origin == ORIGIN_EXTERNAL:
                continue
            p.define(Field(name, column), Value(0, None, name), ORIGIN_EXTERNAL)
            p.symbols[name].strength = strength
    return handler


def _p1_def(p: PassState, stmt: Statement) -> None:
    p.defs += [name for name, _ in _symbol_list(p, p.operand())]


def label_here(p: PassState, stmt: Statement) -> None:
    if stmt.line.label.text:
        p.define(stmt.line.label, p.here(), ORIGIN_LABEL)


PASS1 = {
    "CSECT": _p1_section(CSECT), "ASECT": _p1_section(ASECT), "ORG": _p1_org, "RES": _p1_res,
    "EQU": _p1_equ, "DATA": _p1_words(True), "DEC": _p1_words(True), "ADRL": _p1_words(False),
    "REF": _p1_extern("REF"), "SREF": _p1_extern("SREF"), "DEF": _p1_def,
    "BASE": label_here, "PAGE": label_here, "END": label_here,
}


# ---------------------------------------------------------------- pass 2 handlers
def _emit(p: PassState, stmt: Statement, values: list[Value]) -> None:
    for i, value in enumerate(values):
        if value.absolute and not -0x8000 <= value.offset <= isa.WORD_MASK:
            p.error(stmt.line.operand.column, f"value {value.offset} does not fit in a word")
        stmt.words.append(Word(stmt.section.name, stmt.loc + i, value, stmt.number))


def _p2_data(p: PassState, stmt: Statement) -> None:
    _emit(p, stmt, [p.expression(item) for item in _items(stmt.line.operand)])


def _p2_dec(p: PassState, stmt: Statement) -> None:
    values = []
    for item in _items(stmt.line.operand):
        try:
            values.append(Value(dec_word(item.text)))
        except DecError as e:
            p.error(item.column, str(e))
    _emit(p, stmt, values)


def _p2_adrl(p: PassState, stmt: Statement) -> None:
    _emit(p, stmt, [p.expression(p.operand())])


def _p2_equ(p: PassState, stmt: Statement) -> None:
    symbol = p.symbols.get(symbol_key(stmt.line.label.text))
    stmt.shown = symbol.value if symbol else p.expression(stmt.line.operand)


def _p2_base(p: PassState, stmt: Statement) -> None:
    p.base = p.expression(stmt.line.operand) if stmt.line.operand.text else None
    if p.base is not None and p.base.external:
        p.base = None
        p.error(stmt.line.operand.column, "BASE cannot be an external value")


def _p2_end(p: PassState, stmt: Statement) -> None:
    p.entry = p.expression(stmt.line.operand) if stmt.line.operand.text else None
    stmt.shown = p.entry or Value(0)


def _p2_def(p: PassState, stmt: Statement) -> None:
    for name, column in _symbol_list(p, p.operand()):
        symbol = p.symbols.get(name)
        if symbol is None or symbol.origin not in (ORIGIN_LABEL, ORIGIN_EQU):
            what = "an external" if symbol and symbol.origin == ORIGIN_EXTERNAL else "not defined"
            p.error(column, f"DEF {name}: the symbol is {what} in this program")
        if symbol.value.external:
            p.error(column, f"DEF {name}: its value depends on external {symbol.value.external}")


PASS2 = {"DATA": _p2_data, "DEC": _p2_dec, "ADRL": _p2_adrl, "EQU": _p2_equ,
         "BASE": _p2_base, "END": _p2_end, "DEF": _p2_def}


def instruction(p: PassState, stmt: Statement, opcode: opcodes.Opcode) -> None:
    if opcode.form == "fixed":
        _emit(p, stmt, [Value(opcode.bits)])
        return
    ctx = Context(p.here(), p.base, p.adrls,
                  lambda tokens, column: evaluate(tokens, column, p.here(), p.lookup, p.error),
                  p.try_lookup, p.error)
    _emit(p, stmt, [Value(ENCODERS[opcode.form](opcode.bits, p.operand(), ctx))])
