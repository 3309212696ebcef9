"""X-REF definitions files: assembled on their own, their absolute symbols imported (flag X).

The 1975 programs were "assembled with" such files (EXT. X-REF, MOTION X-REF, ...); a program
names them on ``*#XREF path`` lines or the caller passes them (``sigma2 asm --xref``).
"""
from __future__ import annotations

import re

from sigma2 import checks, text
from sigma2.errors import ArgumentError, SourceError, UnreadableSource
from sigma2.files import SOURCE_LIMIT, read_input

from .assembler import Assembly, run_passes, xref_symbols
from .symbols import Symbol

_CONTROL = re.compile("[\x00-\x08\x0b\x0e-\x1f]")
"""Characters no source text holds (tab, line ends and form feed are fine): a binary file."""


def _not_text(path: str, source: str, at: int, what: str) -> SourceError:
    line, column = text.line_column(source, at)
    return SourceError(path, line, column, f"not a source text file ({what})")


def read_lines(path: str) -> list[str]:
    """The lines of a UTF-8 source file, by the one line rule (``sigma2.text.split_lines``); an
    unreadable or binary file is a located error."""
    path = checks.path(path, "path")
    data = read_input(path, SOURCE_LIMIT, "source")
    try:
        source, bad = data.decode("utf-8-sig"), None
    except UnicodeDecodeError as e:          # the text up to the first bad byte
        source, bad = data[:e.start].decode("utf-8-sig"), data[e.start]
    control = _CONTROL.search(source)
    if control:
        raise _not_text(path, source, control.start(),
                        f"control character X'{ord(control.group()):02X}'")
    if bad is not None:
        raise _not_text(path, source, len(source), f"byte X'{bad:02X}' is not UTF-8")
    return text.split_lines(source)


def load_xrefs(paths: list[str], including: frozenset[str] = frozenset(),
               loaded: list[Assembly] | None = None
               ) -> tuple[dict[str, Symbol], list[SourceError]]:
    """The symbols of the X-REF files, and the errors found in those files; each assembly made
    is appended to ``loaded`` if given (its ``inputs`` and ``warnings``)."""
    symbols: dict[str, Symbol] = {}
    errors: list[SourceError] = []
    for path in checks.sequence(paths, "paths", "paths"):
        try:
            lines = read_lines(path)
        except SourceError as err:
            errors.append(UnreadableSource(err))
            continue
        except ArgumentError as err:          # a name no file has ('\0' in it)
            errors.append(UnreadableSource(SourceError(path, 0, 0, str(err))))
            continue
        try:
            assembly = run_passes(lines, path, including=including, load_xrefs=load_xrefs)
        except SourceError as err:
            errors.append(err)
            continue
        if loaded is not None:
            loaded.append(assembly)
        defined, problems = xref_symbols(assembly)
        errors += assembly.errors + problems
        for name, symbol in defined.items():
            old = symbols.get(name)
            if old is not None and old.value != symbol.value:
                errors.append(SourceError(path, symbol.line, symbol.column,
                                          f"{name} is also defined, differently, at "
                                          f"{old.file}:{old.line}"))
                continue
            symbols.setdefault(name, symbol)
    return symbols, errors
