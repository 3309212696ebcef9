"""The linked KSS B-747 image and the frame protocol: an open API for any Sigma 2.
(``kss747.harness`` re-exports all of it.)

``build_image()`` assembles every source shipped in the package (``asm/*.asm``: the 1975
MAINMN1, MAINMN2 and motion X-REF block; ``asm/reconstructed/*.asm``: our EXT. X-REF, FLIGHT
INT. X-REF, the LOOKY sine/cosine routines and the executive) with ``sigma2.asm``, links them
at ``PLACEMENTS`` exactly as ``sigma2 link`` does, and returns a frozen ``KssImage``:

- ``memory``: uint16[65536], read-only: the image before frame 0 (unlinked words are 0);
- ``symbols``: name -> address/value of every symbol of every module and X-REF file (labels,
  EQUs, DEFs; relocatable ones at their linked address). A name that several modules define
  with different values (only ``BIT4&8``: MAINMN1's and MAINMN2's own DATA X'0880') has no bare
  entry; it is there once per definer as ``MODULE.NAME`` (``MAINMN1.BIT4&8``);
- ``sections``: CSECT name -> (first, last) address: MAINMN1, MAINMN2, LOOKY, EXEC;
- ``entry``: the executive's entry (``FRAME_START``).

The frame protocol (asm/reconstructed/EXEC.asm): before each frame write the input words (and
ACTFLG04, DISOP075), set P = ``FRAME_START`` and run until P = ``FRAME_END``. The other registers
and indicators carry over from the previous frame (all zero before frame 0); the results do not
depend on them. ``FRAME_START`` and ``FRAME_END`` are module attributes computed from the link's
symbols (EXEC, FRAMEEND) on first use.

The sources are package data (``kss747/asm`` is the repository's ``asm/`` directory), so this
works from an installed wheel and from any working directory. The image is built once per
process (``functools.lru_cache``). Assembly or link errors raise ``ImageBuildError`` with every
located message.
"""
from __future__ import annotations

import functools
import tempfile
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Mapping

import numpy as np

from kss747 import checks
from kss747 import variables as V
from kss747.errors import ImageBuildError
from sigma2 import isa
from sigma2.asm import assemble_file
from sigma2.asm.linker import link
from sigma2.asm.objfile import object_text, read_object
from sigma2.asm.symbols import ORIGIN_EXTERNAL
from sigma2.errors import ArgumentError, ArgumentTypeError

__all__ = ["ASM_DIR",
           "FRAME_END", "FRAME_START",                    # noqa: F822 (module __getattr__)
           "KssImage", "PLACEMENTS", "build_image",
           "link_sources", "source_files", "symbol_addresses"]

ASM_DIR = Path(__file__).resolve().parent / "asm"
"""The assembly sources shipped with the package (the repository's ``asm/``)."""
PLACEMENTS = MappingProxyType({"MAINMN1": 0x2000, "MAINMN2": 0x2400, "LOOKY": 0x2800,
                               "EXEC": 0x3000, "MOTOUT": 0x3100})
"""Load address of each CSECT: clear of the page-zero cells, the flight variables (0800-08FF),
ACTFLG04 (0FE0) and the X-REF block (10A8-10D6)."""


@dataclass(frozen=True)
class KssImage:
    """The linked image before frame 0 (see the module docstring)."""

    memory: np.ndarray                          # uint16[65536], read-only
    symbols: Mapping[str, int]                  # name -> address / value
    sections: Mapping[str, tuple[int, int]]     # CSECT -> (first, last) address
    entry: int                                  # FRAME_START
    sources: tuple[str, ...]                    # the assembled files, in link order


def source_files(asm_dir: Path = ASM_DIR) -> list[Path]:
    """``asm/*.asm`` then ``asm/reconstructed/*.asm``, each sorted by name."""
    asm_dir = Path(checks.path(asm_dir, "asm_dir"))
    files = sorted(asm_dir.glob("*.asm")) + sorted((asm_dir / "reconstructed").glob("*.asm"))
    if not files:
        raise ImageBuildError(f"no assembly sources under {asm_dir}", [])
    return files


