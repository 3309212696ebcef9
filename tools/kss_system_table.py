"""The generated tables of ``docs/kss-system.md``: the link, the discretes and the variables.

Each table is printed from the code it describes, never typed: the sections and frame addresses
from the linked image (``kss747.harness.build_image``), the discretes from
``kss747.variables.DISCRETE_WORDS``, and one row per variable of ``kss747.variables`` (in its
order) with its address from the link, the source file that defines the symbol, role, unit,
scale S, one LSB and kind. In the page each table sits between the lines
``<!-- BEGIN kss_system_table.py NAME -->`` and ``<!-- END kss_system_table.py NAME -->``.

    python tools/kss_system_table.py            # print the three tables
    python tools/kss_system_table.py --check    # exit 1 if the page's tables differ
    python tools/kss_system_table.py --write    # rewrite the tables in the page
"""
from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

from kss747 import harness
from kss747 import variables as V
from sigma2.asm import assemble_file
from sigma2.asm.symbols import ORIGIN_EQU, ORIGIN_LABEL

ROOT = Path(__file__).resolve().parent.parent
PAGE = ROOT / "docs" / "kss-system.md"
BLOCKS = ("link", "discretes", "variables")
"""The generated tables, in page order."""


def _marker(edge: str, name: str) -> str:
    return f"<!-- {edge} kss_system_table.py {name} -->"


def definers(image: harness.KssImage) -> dict[str, str]:
    """symbol -> the source file (relative to the repository's ``asm/`` parent) whose label or
    EQU defines it, for every symbol of the image's sources."""
    found: dict[str, str] = {}
    for source in image.sources:
        for name, symbol in assemble_file(source).symbols.items():
            if symbol.origin in (ORIGIN_LABEL, ORIGIN_EQU):
                found.setdefault(name, _relative(symbol.file))
    return found


def _relative(file: str) -> str:
    """``asm/...`` for a file of the package's sources (``kss747/asm`` is ``asm/``)."""
    path = Path(file).resolve()
    return "asm/" + path.relative_to(harness.ASM_DIR.resolve()).as_posix()


def _section_of(address: int, image: harness.KssImage) -> str | None:
    for name, (first, last) in image.sections.items():
        if first <= address <= last:
            return name
    return None


def link_table(image: harness.KssImage) -> str:
    """The CSECTs as linked and the two frame addresses."""
    rows = ["| CSECT | first | last | words | source |", "|---|---|---|---|---|"]
    sources = definers(image)
    for name, (first, last) in image.sections.items():
        rows.append(f"| {name} | {first:04X} | {last:04X} | {last - first + 1} | "
                    f"`{sources.get(name, '?')}` |")
    rows += ["", f"`FRAME_START` = {image.symbols['EXEC']:04X} (the label EXEC), "
                 f"`FRAME_END` = {image.symbols['FRAMEEND']:04X} (the label FRAMEEND)."]
    return "\n".join(rows)


def discretes_table() -> str:
    """Each discrete of a scenario and the words the harness writes for it."""
    rows = ["| discrete | word | written when true | written when false |",
            "|---|---|---|---|"]
    for name, (symbol, on, off) in V.DISCRETE_WORDS.items():
        rows.append(f"| `{name}` | {symbol} | {on:04X} | {off:04X} |")
    return "\n".join(rows)


def variables_table(image: harness.KssImage) -> str:
    """One row per variable of ``kss747.variables``, in its order."""
    rows = ["| symbol | role | address | defined in | unit | scale S | LSB | kind | description |",
            "|---|---|---|---|---|---|---|---|---|"]
    sources = definers(image)
    for v in V.VARIABLES.values():
        address = V.symbol_address(v.symbol, image.symbols)
        section = _section_of(address, image)
        where = f"{address:04X}" + (f" ({section}+{address - image.sections[section][0]:04X})"
                                    if section else "")
        scale = f"{v.scale:g}" if v.kind in ("fraction", "low") else "-"
        lsb = f"{v.lsb:.4g}" if v.kind in ("fraction", "low") else "1"
        text = v.description + (f" **Note:** {v.note}." if v.note else "")
        rows.append(f"| {v.symbol} | {v.role} | {where} | `{sources.get(v.symbol, '?')}` | "
                    f"{v.unit} | {scale} | {lsb} | {v.kind} | {text.replace('|', '/')} |")
    return "\n".join(rows)


def tables() -> dict[str, str]:
    """{block name: its Markdown table}, from today's code."""
    image = harness.build_image()
    return {"link": link_table(image), "discretes": discretes_table(),
            "variables": variables_table(image)}


def _block_pattern(name: str) -> re.Pattern:
    """A block: its BEGIN line, the table's lines (none when empty), its END line."""
    return re.compile(re.escape(_marker("BEGIN", name)) + r"\n((?:.*\n)*?)"
                      + re.escape(_marker("END", name)))


def page_blocks(text: str) -> dict[str, str]:
    """{block name: the table between its markers} of the page ("" for an empty block);
    ValueError names a block whose markers are missing."""
    found = {}
    for name in BLOCKS:
        match = _block_pattern(name).search(text)
        if match is None:
            raise ValueError(f"no generated block {name!r} ({_marker('BEGIN', name)} ... "
                             f"{_marker('END', name)})")
        found[name] = match.group(1).removesuffix("\n")
    return found


def rewritten(text: str, generated: dict[str, str]) -> str:
    """The page with every generated block replaced."""
    page_blocks(text)                                       # all markers present
    for name, table in generated.items():
        block = f"{_marker('BEGIN', name)}\n{table}\n{_marker('END', name)}"
        text = _block_pattern(name).sub(lambda _: block, text, count=1)
    return text


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--check", action="store_true",
                      help=f"compare with {PAGE.relative_to(ROOT)} (exit 1 if it differs)")
    mode.add_argument("--write", action="store_true",
                      help=f"rewrite the generated tables of {PAGE.relative_to(ROOT)}")
    args = parser.parse_args(argv)
    generated = tables()
    if not (args.check or args.write):
        print("\n\n".join(f"{_marker('BEGIN', n)}\n{t}\n{_marker('END', n)}"
                          for n, t in generated.items()))
        return 0
    name = PAGE.relative_to(ROOT)
    try:
        text = PAGE.read_text(encoding="utf-8")
        blocks = page_blocks(text)
    except (OSError, ValueError) as exc:
        print(f"Error: {name}: {exc}", file=sys.stderr)
        return 1
    if args.check:
        stale = [n for n in BLOCKS if blocks[n] != generated[n]]
        print(f"{name}: " + (f"tables {', '.join(stale)} DIFFER from kss747 today "
                             "(python tools/kss_system_table.py --write)" if stale
                             else "tables up to date"))
        return 1 if stale else 0
    tmp = PAGE.with_suffix(".md.tmp")
    tmp.write_text(rewritten(text, generated), encoding="utf-8")
    tmp.replace(PAGE)
    print(f"wrote the tables of {name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
