#!/usr/bin/env python3
"""Appendix B of the 1975 report: print what the OCR shows, or hold the transcriptions to it.

    python tools/appendix_b.py [--part N] [--symbols] [--seed PATH]   the records / symbol tables
    python tools/appendix_b.py --check     the tally (exit 1 on anything unexplained)
    python tools/appendix_b.py --draft     draft ERRATA rows for the unexplained differences

A thin command line over ``kss747.transcription.appendix_b`` (the OCR extractor) and
``kss747.transcription.errata`` (the comparison with ``asm/*.asm`` and ``asm/ERRATA.md``), run on
the checkout this file is in.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from kss747.transcription.appendix_b import SEED, read_appendix_b
from kss747.transcription.errata import check_all, draft_rows

ROOT = Path(__file__).resolve().parent.parent


def print_check(seed: Path) -> int:
    """Print the tally and everything unexplained; the exit status: 1 if anything is."""
    tallies, unused, problems, _ = check_all(ROOT, seed)
    for fld, t in tallies.items():
        print(f"{fld:7s} {t}")
        for d in t.unexplained:
            print(f"   unexplained: part {d.part} line {d.line} {d.field}: "
                  f"printed {d.printed!r}, assembled {d.assembled!r}")
    for r in unused:
        print(f"   ERRATA.md:{r.md_line}: row matches no difference: {r.key}")
    for p in problems:
        print(f"   problem: {p}")
    bad = sum(len(t.unexplained) for t in tallies.values()) + len(unused) + len(problems)
    return 1 if bad else 0


def print_parts(seed: Path, only: int | None, symbols: bool) -> None:
    for num, part in sorted(read_appendix_b(seed).items()):
        if only and num != only:
            continue
        if symbols:
            for s in part.symbols:
                print(f"{num} {s.name:10s} {s.value} {s.flag}")
            continue
        for r in part.records:
            seq = "" if r.in_sequence else "  (out of sequence)"
            print(f"{num} {r.line:4d} {r.kind:5s} {r.loc or '----'} {r.word or '----'} "
                  f"{r.flag or '-'} | {r.text}{seq}")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", default=str(ROOT / SEED))
    ap.add_argument("--part", type=int, choices=(1, 2, 3))
    ap.add_argument("--symbols", action="store_true", help="print the symbol tables")
    ap.add_argument("--check", action="store_true",
                    help="assemble asm/*.asm, compare with the OCR, print the tally")
    ap.add_argument("--draft", action="store_true",
                    help="print draft ERRATA rows for the unexplained differences")
    args = ap.parse_args(argv)
    seed = Path(args.seed)
    if args.draft:
        print("\n".join(draft_rows(ROOT, seed)))
        return 0
    if args.check:
        return print_check(seed)
    print_parts(seed, args.part, args.symbols)
    return 0


if __name__ == "__main__":
    sys.exit(main())
