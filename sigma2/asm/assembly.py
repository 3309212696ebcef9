"""What the assembler makes of one source file: its sections, statements, words and symbols
(``Assembly``), as the listing, the object writer and the linker read it."""
from __future__ import annotations

import functools
import os
from dataclasses import dataclass, field

from sigma2 import isa
from sigma2.errors import SourceError

from .expressions import Value
from .lexer import Line, symbol_key
from .symbols import ORIGIN_EXTERNAL, Symbol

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
