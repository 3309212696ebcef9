"""Basic blocks of the code in a memory: what the translator (``translate.py``) compiles.

From the frame's start address, ``discover`` follows the code the way the machine can run it
(fall-through, branch targets, static jump targets, the word a jump through a static pointer
finds there now, and the word after every jump, where a call returns) and cuts it into basic
blocks. A block is a run of consecutive addresses that:

- starts at a leader (the start, the frame's end address, a target, a word after a jump, the
  first word of an address range, the word after an instruction the compiled loop hands back);
- lies in one address range (``slot_of``), so that its counts go to one range;
- ends at a jump, a branch or a ``COPY`` into P, or after ``MAX_WORDS`` words;
- holds no instruction the compiled loop hands back to Python (``predecode.H_ESCAPE``), no
  word that a reachable store writes at a static address (``store_targets``: a variable kept among
  the code, as the 1975 programs keep theirs after their returns, whose value decodes as some
  instruction and would otherwise be compiled, found changed and compiled again, frame after
  frame), and no word of ``volatile`` (rewritten under an earlier translation: self-modifying
  code, which runs interpreted rather than be compiled anew each time it changes).

Everything here is decided by each word's ``predecode.entry``, the interpreter's own, so blocks
and the interpreter always agree on what a word is. Discovery only decides what is worth compiling:
the walk stops at two words in a row that the loop hands back (data, most likely), and code
it misses still runs, interpreted.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from sigma2 import alu, isa, jit, predecode
from sigma2.predecode import H_ESCAPE, H_RCPY, Fields

MEMORY = isa.MEMORY_WORDS
MAX_WORDS = 128
"""Words in a block at most: LLVM's code generation time grows with the square of a basic
block's length (a straight run of 4,000 words took 23 s to compile whole, 6 s cut into blocks
of 64 to 256; data walked as code makes such runs)."""
jit.StampedLocator.register(__file__, *jit.KERNEL_MODULES)      # _entries inlines entry


@njit(cache=True)
def _entries(mem):
    """``predecode.entry`` of every word of a 64K memory."""
    out = np.empty(mem.shape[0], dtype=np.int64)
    for q in range(mem.shape[0]):
        out[q] = predecode.entry(q, np.int64(mem[q]), mem.shape[0])
    return out


class Code:
    """The words of a 64K memory as the compiled loop decodes them."""

    def __init__(self, mem: np.ndarray):
        self.mem = mem
        self.entries = _entries(mem)

    def __getitem__(self, q: int) -> Fields:
        return predecode.unpack(int(self.entries[q]))


def transfers(d: Fields) -> bool:
    """A jump, a branch or a COPY into P: P is not P + 1 after it."""
    if d.handler in (isa.OP_B, isa.OP_BC):
        return True
    return d.handler in (isa.OP_COPY, H_RCPY) and (d.word >> 4) & 7 == isa.P


def static_target(d: Fields) -> int | None:
    """Where a jump with a static address goes (None: computed at run time)."""
    if d.handler == isa.OP_B and d.amode == predecode.AM_STATIC:
        return d.field
    return None


def store_targets(reach: dict[int, Fields]) -> frozenset[int]:
    """The addresses that the stores among ``reach`` (STA, IM) write at a static address
    (``predecode.AM_STATIC``: page zero or P-relative, without I and X)."""
    return frozenset(d.field for d in reach.values()
                     if d.stores and d.amode == predecode.AM_STATIC)


def _targets(code: Code, q: int, d: Fields) -> tuple[int, ...]:
    """Where the code may go on after the transfer at ``q``: a branch's or static jump's
    target, the word a jump through a static pointer finds there now (a guess: a computed jump
    looks its block up at run time), and ``q + 1`` (where a call returns)."""
    after = (q + 1,) if q + 1 < MEMORY else ()
    if d.handler == isa.OP_BC:
        return (d.field,) + after
    target = static_target(d)
    if target is not None:
        return (target,) + after
    w = d.word
    if d.handler == isa.OP_B and not w & isa.MODE_X and (w & isa.MODE_R or not w & isa.MODE_S):
        return (int(code.mem[alu.direct_base(w, q, 0)]),) + after
    return after


def discover(code: Code, start: int, until: int, slot_of: np.ndarray,
             volatile: frozenset[int] = frozenset()) -> list[list[int]]:
    """The basic blocks (lists of consecutive addresses) of the code reachable from ``start``;
    ``until`` is the frame's end address (always a leader); ``volatile``: addresses left out
    of every block (the walk goes on past them)."""
    leaders = {start, until}
    reach: dict[int, Fields] = {}
    work = [start]
    while work:
        q = work.pop()
        while q not in reach and q < MEMORY:
            d = reach[q] = code[q]
            if q in volatile:
                leaders.add(q + 1)
            elif d.handler == H_ESCAPE:
                before = reach.get(q - 1)
                if before is not None and before.handler == H_ESCAPE:
                    break               # two in a row: data, most likely (zeroed memory)
                leaders.add(q + 1)
            elif transfers(d):
                targets = _targets(code, q, d)
                leaders.update(targets)
                work.extend(targets)
                break
            if q + 1 < MEMORY and slot_of[q + 1] != slot_of[q]:
                leaders.add(q + 1)
            q += 1
    left_out = volatile | store_targets(reach)      # a gap: the next word starts a block
    blocks: list[list[int]] = []
    block: list[int] = []
    for q in sorted(reach):
        d = reach[q]
        if block and (q in leaders or q != block[-1] + 1 or len(block) == MAX_WORDS):
            blocks.append(block)
            block = []
        if d.handler == H_ESCAPE or q in left_out:
            continue
        block.append(q)
        if transfers(d):
            blocks.append(block)
            block = []
    if block:
        blocks.append(block)
    return blocks
