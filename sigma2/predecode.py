"""The decoded-word format of the compiled engines: one int64 entry per word (docs/isa.md#classes).

The compiled interpreter (``fast.py``) keeps an entry per address in its decode cache
(``decode_cache``), and the block translator (``blocks.py``, ``codegen.py``) reads the same
entries, so both always agree on what a word is: which handler executes it
(``semantics.HANDLERS``, or ``H_ESCAPE``: handed back to Python), where its operand is, and
what it costs. An entry is a pure function of (address, word, memory size), written by
``entry`` (plain Python, compiled inline by numba where the engines call it):

- bits 0-15: the word it was decoded from, bit 16 ``DECODED``: an entry is used only while
  memory still holds that word, so any store into code (STA, IM, a handler, Python) makes the
  next fetch there decode afresh;
- bits 17-32 the static field (``AM_STATIC``: the operand address of a page-zero or P-relative
  word without I and X, or a branch target; ``AM_BASED``: the X2 displacement);
- bits 33-37 the handler, 38-39 the address mode, 40-43 the memory cycles (docs/isa.md#cycles).

``cpu.py``, the reference, decodes with ``isa.decode`` instead, so that the differential tests
hold this format to it.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from sigma2 import alu, isa, semantics

H_ESCAPE, H_RESET_OV, H_RCPY = semantics.H_ESCAPE, semantics.H_RESET_OV, semantics.H_RCPY
AM_STATIC, AM_BASED, AM_GENERAL = range(3)
"""Address modes: the EA is the static field (or there is no operand address); X2 + the field;
computed at execution (P-relative or page zero with I or X, X2-based with I or X)."""
TAG_BITS, DECODED = 0x1FFFF, 0x10000
FIELD_SHIFT, HANDLER_SHIFT, AMODE_SHIFT, COST_SHIFT = 17, 33, 38, 40
KINDS = (isa.KIND_DIRECT, isa.KIND_SHIFT, isa.KIND_MEMORY, isa.KIND_JUMP, isa.KIND_BRANCH,
         isa.KIND_COPY)
K_DIRECT, K_SHIFT, K_MEMORY, K_JUMP, K_BRANCH, K_COPY = range(len(KINDS))
CLASS_KINDS = tuple(KINDS.index(c.kind) for c in isa.CLASSES)
CLASS_CYCLES = tuple(c.cycles for c in isa.CLASSES)
"""isa.py's tables as tuples of ints, indexed by op (numba freezes them as constants)."""


def entry(p, w, n):
    """The entry of word ``w`` at address ``p`` in a memory of ``n`` words."""
    op = w >> 12
    kind, cost = CLASS_KINDS[op], CLASS_CYCLES[op]
    handler, amode, field = op, AM_STATIC, 0
    if kind == K_MEMORY or kind == K_JUMP:
        if w & isa.MODE_I:
            cost += isa.INDIRECT_CYCLES
        if w & (isa.MODE_I | isa.MODE_X) == 0 and (w & isa.MODE_R or w & isa.MODE_S == 0):
            field = alu.direct_base(w, p, 0)
            if kind == K_MEMORY and field >= n:
                handler = H_ESCAPE
        elif w & (isa.MODE_R | isa.MODE_I | isa.MODE_X) == 0:
            amode, field = AM_BASED, w & isa.DISP_MASK
        else:
            amode = AM_GENERAL
    elif kind == K_DIRECT:
        ok = (w & isa.MODE_MASK == 0 and op == isa.OP_RD
              and w & isa.DISP_MASK == isa.DIRECT_RESET_OV)
        handler = H_RESET_OV if ok else H_ESCAPE
    elif kind == K_SHIFT:
        if w & isa.SHIFT_ILLEGAL:
            handler = H_ESCAPE
    elif kind == K_BRANCH:
        field = (p + isa.sext9(w)) & isa.WORD_MASK
    elif (w >> 7) & 0x1F == semantics.RCPY_CODE and not w & isa.COPY_COMPLEMENT:   # COPY
        handler = H_RCPY
    return (w | DECODED | (field << FIELD_SHIFT) | (handler << HANDLER_SHIFT)
            | (amode << AMODE_SHIFT) | (cost << COST_SHIFT))


class Fields(NamedTuple):
    """An entry's fields, for the translator (``unpack``)."""

    word: int
    handler: int      # semantics.HANDLERS or H_ESCAPE
    amode: int        # AM_*
    field: int        # the static address (AM_STATIC), the X2 displacement (AM_BASED)
    cost: int         # memory cycles
    reads: bool       # the handler reads M[EA] (semantics.READS)
    stores: bool      # the handler writes M[EA] (semantics.STORES)


def unpack(e: int) -> Fields:
    """The fields of entry ``e``."""
    handler = (e >> HANDLER_SHIFT) & 31
    return Fields(e & isa.WORD_MASK, handler, (e >> AMODE_SHIFT) & 3,
                  (e >> FIELD_SHIFT) & isa.WORD_MASK, (e >> COST_SHIFT) & 15,
                  handler in semantics.READS, handler in semantics.STORES)


_CACHES: dict[int, np.ndarray] = {}


def decode_cache(memory_words: int) -> np.ndarray:
    """The decode cache for machines of ``memory_words`` (shared: an entry depends only on the
    address, the word and the memory size, and is checked against the word at every fetch)."""
    if memory_words not in _CACHES:
        _CACHES[memory_words] = np.zeros(memory_words, dtype=np.int64)
    return _CACHES[memory_words]
