"""The image's DEC constants, one home for reading, patching and reporting them.

- read: ``program_constants`` (the words of ``CONSTANTS`` as fractions, word / 32768, and the
  hold count ``HOLD_WORD``, as the as-programmed model takes them); ``dec_constants`` /
  ``constant`` (every one-word ``DEC`` statement of the sources with its B scale: ``DEC xBn``
  is x * 2^(15+n), ``sigma2.asm.dec``);
- patch: ``patched_image`` (a variant's values stored as the words the assembler's own
  ``dec_word`` makes of them, at each statement's own scale: ``kss747 sweep``);
- report: ``table2_values`` (Table 2 as printed) and ``table2_constants`` (Table 2's nominal
  values at each word's scale).
"""
from __future__ import annotations

import dataclasses
import functools
import json
import math
import re
from dataclasses import dataclass
from importlib import resources
from typing import Mapping

import numpy as np

from kss747.errors import Kss747Error, SpecError
from kss747.image import KssImage, build_image, source_files
from kss747.variables import WORD_STEPS, signed_words
from sigma2 import isa
from sigma2.asm import assemble_file
from sigma2.asm.dec import dec_word

CONSTANTS = (
    "KXU1", "KYV1", "KZW1", "KUBBD", "KVBBD", "KWBBD1", "KWBBD2", "KUBC", "KVBC", "KWBC",
    "KX11", "KP1", "KP2", "KP13", "KP14", "KP15", "KP16", "KY10", "KY11", "KR12", "KR14",
    "KR15", "KR16", "KR28", "KJ1", "KJ2", "KX1", "KY1", "KZ2", "KP3", "KP4", "KR1", "KR2",
    "KR3", "KR4", "KJ3", "KJ4", "KR13", "KR17", "KR18", "KP17", "KP18", "KX12", "KX13",
    "KY12", "KY13", "KZ3", "KZ4", "KX16", "KX17", "KP20", "KP25", "KR24", "KJ9", "KY16",
    "KY17", "KP24", "KR23", "KJ11", "KP19", "KR19", "KJ5", "KR20", "KJ6", "KX14", "KX15",
    "KX18", "KX19", "KY14", "KY15", "KY18", "KY19", "KZ5", "KZ6", "KZ8", "KZ9",
)
"""Every DEC constant the two programs multiply by, by the name the listing uses at the MUL."""
HOLD_WORD = "20ITERS"
"""DATA -20 (Part 1 line 374): the hold counter's start value."""


class ConstantsError(Kss747Error):
    """The image lacks a constant, or a word is not Table 2's value at any B scale."""


def _table2_text() -> dict:
    return json.loads(resources.files("kss747").joinpath("data/table2.json").read_text())


def table2_values() -> dict[str, float]:
    """Table 2's program values as printed (decimal commas read as points); shifts omitted."""
    out = {}
    for name, (_si, program) in _table2_text()["parameters"].items():
        try:
            out[name] = float(program.replace(",", "."))
        except ValueError:
            continue                     # '0,5 (shift)', '2,0 (shift)': realised by a shift
    return out


def program_constants(memory: np.ndarray, symbols: Mapping[str, int]) -> dict[str, float]:
    """The DEC words of the image as fractions (word / 32768), by the listing's names."""
    missing = [n for n in CONSTANTS + (HOLD_WORD,) if n not in symbols]
    if missing:
        raise ConstantsError(f"the image has no symbol {', '.join(missing)}")
    k = {n: float(signed_words(memory[symbols[n]])) / WORD_STEPS for n in CONSTANTS}
    k[HOLD_WORD] = float(signed_words(memory[symbols[HOLD_WORD]]))
    return k


def table2_constants(memory: np.ndarray, symbols: Mapping[str, int]) -> dict[str, float]:
    """Table 2's nominal program values at the scale of each DEC word that holds them.

    A word holds ``v * 2**(15+n)`` for its ``DEC vBn``; n is found from the word and v (it must
    be an integer: the test of Table 2 against the words), so the nominal constant is ``v * 2**n``
    in fraction units. KX1 is printed as the effective -0.12 and comes out at n = 1 that way.
    """
    words = program_constants(memory, symbols)
    table = table2_values()
    out = dict(words)
    for name in CONSTANTS:
        if name not in table:
            raise ConstantsError(f"Table 2 has no program value for {name}")
        v, w = table[name], words[name]
        n = math.log2(w / v)
        if abs(n - round(n)) > 0.01:
            raise ConstantsError(f"{name}: word {w * 32768:.0f} is not Table 2's {v} at any "
                                 f"B scale (2**{n:.3f})")
        out[name] = v * 2.0 ** round(n)
    return out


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
        return isa.signed(word) / 2.0 ** (15 + self.bits)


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
