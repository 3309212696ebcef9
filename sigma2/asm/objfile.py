"""The object module format, version 1: JSON text, one file holding one or more modules.

See ``OBJECT-FORMAT.md`` next to this file for the layout. ``object_text`` writes assemblies,
``read_object`` reads a file back into ``Module`` records. An object file is untrusted input:
the whole structure is checked (types, ranges, references between its parts), each problem one
message naming the file and the JSON path (``modules[0].words[3][1]: ...``).
"""
from __future__ import annotations

import json
import re
from typing import NamedTuple

from sigma2.errors import ArgumentError, SourceError, SourceErrors
from sigma2.files import OBJECT_LIMIT, read_text
from sigma2.intrule import is_int
from sigma2.text import line_column

from .assembly import Assembly
from .lexer import SIGNIFICANT, SYMBOL_CHARS
from .symbols import ORIGIN_EXTERNAL

FORMAT, VERSION = "sigma2-object", 1


class ObjSection(NamedTuple):
    name: str
    kind: str          # "csect" (placed by the linker) or "asect" (absolute)
    size: int
    line: int


class ObjSymbol(NamedTuple):
    name: str
    section: str | None    # None: absolute
    value: int
    line: int
    column: int


class ObjExternal(NamedTuple):
    name: str
    strength: str      # "REF" (must be resolved) or "SREF" (secondary: may stay 0)
    line: int
    column: int


class ObjWord(NamedTuple):
    section: str
    loc: int
    word: int          # as assembled (for a relocated word: the offset / addend)
    reloc: str | None  # None, "R:SECTION" (add the section's base) or "E:SYMBOL" (add its value)
    line: int


class Module(NamedTuple):
    name: str
    source: str
    sections: list[ObjSection]
    symbols: list[ObjSymbol]
    externals: list[ObjExternal]
    words: list[ObjWord]
    entry: ObjSymbol | None


def _reloc(value) -> str | None:
    if value.external:
        return f"E:{value.external}"
    return f"R:{value.section}" if value.section else None


def module_record(a: Assembly) -> dict:
    """The JSON record of one assembly."""
    entry = None
    if a.entry is not None:
        entry = {"section": a.entry.section, "value": f"{a.entry.offset & 0xFFFF:04X}"}
    return {
        "name": a.name,
        "source": a.file,
        "sections": [{"name": s.name, "kind": s.kind, "size": s.size, "line": s.line}
                     for s in a.sections.values()],
        "symbols": [{"name": s.name, "section": s.value.section,
                     "value": f"{s.value.offset & 0xFFFF:04X}", "line": s.line,
                     "column": s.column} for s in a.defs],
        "externals": [{"name": s.name, "strength": s.strength, "line": s.line,
                       "column": s.column}
                      for s in a.symbols.values() if s.origin == ORIGIN_EXTERNAL],
        "words": [[w.section, f"{w.loc:04X}", f"{w.word:04X}", _reloc(w.value), w.line]
                  for w in a.words],
        "entry": entry,
    }


def object_text(assemblies: list[Assembly]) -> str:
    """An object file holding the given assemblies."""
    doc = {"format": FORMAT, "version": VERSION,
           "modules": [module_record(a) for a in assemblies]}
    return json.dumps(doc, indent=1) + "\n"


# ---------------------------------------------------------------- reading (untrusted input)
MAX_LINE = 2**31 - 1
"""Bound of a line or column number (a larger one is no source position)."""
MAX_PROBLEMS = 50
"""At most this many problems of one file are reported one by one; the rest are counted."""
_HEX4 = re.compile("[0-9A-F]{4}")
_SYMBOL = re.compile(f"[{SYMBOL_CHARS}]{{1,{SIGNIFICANT}}}")


class _Number:
    """A JSON number that is no small integer (a fraction, an exponent, NaN, 5000 digits):
    kept as its text so that reading never overflows; the checks refuse it with that text."""

    def __init__(self, text: str):
        self.text = text


def _integer(text: str):
    return int(text) if len(text) <= 20 else _Number(text)


class _DuplicateKey(ValueError):
    pass


def _object(pairs: list[tuple[str, object]]) -> dict:
    record = dict(pairs)
    if len(record) != len(pairs):
        seen = set()
        raise _DuplicateKey(next(k for k, _ in pairs if k in seen or seen.add(k)))
    return record


