"""The linker / loader: places CSECTs, relocates, resolves externals, writes a memory image.

Every CSECT must be placed (``--place NAME=ADDR``); ASECTs sit where they were assembled.
``R:SECTION`` words get the section's base added, ``E:SYMBOL`` words the value of the symbol
some module DEFs. Unresolved REFs, doubly defined symbols, overlapping words or sections and
placements past the end of memory are errors located at the source line behind them; an
unresolved SREF (secondary reference) is only a warning and links as 0; only one module may
give an entry address. The modules come from ``objfile.read_object``, which has checked each
one's structure and internal references.
The image is written in the format of ``sigma2.image``, which ``Machine.load_image`` reads.
"""
from __future__ import annotations

from typing import NamedTuple

from sigma2 import checks, isa
from sigma2.errors import ArgumentError, SourceError
from sigma2.image import image_text as write_image

from .objfile import Module, ObjWord, check_module


class LinkedImage(NamedTuple):
    """What ``link`` returns: the linked words by address, each CSECT's base, the DEF'd symbols,
    the entry, and the errors and warnings (not ``sigma2.image.Image``, an image file's cells)."""

    words: dict[int, int]              # address → word
    bases: dict[str, int]              # CSECT → load address
    symbols: dict[str, int]            # DEF'd symbol → address / value
    entry: int | None
    errors: list[SourceError]
    warnings: list[SourceError]


def _place(modules: list[Module], placements: dict[str, int], memory_words: int,
           errors: list[SourceError]) -> dict[tuple[int, str], int]:
    """Base address of every (module number, section) to load; CSECTs checked for fit and
    overlap (a CSECT that is unplaced, defined twice or past memory is not loaded, and an error
    unless it is empty and nothing counts from it: no value ever takes a base it lacks)."""
    bases: dict[tuple[int, str], int] = {}
    owner: dict[str, Module] = {}
    ranges: list[tuple[int, int, str, Module]] = []
    for i, m in enumerate(modules):
        for s in m.sections:
            if s.name in owner and s.kind == "csect":
                errors.append(SourceError(m.source, s.line, 1, f"section {s.name} is also "
                                          f"defined by {owner[s.name].source}"))
                continue
            if s.kind == "asect":
                bases[i, s.name] = 0
                continue
            owner[s.name] = m
            if s.name not in placements:
                if s.size or s.name in _counted_from(m):
                    why = "" if s.size else " (it holds no words, but values count from it)"
                    errors.append(SourceError(m.source, s.line, 1, f"CSECT {s.name} is not "
                                              f"placed (--place {s.name}=ADDR){why}"))
                continue
            base = placements[s.name]
            if base + s.size > memory_words:
                errors.append(SourceError(m.source, s.line, 1, f"CSECT {s.name} at "
                                          f"{base:04X} ({s.size} words) passes the end of "
                                          f"memory ({memory_words} words)"))
                continue
            bases[i, s.name] = base
            for lo, hi, name, other in ranges:
                if base < hi and lo < base + s.size:
                    errors.append(SourceError(m.source, s.line, 1, f"CSECT {s.name} at "
                                              f"{base:04X}-{base + s.size - 1:04X} overlaps "
                                              f"{name} at {lo:04X}-{hi - 1:04X}"))
            ranges.append((base, base + s.size, s.name, m))
    unknown = set(placements) - set(owner)
    if unknown:
        raise ArgumentError(f"no CSECT named {', '.join(sorted(unknown))} in the objects")
    return bases


def _counted_from(m: Module) -> set[str]:
    """The CSECTs of ``m`` that values count from: DEF'd symbols, ``R:`` words, the entry."""
    used = {s.section for s in m.symbols} | {w.reloc[2:] for w in m.words
                                            if w.reloc and w.reloc.startswith("R:")}
    return used | ({m.entry.section} if m.entry is not None else set())


def _globals(modules, bases, errors) -> dict[str, int]:
    """The value of every DEF'd symbol; a second definition is an error."""
    values: dict[str, int] = {}
    where: dict[str, tuple[str, int]] = {}
    for i, m in enumerate(modules):
        for s in m.symbols:
            if s.name in where:
                file, line = where[s.name]
                errors.append(SourceError(m.source, s.line, s.column, f"{s.name} is also "
                                          f"defined at {file}:{line}"))
                continue
            base = bases.get((i, s.section), 0) if s.section else 0
            values[s.name] = (base + s.value) & 0xFFFF
            where[s.name] = (m.source, s.line)
    return values


def _unresolved(m: Module, name: str, w: ObjWord) -> tuple[bool, SourceError]:
    """(is it only a warning, the message) for an external no module defines."""
    strengths = [e.strength for e in m.externals if e.name == name]
    secondary = strengths == ["SREF"]
    return secondary, SourceError(m.source, w.line, 1, f"{'SREF' if secondary else 'REF'} "
                                  f"{name} is not defined by any module"
                                  + (" (linked as 0)" if secondary else ""))


