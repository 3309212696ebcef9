"""The program's listing lines by address, and the listing annotated per line.

The lines come from the assembler itself (``sigma2.asm``: each statement knows its file line,
its 1975 card number in columns 73-80 and the words it assembled), never from parsing the
text again: ``program_lines`` assembles every source of the linked image whose module is one of
its CSECTs (MAINMN1, MAINMN2, LOOKY, EXEC, MOTOUT) and maps each word's linked address to its
statement; ``annotated`` writes a module's Appendix B listing with a note before each row that
holds a word.
"""
from __future__ import annotations

import functools
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path

from kss747.errors import Kss747Error
from sigma2 import isa
from sigma2.asm import assemble_file
from sigma2.asm.assembly import CSECT, module_name
from sigma2.asm.listing import listing_text


class ListingError(Kss747Error):
    """A listing that cannot be annotated (an assembly with errors, rows out of step)."""


@dataclass(frozen=True)
class ListingLine:
    """One statement of a program, where its word lies: ``program`` (its CSECT), ``file`` (the
    source's name), ``file_line`` (1-based line of the file), ``card`` (the 1975 line number
    of columns 73-80, None on our own lines), ``text`` (the statement, columns 1-72, trimmed),
    ``mnemonic`` and ``operand`` (its fields, as the assembler split them)."""

    program: str
    file: str
    file_line: int
    card: int | None
    text: str
    mnemonic: str
    operand: str

    @property
    def line(self) -> int:
        """The listing line a reader finds: the 1975 card number, else the file's line."""
        return self.card if self.card is not None else self.file_line


@functools.lru_cache(maxsize=8)
def _assembly(path: str):
    return assemble_file(path)


def assemblies(sources, sections: Mapping[str, tuple[int, int]]) -> dict[str, object]:
    """CSECT name -> the error-free assembly of its source, in the order of ``sections``."""
    by_module = {module_name(path): path for path in sources}
    out = {}
    for name in sections:
        if name in by_module:
            assembly = _assembly(by_module[name])
            if assembly.errors:
                raise ListingError(f"{assembly.file}: the assembly has errors")
            out[name] = assembly
    return out


def program_lines(image) -> dict[int, ListingLine]:
    """Linked address -> ``ListingLine`` of every word the image's programs assembled (``image``: a
    ``harness.KssImage``)."""
    out = {}
    for name, assembly in assemblies(image.sources, image.sections).items():
        base = image.sections[name][0]
        file = Path(assembly.file).name
        for stmt in assembly.statements:
            for word in stmt.words:
                if word.section != name and assembly.sections[word.section].kind == CSECT:
                    continue
                address = (base + word.loc) & isa.WORD_MASK
                out[address] = ListingLine(name, file, stmt.number, stmt.seq, stmt.text.rstrip(),
                                    stmt.line.op, stmt.line.operand.text)
    return out


def annotated(assembly, bases: Mapping[str, int], note: Callable[[int], str],
              width: int) -> str:
    """The listing of ``assembly`` (Appendix B layout, ``sigma2.asm.listing``), each CSECT
    loaded at its address in ``bases``, each row that holds a word preceded by
    ``note(address)`` (``width`` characters; rows without a word by blanks). A statement prints
    one row per word (at least one), so rows and words are walked together, each row's location
    column checked against its word."""
    rows = listing_text(assembly).split("\n")
    out, at = [], 0
    for stmt in assembly.statements:
        for word in stmt.words or [None]:
            row, at = rows[at], at + 1
            feed, row = ("\f", row[1:]) if row.startswith("\f") else ("", row)
            if word is None:
                out.append(f"{feed}{'':{width}} | {row}")
                continue
            if row[5:9] != f"{word.loc:04X}":
                raise ListingError(f"{assembly.file}: listing row {at} does not show "
                                   f"location {word.loc:04X}: {row!r}")
            if assembly.sections[word.section].kind == CSECT and word.section not in bases:
                raise ListingError(f"no load address for section {word.section}")
            address = (bases.get(word.section, 0) + word.loc) & isa.WORD_MASK
            out.append(f"{feed}{note(address):>{width}} | {row}")
    return "\n".join(out + rows[at:])