def _shown(value) -> str:
    """A short description of a JSON value for a message."""
    if isinstance(value, _Number):
        text = value.text
        return f"the number {text if len(text) <= 24 else text[:20] + '...'}"
    if value is None or isinstance(value, bool):
        return json.dumps(value)
    if isinstance(value, (int, float)):
        return f"the number {value!r}"
    if isinstance(value, str):
        return repr(value if len(value) <= 24 else value[:20] + "...")
    return "a list" if isinstance(value, list) else "an object"


class _Checker:
    """Checks one decoded object file against OBJECT-FORMAT.md, collecting one located
    message (file and JSON path) per problem."""

    def __init__(self, file: str):
        self.file, self.problems, self.count = file, [], 0

    def problem(self, where: str, message: str) -> None:
        self.count += 1
        if self.count <= MAX_PROBLEMS:
            self.problems.append(SourceError(self.file, 0, 0, f"{where}: {message}"))

    def fields(self, where: str, value, names: tuple[str, ...]) -> dict | None:
        """A JSON object with exactly these fields, or None (reported)."""
        if not isinstance(value, dict):
            self.problem(where, f"expected an object, found {_shown(value)}")
            return None
        missing = [n for n in names if n not in value]
        unknown = [n for n in value if n not in names]
        for name in missing:
            self.problem(where, f"field {name!r} is missing")
        for name in unknown:
            self.problem(where, f"unknown field {name!r}")
        return None if missing or unknown else value

    def items(self, where: str, value) -> list:
        if not isinstance(value, list):
            self.problem(where, f"expected a list, found {_shown(value)}")
            return []
        return value

    def number(self, where: str, value, low: int, high: int) -> int | None:
        if type(value) is not int or not low <= value <= high:
            self.problem(where, f"expected an integer {low}..{high}, found {_shown(value)}")
            return None
        return value

    def hex4(self, where: str, value) -> int | None:
        if not isinstance(value, str) or not _HEX4.fullmatch(value):
            self.problem(where, f"expected 4 upper-case hex digits, found {_shown(value)}")
            return None
        return int(value, 16)

    def text(self, where: str, value, pattern: re.Pattern | None = None,
             what: str = "a string") -> str | None:
        if not isinstance(value, str) or pattern is not None and not pattern.fullmatch(value):
            self.problem(where, f"expected {what}, found {_shown(value)}")
            return None
        return value

    def name(self, where: str, value) -> str | None:
        return self.text(where, value, _NAME, f"a name of 1 to {SIGNIFICANT} characters")

    def symbol(self, where: str, value) -> str | None:
        return self.text(where, value, _SYMBOL, f"a symbol of 1 to {SIGNIFICANT} characters")

    def position(self, where: str, record: dict, *names: str) -> list[int | None]:
        return [self.number(f"{where}.{n}", record[n], 1, MAX_LINE) for n in names]

    def choice(self, where: str, value, options: tuple) -> str | None:
        if not isinstance(value, str) or value not in options:
            self.problem(where, f"expected one of {', '.join(map(repr, options))}, "
                                f"found {_shown(value)}")
            return None
        return value

    def unique(self, where: str, names: list) -> None:
        seen = set()
        for i, name in enumerate(names):
            if name is not None and name in seen:
                self.problem(f"{where}[{i}]", f"{name!r} is given twice")
            seen.add(name)


_NAME = re.compile(f".{{1,{SIGNIFICANT}}}", re.DOTALL)
_MODULE_FIELDS = ("name", "source", "sections", "symbols", "externals", "words", "entry")


def _records(c: _Checker, where: str, value, names: tuple[str, ...], make) -> list:
    """A list of JSON objects with the fields ``names``, each turned into a record by
    ``make(at, fields)`` (None where it has a problem); the records' names are unique."""
    found = []
    for i, rec in enumerate(c.items(where, value)):
        at = f"{where}[{i}]"
        before, rec = c.count, c.fields(at, rec, names)
        record = make(at, rec) if rec is not None else None
        found.append(record if c.count == before else None)
    c.unique(where, [r.name if r else None for r in found])
    return found


