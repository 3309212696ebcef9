"""Operand fields of instructions encoded into words, with the 1975 address-mode choice.

Memory reference ``[*]address[,x[,b]]`` (docs/isa.md#mode-choice). Without a b tag the assembler
picks the first mode that reaches the address:
1. page zero (R=0 S=0) for an absolute address ≤ X'FF', even when P-relative would reach;
2. P-relative (R=1) when the address and ``$`` are in the same section (both relocatable, or
   both absolute) and the distance is −256..+255;
3. base-relative (S=1) when ``BASE`` is in effect and the address is 0..255 past it;
4. otherwise, unless ``*`` was written, indirectly through the program's own ``ADRL`` word
   holding that address (the nearest one that itself reaches by 1-3) — no ``*`` in the source.
Nothing reaching is a located error. An explicit b tag (``a,,1``, ``a,1,1``) means S=1 with the
displacement ``a`` (0..255). ``,1`` sets bit 6 (post-index by X1).
"""
from __future__ import annotations

from typing import Callable, Mapping, NamedTuple

from sigma2 import isa

from .expressions import Value
from .lexer import Field, Token, split_commas, tokenize


class Context(NamedTuple):
    """What an encoder needs to know about the statement being assembled."""

    here: Value                                # this line's address ($)
    base: Value | None                         # what B holds (BASE), None if unknown
    adrls: Mapping[Value, list[Value]]         # value -> locations of this module's ADRL words
    evaluate: Callable[[list[Token], int], Value]   # tokens, end column → value (may raise)
    lookup: Callable[[str], Value | None]           # symbol → value, or None if undefined
    error: Callable[[int, str], None]          # raise a located error


def distance(target: Value, origin: Value) -> int | None:
    """Signed target − origin (mod 2^16), or None when it is not known at assembly time."""
    if not target.same_base(origin):
        return None
    return ((target.offset - origin.offset + 0x8000) & isa.WORD_MASK) - 0x8000


def _reach(target: Value, ctx: Context) -> int | None:
    """Mode bits R/S and displacement reaching ``target`` directly (rules 1-3), or None."""
    if target.absolute and 0 <= target.offset & isa.WORD_MASK < isa.PAGE_ZERO_SIZE:
        return target.offset & 0xFF
    rel = distance(target, ctx.here)
    if rel is not None and isa.REL_MIN <= rel <= isa.REL_MAX:
        return isa.MODE_R | (rel & isa.REL_MASK)
    if ctx.base is not None:
        disp = distance(target, ctx.base)
        if disp is not None and 0 <= disp < isa.PAGE_ZERO_SIZE:
            return isa.MODE_S | disp
    return None


def _describe(value: Value, tokens: list[Token]) -> str:
    """The operand as written, and what it evaluated to."""
    text = "".join(t.text for t in tokens)
    if value.external:
        return f"{text} (external)"
    if len(tokens) == 1 and tokens[0].kind in ("hex", "number"):
        return text
    where = f" in section {value.section}" if value.section else ""
    return f"{text} (X'{value.offset & isa.WORD_MASK:04X}'{where})"


def _tag(part: tuple[list[Token], int], ctx: Context, what: str) -> int:
    tokens, column = part
    if not tokens:
        return 0
    value = ctx.evaluate(tokens, column)
    if not value.absolute or value.offset != 1:
        ctx.error(column, f"{what} tag must be 1")
    return 1


def encode_memory(bits: int, field: Field, ctx: Context) -> int:
    """A memory-reference word (classes LDA ... IM, B, RD/WD) from ``[*]a[,x[,b]]``."""
    tokens = tokenize(field, ctx.error)
    indirect = bool(tokens) and tokens[0].kind == "op" and tokens[0].text == "*"
    parts = split_commas(tokens[indirect:], field)
    if len(parts) > 3:
        ctx.error(parts[3][1], "too many operand sub-fields (address,index,base)")
    address_tokens, column = parts[0]
    column += indirect
    target = ctx.evaluate(address_tokens, column)
    index = _tag(parts[1], ctx, "index") if len(parts) > 1 else 0
    based = _tag(parts[2], ctx, "base") if len(parts) > 2 else 0
    word = bits | (isa.MODE_I if indirect else 0) | (isa.MODE_X if index else 0)
    if based:
        if not target.absolute or not 0 <= target.offset <= isa.DISP_MASK:
            ctx.error(column, "a base-relative displacement must be absolute, 0..255")
        return word | isa.MODE_S | target.offset
    direct = _reach(target, ctx)
    if direct is not None:
        return word | direct
    if indirect:
        ctx.error(column, f"{_describe(target, address_tokens)} is out of reach for an indirect "
                          "reference (not in page zero, P-relative range or the base window)")
    via = [(abs(distance(loc, ctx.here) or 0), loc) for loc in ctx.adrls.get(target, ())]
    for _, loc in sorted(via, key=lambda pair: pair[0]):
        reach = _reach(loc, ctx)
        if reach is not None:
            return word | isa.MODE_I | reach
    if via:
        ctx.error(column, f"the ADRL word for {_describe(target, address_tokens)} is out of reach "
                          "of this line")
    ctx.error(column, f"{_describe(target, address_tokens)} is out of reach (not in page zero, "
                      "P-relative range or the base window) and the program has no ADRL word "
                      "for it")


