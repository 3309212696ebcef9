"""Assembler and linker for the 1975 Sigma 2 dialect of the KSS B-747 listings
(docs/isa.md#assembler).

``assemble_file(path, xref=load_xrefs([...])[0])`` assembles one source file (against X-REF
files) and returns an ``Assembly`` (words, symbols, listing data, and every located error found);
``listing_text`` / ``words_text`` render it, ``objfile`` writes it as an object module, and
``linker.link`` places and relocates modules into a memory image that ``Machine`` loads.

Source errors are never raised by the assembly (they are in ``.errors``); an argument of the
wrong type or value raises ``ArgumentTypeError`` / ``ArgumentError`` (``sigma2.checks``).
"""
from __future__ import annotations

from sigma2 import checks
from sigma2.errors import ArgumentError, SourceErrors

from . import assembler
from .assembly import Assembly, module_name
from .symbols import Symbol
from .xref import load_xrefs, read_lines


def assemble_lines(lines: list[str], file: str, name: str | None = None,
                   xref: dict[str, Symbol] | None = None) -> Assembly:
    """Assemble source lines (a list of str, one card each) read from ``file`` (a path: it
    names the module and locates errors and ``*#XREF`` paths), reading the files of ``*#XREF``
    lines with ``load_xrefs``; ``name`` overrides the module name; errors are in ``.errors``."""
    lines = checks.sequence(lines, "lines", "str")
    for number, line in enumerate(lines, start=1):
        checks.text(line, f"line {number}")
    file = checks.path(file, "file")
    if name is not None and not checks.text(name, "name"):
        raise ArgumentError("name must not be empty (None: the module name of the file)")
    return assembler.run_passes(list(lines), file, name, _xref(xref), load_xrefs=load_xrefs)


def assemble_file(path: str, xref: dict[str, Symbol] | None = None) -> Assembly:
    """Assemble one file (a ``str`` or ``os.PathLike``; X-REF symbols from ``load_xrefs``);
    errors are in ``.errors``."""
    path = checks.path(path, "path")
    return assemble_lines(read_lines(path), path, xref=xref)


def check(assembly: Assembly) -> Assembly:
    """Raise ``SourceErrors`` if the assembly has errors, else return it."""
    if checks.instance(assembly, Assembly, "assembly").errors:
        raise SourceErrors(assembly.errors)
    return assembly


def _xref(xref) -> dict[str, Symbol] | None:
    """``xref`` checked: None or a dict name -> ``Symbol`` (as ``load_xrefs`` returns)."""
    if xref is None:
        return None
    for key, symbol in checks.mapping(xref, "xref", "name -> Symbol").items():
        checks.text(key, "an xref name")
        checks.instance(symbol, Symbol, f"xref {key}")
    return dict(xref)


__all__ = ["Assembly", "assemble_file", "assemble_lines", "check", "load_xrefs", "module_name",
           "read_lines"]
