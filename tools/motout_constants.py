"""Write the CONSTANTS block of ``asm/reconstructed/MOTOUT.asm``: everything the output program
holds of the motion base, from the packaged geometry (``kss747/data/kss747_base.json``) by
``kss747.motout`` (its word formats and rules are there).

    python tools/motout_constants.py            # rewrite the block (byte for byte the same)
    python tools/motout_constants.py --check    # exit 1 if the file is not what it would write
"""
from __future__ import annotations

import sys
from pathlib import Path

from generated_source import rewrite_or_check
from kss747 import motout
from kss747.platform import DEFAULT_GEOMETRY, default_geometry

TARGET = Path(__file__).resolve().parent.parent / "asm" / "reconstructed" / "MOTOUT.asm"


def text() -> str:
    """MOTOUT.asm as it should be: its own text with the block written from the geometry."""
    block = motout.asm_constants(motout.constants(default_geometry()),
                                 f"KSS747/DATA/{DEFAULT_GEOMETRY.upper()}")
    return motout.with_constants(TARGET.read_text(encoding="utf-8"), block)


def main(argv: list[str] | None = None) -> int:
    return rewrite_or_check(TARGET, text(), __doc__.splitlines()[0],
                            "tools/motout_constants.py", argv)


if __name__ == "__main__":
    sys.exit(main())