def _sections(c: _Checker, where: str, value) -> list[ObjSection | None]:
    return _records(c, where, value, ObjSection._fields, lambda at, rec: ObjSection(
        c.name(f"{at}.name", rec["name"]), c.choice(f"{at}.kind", rec["kind"], ("csect", "asect")),
        c.number(f"{at}.size", rec["size"], 0, 0x10000), *c.position(at, rec, "line")))


def _relocatable(c: _Checker, where: str, value, csects: set[str] | None) -> str | None:
    """The ``section`` of a symbol or entry: null or a CSECT of this module (not checked when
    ``csects`` is None: the sections have problems of their own)."""
    if value is not None and csects is not None and not (isinstance(value, str)
                                                          and value in csects):
        c.problem(where, f"expected null or a CSECT of this module, found {_shown(value)}")
    return value


def _symbols(c: _Checker, where: str, value, csects: set[str] | None
             ) -> list[ObjSymbol | None]:
    return _records(c, where, value, ObjSymbol._fields, lambda at, rec: ObjSymbol(
        c.symbol(f"{at}.name", rec["name"]),
        _relocatable(c, f"{at}.section", rec["section"], csects),
        c.hex4(f"{at}.value", rec["value"]), *c.position(at, rec, "line", "column")))


def _externals(c: _Checker, where: str, value) -> list[ObjExternal | None]:
    return _records(c, where, value, ObjExternal._fields, lambda at, rec: ObjExternal(
        c.symbol(f"{at}.name", rec["name"]),
        c.choice(f"{at}.strength", rec["strength"], ("REF", "SREF")),
        *c.position(at, rec, "line", "column")))


def _words(c: _Checker, where: str, value, sizes: dict[str, int] | None,
           csects: set[str] | None, externals: set[str] | None) -> list[ObjWord | None]:
    found = []
    for i, rec in enumerate(c.items(where, value)):
        at = f"{where}[{i}]"
        if not isinstance(rec, list) or len(rec) != 5:
            c.problem(at, f"expected [section, location, word, relocation, line], found "
                          f"{_shown(rec)}")
            found.append(None)
            continue
        before, (section, loc, word, reloc, line) = c.count, rec
        if sizes is not None and not (isinstance(section, str) and section in sizes):
            c.problem(f"{at}[0]", f"expected a section of this module, found {_shown(section)}")
        loc = c.hex4(f"{at}[1]", loc)
        if sizes is not None and c.count == before and loc >= sizes[section]:
            c.problem(f"{at}[1]", f"location {loc:04X} is past the end of section {section} "
                                  f"(size {sizes[section]})")
            loc = None
        word = c.hex4(f"{at}[2]", word)
        kind, _, target = reloc.partition(":") if isinstance(reloc, str) else ("", "", "")
        if reloc is not None and not (kind == "R" and (csects is None or target in csects)
                                      or kind == "E" and (externals is None
                                                          or target in externals)):
            c.problem(f"{at}[3]", f"expected null, 'R:' and a CSECT of this module or 'E:' "
                                  f"and one of its externals, found {_shown(reloc)}")
        line = c.number(f"{at}[4]", line, 1, MAX_LINE)
        found.append(ObjWord(section, loc, word, reloc, line) if c.count == before else None)
    return found


def _module(c: _Checker, where: str, rec) -> Module | None:
    before, rec = c.count, c.fields(where, rec, _MODULE_FIELDS)
    if rec is None:
        return None
    name = c.name(f"{where}.name", rec["name"])
    source = c.text(f"{where}.source", rec["source"])
    # references are checked against valid tables only: one message per problem, no cascade
    sections = _sections(c, f"{where}.sections", rec["sections"])
    sizes = csects = known = None
    if None not in sections and isinstance(rec["sections"], list):
        sizes = {s.name: s.size for s in sections}
        csects = {s.name for s in sections if s.kind == "csect"}
    symbols = _symbols(c, f"{where}.symbols", rec["symbols"], csects)
    externals = _externals(c, f"{where}.externals", rec["externals"])
    if None not in externals and isinstance(rec["externals"], list):
        known = {e.name for e in externals}
    words = _words(c, f"{where}.words", rec["words"], sizes, csects, known)
    entry = rec["entry"]
    if entry is not None:
        at = f"{where}.entry"
        entry = c.fields(at, entry, ("section", "value"))
        if entry is not None:
            entry = ObjSymbol("", _relocatable(c, f"{at}.section", entry["section"], csects),
                              c.hex4(f"{at}.value", entry["value"]), 0, 0)
    if c.count != before:
        return None
    return Module(name, source, sections, symbols, externals, words, entry)


