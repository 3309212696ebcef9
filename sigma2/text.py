"""The text rules of both packages: where lines end, what a decimal number is, and how a name
that is not text is shown. Every reader and every command uses these, none restates them.

- **Lines** end at ``\\n`` only, ``\\r\\n`` counting as one end: as editors, ``grep -n`` and
  compilers count. ``str.splitlines`` also splits at form feed, ``\\x1c``-``\\x1e``,
  ``\\x85``, ``\\u2028`` and ``\\u2029``, so an error after one of those would be reported on
  the wrong line; here they are characters of their line.
- **Numbers** typed by a user (command-line options, CSV cells) are ASCII decimal notation:
  ``int()`` and ``float()`` also take ``'1_0'``, Arabic-Indic ``'١٠'``, full-width digits and
  surrounding line ends, none of which is a number here.
- **Display**: a name that holds lone surrogates (a file name that is not UTF-8, decoded by
  Python as ``\\udcff``; a JSON string with ``\\udcff`` in it) is shown with those escaped
  (``\\udcff``), as Python's standard error shows them, so that printing or drawing it never
  fails.
"""
from __future__ import annotations

import re
from collections.abc import Iterator

INTEGER = re.compile("[0-9]+")
"""A decimal count: ASCII digits, nothing else."""
REAL = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
"""A decimal real: sign, ASCII digits with at most one point, an optional exponent (what
``float()`` takes of decimal notation, without ``_``, other scripts' digits, ``inf`` or
``nan``)."""
BLANKS = " \t"
"""What may surround a number typed on a command line or in a CSV cell."""


def iter_lines(text: str) -> Iterator[str]:
    """The lines of ``text`` without their ends (``\\n``, or ``\\r\\n``), one at a time (a
    long text, a 256 MiB scenario file, is not copied into a list); a final line end does not
    start another line (``'a\\nb\\n'`` is two lines, as ``splitlines`` gives)."""
    start = 0
    while start < len(text):
        end = text.find("\n", start)
        end = len(text) if end < 0 else end
        line = text[start:end]
        yield line[:-1] if line.endswith("\r") else line
        start = end + 1


def split_lines(text: str) -> list[str]:
    """``iter_lines`` as a list."""
    return list(iter_lines(text))


def line_column(text: str, index: int) -> tuple[int, int]:
    """The line and column (both from 1, in characters) of ``text[index]`` by the line rule."""
    start = text.rfind("\n", 0, index) + 1
    return text.count("\n", 0, index) + 1, index - start + 1


def is_integer(text: str) -> bool:
    """Whether ``text`` is a decimal count (``INTEGER``), blanks around it allowed."""
    return INTEGER.fullmatch(text.strip(BLANKS)) is not None


def is_real(text: str) -> bool:
    """Whether ``text`` is a decimal real (``REAL``), blanks around it allowed."""
    return REAL.fullmatch(text.strip(BLANKS)) is not None


def printable(text: str) -> str:
    """``text`` with every character UTF-8 cannot encode (a lone surrogate) escaped, as
    ``\\udcff``; any other text is returned as it is."""
    return text.encode("utf-8", "backslashreplace").decode("utf-8")


def shown(value: str) -> str:
    """A value typed by a user as a message quotes it (``printable``; a long one cut short)."""
    value = printable(value)
    return repr(value) if len(value) <= 24 else f"{value[:20]!r}... ({len(value)} characters)"
