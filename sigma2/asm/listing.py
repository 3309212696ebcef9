"""The assembly listing in the layout of Appendix B, and the ``--words`` table.

A listing line is ``NNNN LLLL WWWW F source``: line number (the card's sequence number; in a
file without sequence numbers the running line count, and in a file with them a card without
one gets a blank number), location, object word and its flag
(A absolute, R relocatable, E external), then the source line as written. ``EQU`` and ``END``
print their value in the word column; ``PAGE`` starts a new page (form feed). An erroneous
line is followed by its error marks. After ``END`` come the error count and the symbol table,
``NAME VALUE FLAG`` four to a line, sorted in EBCDIC order as the 1975 tables are.
"""
from __future__ import annotations

from sigma2 import checks

from .assembly import Assembly, Statement
from .symbols import ebcdic_key

SYMBOLS_PER_LINE = 4


def _row(number: str, loc: str, word: str, flag: str, text: str) -> str:
    return f"{number:>4} {loc:4} {word:4} {flag:1} {text}".rstrip()


def _statement_rows(stmt: Statement, numbered: bool) -> list[str]:
    loc = f"{stmt.loc:04X}" if stmt.loc is not None else ""
    word = ""
    if stmt.words:
        word = f"{stmt.words[0].word:04X}"
    elif stmt.shown is not None:
        word, loc = f"{stmt.shown.offset & 0xFFFF:04X}", ""
    number = str(stmt.seq) if stmt.seq is not None else "" if numbered else str(stmt.number)
    rows = [_row(number, loc, word, stmt.flag, stmt.text)]
    rows += [_row("", f"{w.loc:04X}", f"{w.word:04X}", w.value.flag, "") for w in stmt.words[1:]]
    rows += [f"*** ERROR column {e.column}: {e.message}" for e in stmt.errors]
    rows += [f"*** WARNING column {w.column}: {w.message}" for w in stmt.warnings]
    if stmt.line.op == "PAGE":
        rows[0] = "\f" + rows[0]
    return rows


def symbol_table(assembly: Assembly) -> list[str]:
    """The symbol table lines: every symbol defined or used by the program."""
    entries = [f"{s.name:<8} {assembly.printed_value(s):04X} {s.flag}"
               for s in sorted(assembly.symbols.values(), key=lambda s: ebcdic_key(s.name))]
    return ["   ".join(entries[i:i + SYMBOLS_PER_LINE])
            for i in range(0, len(entries), SYMBOLS_PER_LINE)]


def listing_text(assembly: Assembly) -> str:
    """The whole listing of one ``Assembly`` (``ArgumentTypeError`` for anything else)."""
    checks.instance(assembly, Assembly, "listing_text() argument")
    numbered = any(stmt.seq is not None for stmt in assembly.statements)
    rows = [row for stmt in assembly.statements for row in _statement_rows(stmt, numbered)]
    listed = {id(e) for stmt in assembly.statements for e in stmt.errors + stmt.warnings}
    rows += [f"*** {kind} {e}" if e.file != assembly.file
             else f"*** {kind} line {e.line} column {e.column}: {e.message}"
             for kind, found in (("ERROR", assembly.errors), ("WARNING", assembly.warnings))
             for e in found if id(e) not in listed]
    count = len(assembly.errors)
    rows += ["", f"{count} ERROR{'' if count == 1 else 'S'}", ""]
    warned = len(assembly.warnings)
    if warned:
        rows[-1:-1] = [f"{warned} WARNING{'' if warned == 1 else 'S'}"]
    rows += symbol_table(assembly)
    return "\n".join(rows) + "\n"


def words_text(assembly: Assembly) -> str:
    """One line per assembled word: ``SECTION LLLL WWWW`` (location as in the listing)."""
    return "".join(f"{w.section} {w.loc:04X} {w.word:04X}\n" for w in assembly.words)