def _symbol_table(assemblies, bases: Mapping[str, int]) -> dict[str, int]:
    """Every non-external symbol at its linked value; conflicting names qualified."""
    found: dict[str, dict[int, list[str]]] = {}
    for a in assemblies:
        for name, s in a.symbols.items():
            if s.origin == ORIGIN_EXTERNAL:
                continue
            base = bases[s.value.section] if s.value.section else 0
            found.setdefault(name, {}).setdefault((base + s.value.offset) & isa.WORD_MASK,
                                                  []).append(a.name)
    table: dict[str, int] = {}
    for name, values in found.items():
        if len(values) == 1:
            table[name] = next(iter(values))
            continue
        for value, modules in values.items():
            for module in modules:
                table[f"{module}.{name}"] = value
    return table


def link_sources(files: list[Path], placements: Mapping[str, int] = PLACEMENTS) -> KssImage:
    """Assemble ``files`` (one module each, X-REF files named by their ``*#XREF`` lines) and link
    them at ``placements``; ``ImageBuildError`` on any assembly or link error. ``files``: a
    list of paths; ``placements``: CSECT -> address (``kss747.checks``)."""
    files = [checks.path(f, f"files[{i}]")
             for i, f in enumerate(checks.sequence(files, "files", "paths"))]
    placements = checks.mapping(placements, "placements", "of CSECT -> address")
    assemblies = [assemble_file(str(f)) for f in files]
    errors = [e for a in assemblies for e in a.errors]
    if errors:
        raise ImageBuildError("the KSS sources do not assemble", errors)
    with tempfile.TemporaryDirectory() as tmp:      # the same object-file path as the CLI
        obj = Path(tmp) / "kss.obj"
        obj.write_text(object_text(assemblies), encoding="utf-8")
        modules = read_object(str(obj))
    try:
        image = link(modules, dict(placements), isa.MEMORY_WORDS)
    except (ArgumentError, ArgumentTypeError) as e:
        raise ImageBuildError("the KSS placements do not fit the sources", [e]) from None
    if image.errors or image.warnings:
        raise ImageBuildError("the KSS image does not link cleanly",
                              image.errors + image.warnings)
    if image.entry is None:
        raise ImageBuildError("no module names an entry (END label)", [])
    memory = np.zeros(isa.MEMORY_WORDS, dtype=np.uint16)
    for address, word in image.words.items():
        memory[address] = word
    memory.flags.writeable = False
    sizes = {s.name: s.size for m in modules for s in m.sections if s.kind == "csect"}
    sections = {name: (base, base + sizes[name] - 1) for name, base in image.bases.items()}
    return KssImage(memory, MappingProxyType(_symbol_table(assemblies, image.bases)),
                    MappingProxyType(sections), image.entry, tuple(str(f) for f in files))


@functools.lru_cache(maxsize=1)
def build_image() -> KssImage:
    """The KSS image from the package's sources, built once per process."""
    return link_sources(source_files())


def frame_addresses() -> dict[str, int]:
    """{"FRAME_START": the executive's entry, "FRAME_END": its frame-end word}, from the link."""
    symbols = build_image().symbols
    return {"FRAME_START": symbols["EXEC"], "FRAME_END": symbols["FRAMEEND"]}


def __getattr__(name: str) -> int:
    """``FRAME_START`` / ``FRAME_END``: the executive's entry and frame-end word, from the link."""
    if name in ("FRAME_START", "FRAME_END"):
        return frame_addresses()[name]
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def symbol_addresses(symbols, image: KssImage | None = None) -> np.ndarray:
    """int64[n]: the linked address of each of ``symbols`` (``variables.symbol_address``) in
    ``image`` (default ``build_image()``)."""
    image = image or build_image()
    return np.array([V.symbol_address(s, image.symbols) for s in symbols], dtype=np.int64)