def link(modules: list[Module], placements: dict[str, int],
         memory_words: int = isa.MEMORY_WORDS) -> LinkedImage:
    """Link modules into a ``LinkedImage``; ``ArgumentError`` for a placement naming no CSECT,
    for a module that breaks the object format (``objfile.check_module``: a ``Module`` built in
    Python is held to the rules of a read one), and for arguments of the wrong type or value
    (``sigma2.checks``)."""
    memory_words = checks.integer(memory_words, "memory_words", 1, checks.WORD_MAX + 1)
    for i, m in enumerate(checks.sequence(modules, "modules", "Modules")):
        check_module(checks.instance(m, Module, "a module"), f"modules[{i}]")
    placements = {checks.text(name, "a placement's section name"):
                  checks.address(base, f"placement {name}", memory_words)
                  for name, base in checks.mapping(placements, "placements",
                                                   "section -> address").items()}
    errors: list[SourceError] = []
    warnings: list[SourceError] = []
    bases = _place(modules, placements, memory_words, errors)
    values = _globals(modules, bases, errors)
    words: dict[int, int] = {}
    origin: dict[int, tuple[str, int]] = {}
    reported: set = set()          # one message per section past memory, file pair, external
    entry, entry_by = None, ""
    for i, m in enumerate(modules):
        for w in m.words:
            if (i, w.section) not in bases:
                continue               # a section not loaded: reported once by _place
            kind, _, name = (w.reloc or "").partition(":")
            word = w.word + (bases.get((i, name), 0) if kind == "R" else values.get(name, 0))
            if kind == "E" and name not in values and (i, name) not in reported:
                reported.add((i, name))
                secondary, message = _unresolved(m, name, w)
                (warnings if secondary else errors).append(message)
            address = bases[i, w.section] + w.loc
            if address >= memory_words:      # an ASECT word (CSECTs were checked whole)
                if (i, w.section, "past") not in reported:
                    reported.add((i, w.section, "past"))
                    errors.append(SourceError(m.source, w.line, 1, f"address {address:04X} is "
                                              f"past the end of memory ({memory_words} words)"))
                continue
            if address in origin:
                file, line = origin[address]
                if (m.source, file) not in reported:
                    reported.add((m.source, file))
                    errors.append(SourceError(m.source, w.line, 1, f"address {address:04X} "
                                              f"already holds the word of {file}:{line}"))
                continue
            words[address] = word & 0xFFFF
            origin[address] = (m.source, w.line)
        if m.entry is not None and entry is not None:
            errors.append(SourceError(m.source, 0, 0, f"a second entry address (END operand): "
                                                      f"the first is given by {entry_by}"))
        elif m.entry is not None:
            entry = (bases.get((i, m.entry.section), 0) + m.entry.value) & 0xFFFF
            entry_by = m.source
    if not words and not errors:           # an image holds at least one word (sigma2.image)
        errors.append(SourceError(modules[0].source if modules else "link", 0, 0,
                                  "nothing to load: the modules hold no words"))
    return LinkedImage(words, dict(placements), values, entry, errors, warnings)


def linked_image_text(image: LinkedImage, sources: list[str]) -> str:
    """The image file (``sigma2.image``): comments naming the inputs and placements, the entry
    line, then ``LLLL WWWW``."""
    comments = [f"sigma2 image linked from {' '.join(sources)}"]
    comments += [f"section {name} at {base:04X}" for name, base in sorted(image.bases.items())]
    return write_image(image.words, image.entry, comments)


class MapRow(NamedTuple):
    """One line of the memory map: a placed CSECT, or one contiguous block of ASECT words."""
    section: str
    kind: str          # "CSECT" or "ASECT"
    start: int
    end: int           # the last address
    words: int         # a CSECT's size (RES included); an ASECT block's loaded words
    module: str
    source: str


def memory_map(modules: list[Module], image: LinkedImage) -> list[MapRow]:
    """The map of a linked image, in address order (``sigma2 link --map``)."""
    rows = []
    for m in modules:
        for s in m.sections:
            if s.kind == "csect":
                if s.name in image.bases and s.size:
                    base = image.bases[s.name]
                    rows.append(MapRow(s.name, "CSECT", base, base + s.size - 1, s.size,
                                       m.name, m.source))
                continue
            locs = sorted({w.loc for w in m.words if w.section == s.name})
            starts = [a for i, a in enumerate(locs) if i == 0 or locs[i - 1] != a - 1]
            ends = [a for i, a in enumerate(locs) if i == len(locs) - 1 or locs[i + 1] != a + 1]
            rows += [MapRow(s.name, "ASECT", lo, hi, hi - lo + 1, m.name, m.source)
                     for lo, hi in zip(starts, ends)]
    return sorted(rows, key=lambda r: (r.start, r.end))


def map_text(rows: list[MapRow]) -> str:
    """The map as a table: section, kind, start, end (hex), words, module and its source."""
    lines = [f"{'SECTION':<9}{'KIND':<6}{'START':<6}{'END':<6}{'WORDS':>6}  MODULE   SOURCE"]
    lines += [f"{r.section:<9}{r.kind:<6}{r.start:04X}  {r.end:04X}  {r.words:>6}  "
              f"{r.module:<8} {r.source}" for r in rows]
    total = sum(r.words for r in rows)
    lines.append(f"{len(rows)} blocks, {total} words")
    return "\n".join(lines) + "\n"
