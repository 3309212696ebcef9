"""Source lines of the 1975 dialect split into fields, and operand fields split into tokens.

A line is ``[label] mnemonic [operand] [comment]``: a label starts in column 1, fields are
separated by blanks or tabs, the operand field contains no blank (except inside ``'..'``), and
whatever follows it is comment. ``*`` in column 1 makes the whole line a comment. Columns are
1-based character positions, used to locate errors.
"""
from __future__ import annotations

import re
from typing import NamedTuple

SYMBOL_CHARS = "A-Za-z0-9$@#:_&"
"""Characters of a symbol: letters, digits and the specials of the Extended Symbol set; ``&`` is
one because the listing names a mask ``BIT4&8``."""
SIGNIFICANT = 8
"""Symbols have 8 significant characters (docs/isa.md#symbols-8: ``B TRANSFORM`` resolves
``TRANSFOR``)."""

MAX_NUMBER = 0xFFFF
"""The largest decimal number in an operand (as ``X'FFFF'`` is the largest hex one)."""

_NAME = re.compile(f"[{SYMBOL_CHARS}]+")
_DECIMAL = re.compile("[0-9]+")
_HEX = re.compile(r"[Xx]'([^']*)'")
_BLANK = " \t"


class Field(NamedTuple):
    text: str
    column: int   # 1-based column of the first character (0 when the field is absent)


class Line(NamedTuple):
    """One source line, split into its fields (``comment_only`` for ``*`` lines and blank ones)."""

    label: Field
    mnemonic: Field
    operand: Field
    comment: Field
    comment_only: bool

    @property
    def op(self) -> str:
        """The mnemonic as the tables name it (``ascii_upper``)."""
        return ascii_upper(self.mnemonic.text)


def ascii_upper(text: str) -> str:
    """Upper case for ASCII text only: Python maps ``'ſ'`` to ``'S'`` and ``'ı'`` to ``'I'``,
    which would make ``ſTA`` an STA; non-ASCII text stays as it is (and matches nothing)."""
    return text.upper() if text.isascii() else text


_ABSENT = Field("", 0)


def _skip_blanks(text: str, i: int) -> int:
    while i < len(text) and text[i] in _BLANK:
        i += 1
    return i


def _word_end(text: str, i: int) -> int:
    """End of a blank-delimited field starting at i; blanks inside ``'..'`` do not end it."""
    quoted = False
    while i < len(text) and (quoted or text[i] not in _BLANK):
        quoted ^= text[i] == "'"
        i += 1
    return i


def split_line(text: str, takes_operand) -> Line:
    """Split ``text`` into fields; ``takes_operand(MNEMONIC)`` says whether an operand follows."""
    text = text.rstrip("\r\n")
    if not text.strip() or text.startswith("*"):
        return Line(_ABSENT, _ABSENT, _ABSENT, Field(text, 1), True)
    label = _ABSENT
    i = 0
    if text[0] not in _BLANK:
        end = _word_end(text, 0)
        label, i = Field(text[:end], 1), end
    i = _skip_blanks(text, i)
    if i >= len(text):
        return Line(label, _ABSENT, _ABSENT, _ABSENT, False)
    end = _word_end(text, i)
    mnemonic, i = Field(text[i:end], i + 1), _skip_blanks(text, end)
    operand = _ABSENT
    if i < len(text) and takes_operand(ascii_upper(mnemonic.text)):
        end = _word_end(text, i)
        operand, i = Field(text[i:end], i + 1), _skip_blanks(text, end)
    comment = Field(text[i:], i + 1) if i < len(text) else _ABSENT
    return Line(label, mnemonic, operand, comment, False)


class Token(NamedTuple):
    kind: str     # "name", "number", "hex", "here" ($), "op" (+ - * ( )), "comma"
    text: str
    value: int    # the number's value for "number" / "hex"
    column: int


def tokenize(field: Field, error) -> list[Token]:
    """Tokens of an operand field; ``error(column, message)`` raises a located error."""
    tokens, text, i = [], field.text, 0
    while i < len(text):
        column = field.column + i
        hex_match = _HEX.match(text, i) if text[i] in "Xx" else None
        if hex_match:
            digits = hex_match.group(1)
            if not re.fullmatch(r"[0-9A-Fa-f]{1,4}", digits):
                error(column, f"bad hexadecimal constant {hex_match.group(0)!r} "
                              "(1 to 4 hex digits)")
            tokens.append(Token("hex", hex_match.group(0), int(digits, 16), column))
            i = hex_match.end()
            continue
        name = _NAME.match(text, i)
        if name:
            word = name.group(0)
            if word == "$":
                tokens.append(Token("here", word, 0, column))
            elif is_decimal(word):
                digits = word.lstrip("0") or "0"
                if len(digits) > len(str(MAX_NUMBER)) or int(digits) > MAX_NUMBER:
                    error(column, f"number {_shown(word)} does not fit in a word (at most "
                          f"{MAX_NUMBER})")
                tokens.append(Token("number", word, int(digits), column))
            else:
                tokens.append(Token("name", word, 0, column))
            i = name.end()
        elif text[i] in "+-*()":
            tokens.append(Token("op", text[i], 0, column))
            i += 1
        elif text[i] == ",":
            tokens.append(Token("comma", ",", 0, column))
            i += 1
        else:
            error(column, f"unexpected character {text[i]!r} in operand")
    return tokens


def is_decimal(text: str) -> bool:
    """True for ASCII decimal digits only (``str.isdigit`` also accepts ``'²'`` and ``'٣'``)."""
    return _DECIMAL.fullmatch(text) is not None


def _shown(text: str) -> str:
    return text if len(text) <= 12 else f"{text[:10]}... ({len(text)} digits)"


def split_commas(tokens: list[Token], field: Field) -> list[tuple[list[Token], int]]:
    """Operand sub-fields separated by top-level commas, each with its starting column."""
    parts, current, column, depth = [], [], field.column, 0
    for tok in tokens:
        if tok.kind == "comma" and depth == 0:
            parts.append((current, column))
            current, column = [], tok.column + 1
            continue
        if tok.text == "(":
            depth += 1
        elif tok.text == ")":
            depth -= 1
        current.append(tok)
    parts.append((current, column))
    return parts


def symbol_key(name: str) -> str:
    """The symbol a name denotes: its first 8 characters."""
    return name[:SIGNIFICANT]
