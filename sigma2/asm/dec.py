"""``DEC`` constants: decimal fractions with an E exponent and a B binary scale (docs/isa.md#dec).

``DEC xEeBn`` assembles round-to-nearest(x · 10^e · 2^(15+n)) as a 16-bit two's-complement word,
ties away from zero [A: dec-ties]; e.g. ``DEC 1E-1B1`` → 199A, ``DEC -03E-2B3`` → E148,
``DEC 233332E-6B2`` → 7777. The arithmetic is exact (fractions), so no float rounding creeps in.
"""
from __future__ import annotations

import re
from fractions import Fraction

_DEC = re.compile(r"([+-]?)([0-9]+\.?[0-9]*|\.[0-9]+)(?:E([+-]?[0-9]+))?(?:B([+-]?[0-9]+))?",
                  re.IGNORECASE)
"""ASCII digits only: ``\\d`` would also take ``'٣'``."""
MAX_LENGTH = 72
"""Bound of a DEC constant's length (a card's statement holds 72 characters)."""


MAX_EXPONENT = 999
"""Bound of the E and B exponents (a larger one cannot give a word, and would take ages)."""


class DecError(ValueError):
    """The text is not a DEC constant, or its value does not fit in a word."""


def dec_word(text: str) -> int:
    """The word a DEC constant assembles to."""
    if len(text) > MAX_LENGTH:
        raise DecError(f"DEC constant of {len(text)} characters (at most {MAX_LENGTH})")
    match = _DEC.fullmatch(text)
    if not match:
        raise DecError(f"bad DEC constant {text!r} (expected [sign]digits[.digits][E±e][B±n])")
    sign, digits, exponent, scale = match.groups()
    exponent, scale = int(exponent or 0), int(scale or 0)
    if max(abs(exponent), abs(scale)) > MAX_EXPONENT:
        raise DecError(f"DEC constant {text!r}: exponent beyond ±{MAX_EXPONENT}")
    value = Fraction(digits) * Fraction(10) ** exponent * Fraction(2) ** (15 + scale)
    magnitude = int(value + Fraction(1, 2))          # ties away from zero
    word = -magnitude if sign == "-" else magnitude
    if not -0x8000 <= word <= 0x7FFF:
        shown = f" ({word} after scaling)" if abs(word) < 10 ** 12 else ""
        raise DecError(f"DEC constant {text!r} does not fit in a word{shown}")
    return word & 0xFFFF
