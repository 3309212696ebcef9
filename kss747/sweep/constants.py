"""The Table 2 constants a sweep patches: the one-word ``DEC`` statements of the sources, by
symbol, and the image with a variant's values stored as their words.

A variant gives the value a symbol's ``DEC`` statement would hold, at that statement's own
binary scale (``DEC xBn`` is x * 2^(15+n), ``sigma2.asm.dec``); the word is assembled by the
assembler's own ``dec_word`` and stored at the symbol's linked address.
"""
from __future__ import annotations

import dataclasses
import functools
import re
from dataclasses import dataclass

from kss747.errors import SpecError
from kss747.harness import KssImage, build_image, source_files
from sigma2.asm import assemble_file
from sigma2.asm.dec import dec_word
from sigma2.isa import signed

_B_SCALE = re.compile(r"B([+-]?\d+)$", re.IGNORECASE)


@dataclass(frozen=True)
class DecConstant:
    """One ``DEC`` word of the listings: ``value = signed(word) / 2^(15 + bits)``."""

    label: str          # the DEC statement's label
    address: int        # linked address
    text: str           # the operand as written (``-03E-2B3``)
    bits: int           # the B scale n
    word: int           # the word as assembled

    def word_of(self, value: float) -> int:
        """The word ``DEC <value>B<bits>`` assembles to (``DecError`` if it does not fit)."""
        return dec_word(f"{float(value)!r}B{self.bits}")

    def value_of(self, word: int) -> float:
        """The value a word holds at this statement's scale."""
        return signed(word) / 2.0 ** (15 + self.bits)


@functools.lru_cache(maxsize=1)
def dec_constants() -> dict[int, DecConstant]:
    """Every one-word ``DEC`` statement of the image's sources, by linked address."""
    image = build_image()
    found = {}
    for assembly in (assemble_file(str(f)) for f in source_files()):
        for st in assembly.statements:
            if st.line.mnemonic.text.upper() != "DEC" or len(st.words) != 1:
                continue
            base = image.sections[st.section.name][0] if st.section.kind == "csect" else 0
            m = _B_SCALE.search(st.line.operand.text)
            found[base + st.loc] = DecConstant(st.line.label.text, base + st.loc,
                                               st.line.operand.text, int(m.group(1)) if m else 0,
                                               st.words[0].word)
    return found


def constant(symbol: str) -> DecConstant:
    """The DEC word ``symbol`` names (its label, or an EQU to it); SpecError otherwise."""
    address = build_image().symbols.get(symbol)
    found = dec_constants().get(address) if address is not None else None
    if found is None:
        what = "no symbol of the image" if address is None else (
            f"at X'{address:04X}', not a DEC constant")
        raise SpecError(f"{symbol}: {what}; constants are the DEC words of the listings "
                        f"({', '.join(sorted(c.label for c in dec_constants().values()))})")
    return found


@functools.lru_cache(maxsize=16)
def patched_image(constants: tuple[tuple[str, float], ...]) -> KssImage:
    """``build_image()`` with each (symbol, value) stored as its DEC word (read-only memory)."""
    image = build_image()
    if not constants:
        return image
    memory = image.memory.copy()
    for symbol, value in constants:
        c = constant(symbol)
        memory[c.address] = c.word_of(value)
    memory.flags.writeable = False
    return dataclasses.replace(image, memory=memory)