def encode_branch(bits: int, field: Field, ctx: Context) -> int:
    """A conditional branch: the target must be P-relative, −256..+255."""
    tokens = tokenize(field, ctx.error)
    target = ctx.evaluate(tokens, field.column)
    rel = distance(target, ctx.here)
    if rel is None:
        ctx.error(field.column, f"branch target {_describe(target, tokens)} is not in this "
                                "section")
    if not isa.REL_MIN <= rel <= isa.REL_MAX:
        ctx.error(field.column, f"branch target is {rel:+d} words away (reach −256..+255)")
    return bits | (rel & isa.REL_MASK)


def _register(part: tuple[list[Token], int], ctx: Context) -> int:
    tokens, column = part
    if len(tokens) == 1 and tokens[0].kind == "name":
        name = tokens[0].text
        if ctx.lookup(name) is None:
            try:
                return isa.register_number(name)
            except ValueError:
                pass          # not a register name: evaluated (and reported) below
    value = ctx.evaluate(tokens, column)
    if not value.absolute or not 0 <= value.offset <= 7:
        ctx.error(column, "register expected (Z P L T X B E A or 0-7)")
    return value.offset


def encode_copy(bits: int, field: Field, ctx: Context) -> int:
    """A COPY ``[*]source,destination`` (``*`` complements the source)."""
    tokens = tokenize(field, ctx.error)
    parts = split_commas(tokens, field)
    if len(parts) != 2:
        ctx.error(field.column, "COPY needs two registers: source,destination")
    (src_tokens, src_column), dst = parts
    complement = bool(src_tokens) and src_tokens[0].kind == "op" and src_tokens[0].text == "*"
    src = _register((src_tokens[complement:], src_column + complement), ctx)
    return bits | (_register(dst, ctx) << 4) | (complement << 3) | src


def encode_shift(bits: int, field: Field, ctx: Context) -> int:
    """A shift ``count[,x[,b]]``: count 0..31, the tags add X1 / X2 to it."""
    tokens = tokenize(field, ctx.error)
    parts = split_commas(tokens, field)
    if len(parts) > 3:
        ctx.error(parts[3][1], "too many operand sub-fields (count,index,base)")
    count = ctx.evaluate(*parts[0])
    if not count.absolute or not 0 <= count.offset <= isa.SHIFT_COUNT_MASK:
        ctx.error(parts[0][1], "shift count must be absolute, 0..31")
    index = _tag(parts[1], ctx, "index") if len(parts) > 1 else 0
    based = _tag(parts[2], ctx, "base") if len(parts) > 2 else 0
    return bits | (isa.SHIFT_X if index else 0) | (isa.SHIFT_B if based else 0) | count.offset


def encode_smp(bits: int, field: Field, ctx: Context) -> int:
    """``SMP register,count`` (docs/isa.md#smp): count 0..7; ``SMP Z,0`` would be ``RD X'80'``."""
    tokens = tokenize(field, ctx.error)
    parts = split_commas(tokens, field)
    if len(parts) != 2:
        ctx.error(field.column, "SMP needs a register and a count: register,count")
    register = _register(parts[0], ctx)
    count = ctx.evaluate(*parts[1])
    if not count.absolute or not 0 <= count.offset <= 7:
        ctx.error(parts[1][1], "SMP count must be absolute, 0..7")
    if register == count.offset == 0:
        ctx.error(field.column, "SMP Z,0 is not an SMP word (it is RD X'80')")
    return isa.smp_word(register, count.offset) | bits


ENCODERS = {"memory": encode_memory, "branch": encode_branch, "copy": encode_copy,
            "shift": encode_shift, "smp": encode_smp}