def _document(c: _Checker, doc) -> list[Module]:
    """The modules of a decoded object file (the problems found are in ``c``); not a sigma2
    object file at all, or another version: ``SourceError``."""
    if not isinstance(doc, dict) or doc.get("format") != FORMAT:
        raise SourceError(c.file, 1, 1, f"not a sigma2 object file (format {FORMAT!r} expected)")
    version = doc.get("version")
    if type(version) is not int or version != VERSION:
        shown = version if type(version) is int else _shown(version)
        raise SourceError(c.file, 1, 1, f"object format version {shown} (this linker reads "
                                        f"version {VERSION})")
    doc = c.fields("(file)", doc, ("format", "version", "modules"))
    if doc is None:
        return []
    return [_module(c, f"modules[{i}]", rec)
            for i, rec in enumerate(c.items("modules", doc["modules"]))]


def _hex4(value):
    """An int 0..FFFF as its object-file text; anything else as it is, for the checker."""
    return f"{value:04X}" if is_int(value) and 0 <= value <= 0xFFFF else value


def _rows(value, kind: type, hexed: tuple[str, ...] = ()):
    """A list of ``kind`` records as their JSON objects (other items kept, to be named)."""
    if not isinstance(value, list):
        return value
    return [{f: _hex4(v) if f in hexed else v for f, v in zip(kind._fields, r)}
            if isinstance(r, kind) else r for r in value]


def _record_of(m: Module) -> dict:
    """The object-file record a ``Module`` built in Python stands for."""
    words = m.words
    if isinstance(words, list):
        words = [[w.section, _hex4(w.loc), _hex4(w.word), w.reloc, w.line]
                 if isinstance(w, ObjWord) else w for w in words]
    entry = m.entry
    if isinstance(entry, ObjSymbol):
        entry = {"section": entry.section, "value": _hex4(entry.value)}
    return {"name": m.name, "source": m.source, "sections": _rows(m.sections, ObjSection),
            "symbols": _rows(m.symbols, ObjSymbol, ("value",)),
            "externals": _rows(m.externals, ObjExternal), "words": words, "entry": entry}


def check_module(module: Module, where: str) -> None:
    """A ``Module`` (built in Python, or read) checked by the rules of its object-file record
    (OBJECT-FORMAT.md): ``ArgumentError`` naming every problem at ``where``."""
    c = _Checker("")
    _module(c, where, _record_of(module))
    if c.count:
        more = f"\n({c.count - MAX_PROBLEMS} more)" if c.count > MAX_PROBLEMS else ""
        raise ArgumentError("\n".join(p.message for p in c.problems) + more)


def read_object(path: str) -> list[Module]:
    """The modules of an object file; ``SourceError`` if it cannot be read or is no JSON,
    ``SourceErrors`` (one per problem, named by its JSON path) if it breaks the format."""
    text = read_text(path, OBJECT_LIMIT, "object file")
    try:
        doc = json.loads(text, parse_int=_integer, parse_float=_Number,
                         parse_constant=_Number, object_pairs_hook=_object)
    except json.JSONDecodeError as e:
        line, column = line_column(text, e.pos)           # the one line rule
        raise SourceError(path, line, column, f"not a sigma2 object file: {e.msg}") from None
    except _DuplicateKey as e:
        raise SourceError(path, 1, 1, f"malformed sigma2 object file: key {_shown(e.args[0])} "
                                      "is given twice in one object") from None
    except RecursionError:
        raise SourceError(path, 1, 1, "not a sigma2 object file: nested too deeply") from None
    checker = _Checker(path)
    modules = _document(checker, doc)
    if checker.count > MAX_PROBLEMS:
        checker.problems.append(SourceError(path, 0, 0, f"{checker.count - MAX_PROBLEMS} more "
                                                        "problems not shown"))
    if checker.problems:
        raise SourceErrors(checker.problems)
    return modules
