"""The state the assembler's two passes share over one module (``PassState``): the symbols,
the sections and their location counters, the statements, the collected errors; and how a
statement looks symbols up, defines them and evaluates its expressions. ``directives.py``
handles each statement with it, ``assembler.py`` drives the passes."""
from __future__ import annotations

import dataclasses
from typing import Callable

from sigma2 import isa
from sigma2.errors import SourceError

from .assembly import CSECT, Assembly, Section, Statement
from .expressions import Undefined, Value, evaluate
from .lexer import Field, symbol_key, tokenize
from .symbols import Symbol, symbol_problem

XrefLoader = Callable[[list[str], frozenset[str], list["Assembly"]],
                      tuple[dict[str, Symbol], list[SourceError]]]
"""Reads X-REF files (paths, the files including them, a list to append each assembly made to)
into (symbols, errors): ``xref.load_xrefs``, passed in so that the assembler does not import the
module that imports it."""


class PassState:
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
