"""The command line shared by the tools that write a generated assembly source
(``looky_table.py``, ``motout_constants.py``): rewrite the file, or ``--check`` it."""
from __future__ import annotations

import argparse
from pathlib import Path


def rewrite_or_check(target: Path, text: str, description: str, tool: str,
                     argv: list[str] | None = None) -> int:
    """Write ``text`` to ``target`` (through a temporary file), or with ``--check`` only compare
    them: exit status 0 if the same, 1 if not."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--check", action="store_true",
                        help="only compare with the file on disk (exit 1 if it differs)")
    args = parser.parse_args(argv)
    if args.check:
        same = target.exists() and target.read_text(encoding="utf-8") == text
        print(f"{target}: {'up to date' if same else f'DIFFERS from {tool}'}")
        return 0 if same else 1
    tmp = target.with_suffix(".asm.tmp")
    tmp.write_text(text, encoding="utf-8")
    tmp.replace(target)
    print(f"wrote {target}")
    return 0
