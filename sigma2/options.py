"""Numbers on the command lines of both packages (``sigma2``, ``kss747``): the one number rule.

Every numeric option takes one of these click types, and only ASCII notation (``sigma2.text``:
click's own ``int`` and ``float`` also take ``'1_0'``, ``'١٠'``, ``' +10 '`` and, for floats,
``'nan'`` and ``'inf'``). Blanks (space, tab) around a value are allowed. A value that is not
a number, or is outside its range, is a usage error (exit status 2) that quotes it, cut short.

- ``Count(low, high)``: a decimal count, digits only (no sign);
- ``Real(low, high)``: decimal notation with an optional sign, point and exponent (``60``,
  ``0.05``, ``1e2``), finite;
- ``parse_address``: a hexadecimal address ``0410``, ``X'0410'`` or ``0x410``, 0..FFFF.
"""
from __future__ import annotations

import math
import re

import click

from sigma2 import text
from sigma2.text import shown

_ADDRESS = re.compile(r"[Xx]'([0-9A-Fa-f]+)'|0[xX]([0-9A-Fa-f]+)|([0-9A-Fa-f]+)")
"""A CLI address: hex ``0410``, ``X'0410'`` or ``0x410``, ASCII digits only (``int(.., 16)``
would also take ``'٤١٠'``, ``'4_10'`` and, after ``upper()``, the ligature ``'ﬀ'``)."""


def parse_address(ctx, param, value):
    """A CLI address (``_ADDRESS``) as an int 0..FFFF; anything else is a usage error."""
    if value is None:
        return None
    match = _ADDRESS.fullmatch(value.strip(text.BLANKS))
    if not match:
        raise click.BadParameter(f"{shown(value)} is not a hexadecimal address")
    digits = next(group for group in match.groups() if group is not None).lstrip("0")
    if len(digits) > 4:
        raise click.BadParameter(f"{shown(value)} is not a 16-bit address")
    return int(digits or "0", 16)


class Count(click.ParamType):
    """A decimal count low..high (``sigma2.text.INTEGER``)."""

    name = "count"

    def __init__(self, low: int, high: int):
        self.low, self.high = low, high

    def convert(self, value, param, ctx):
        if isinstance(value, int) and not isinstance(value, bool):
            return value                       # the default
        value = str(value)
        if not text.is_integer(value):
            self.fail(f"{shown(value)} is not a decimal number (digits 0-9)", param, ctx)
        digits = value.strip(text.BLANKS).lstrip("0") or "0"
        if len(digits) > len(str(self.high)) or not self.low <= int(digits) <= self.high:
            self.fail(f"{shown(value.strip(text.BLANKS))} is not in the range "
                      f"{self.low}..{self.high}", param, ctx)
        return int(digits)


class Real(click.ParamType):
    """A decimal real low..high (``sigma2.text.REAL``); ``unit`` names it in messages."""

    name = "number"

    def __init__(self, low: float, high: float, unit: str = ""):
        self.low, self.high, self.unit = low, high, unit

    def convert(self, value, param, ctx):
        if isinstance(value, float):
            return value                       # the default
        value = str(value)
        if not text.is_real(value):
            self.fail(f"{shown(value)} is not a decimal number (digits 0-9, '.', an "
                      "exponent)", param, ctx)
        number = float(value.strip(text.BLANKS))
        if not (math.isfinite(number) and self.low <= number <= self.high):
            unit = f" {self.unit}" if self.unit else ""
            self.fail(f"{shown(value.strip(text.BLANKS))} is not in the range "
                      f"{self.low:g}..{self.high:g}{unit}", param, ctx)
        return number


class Span(click.ParamType):
    """``T0:T1``: two decimal reals (``Real``'s rule) with low <= T0 < T1 <= high, as a tuple
    (e.g. ``kss747 fly --window 0.5:6``, seconds). Whether the span lies within what a
    command has (a flight's length) is the command's check."""

    name = "T0:T1"

    def __init__(self, low: float, high: float, unit: str = ""):
        self.ends = Real(low, high, unit)

    def convert(self, value, param, ctx):
        if isinstance(value, tuple):
            return value
        first, colon, second = str(value).partition(":")
        if not colon:
            self.fail(f"{shown(value)} is not T0:T1 (two numbers and a colon, e.g. 0.5:6)",
                      param, ctx)
        t0, t1 = (self.ends.convert(v, param, ctx) for v in (first, second))
        if not t1 > t0:
            self.fail(f"{shown(value)}: the end {t1:g} is not after the start {t0:g}", param,
                      ctx)
        return t0, t1
