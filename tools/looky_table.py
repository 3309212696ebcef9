"""Write ``asm/reconstructed/LOOKY.asm``: the reconstructed sine/cosine routines and their tables.

The 1975 routine is lost (docs/kss-system.md#reconstructed); ours interpolates linearly in a
full-wave table of 512 intervals of 128 argument steps. For interval i (phase u = 128 i + r, r =
0..127) the routine returns ``VALUE[i] + floor(SLOPE[i] * r / 256)`` (the MUL of r/128 as a B0
fraction by SLOPE and the high half E). The integers VALUE[i], SLOPE[i] are chosen per interval by
exhaustive search near the chord (value within 3 LSB, slope within 12 of twice the chord rise): the
smallest maximum error against round(32768 sin), then the smallest sum of squares, then the smallest
maximum error against the unrounded sine. Indices 512..639 repeat 0..127, so that the cosine
reads the same tables 128 entries (a quarter wave) further on.

    python tools/looky_table.py            # rewrite the file (byte for byte the same)
    python tools/looky_table.py --check    # exit 1 if the file differs from what it would write
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from generated_source import rewrite_or_check

INTERVALS, STEPS = 512, 128          # 512 * 128 = 65536 arguments
QUARTER = INTERVALS // 4
TARGET = Path(__file__).resolve().parent.parent / "asm" / "reconstructed" / "LOOKY.asm"


def true_sine(phase: np.ndarray) -> np.ndarray:
    """32768 sin(pi * a / 32768) for the word a (a B0 fraction of pi), unrounded."""
    signed = phase.astype(np.int64)
    signed = np.where(signed >= 32768, signed - 65536, signed)
    return np.sin(np.pi * signed / 32768) * 32768


def rounded_sine(phase: np.ndarray) -> np.ndarray:
    """The word the routine should return: round(32768 sin), +1 clipped to 7FFF."""
    return np.clip(np.rint(true_sine(phase)), -32768, 32767).astype(np.int64)


def interval_entry(i: int) -> tuple[int, int]:
    """(VALUE, SLOPE) of interval i: the search described in the module docstring."""
    r = np.arange(STEPS)
    phase = i * STEPS + r
    want, exact = rounded_sine(phase), true_sine(phase)
    rise = float(true_sine(np.array([(i + 1) * STEPS % 65536]))[0] - exact[0])
    slopes = np.arange(int(2 * rise) - 12, int(2 * rise) + 13)
    start = int(round(exact[0]))
    values = np.arange(start - 3, start + 4)
    step = (slopes[:, None] * r * 256) >> 16                 # MUL by r/128 (r << 8), high half
    got = values[None, :, None] + step[:, None, :]           # (slope, value, r)
    err = got - want
    fits = (got.max(axis=2) <= 32767) & (got.min(axis=2) >= -32768)   # the ADD cannot overflow
    keys = zip(np.abs(err).max(axis=2).ravel(), (err * err).sum(axis=2).ravel(),
               np.abs(got - exact).max(axis=2).ravel(), fits.ravel(), range(fits.size))
    *_, best = min(k for k in keys if k[3])
    s, v = divmod(best, len(values))
    return int(values[v]), int(slopes[s])


def tables() -> tuple[list[int], list[int]]:
    """VALUE and SLOPE, 640 entries each (512 intervals, then the first quarter again)."""
    entries = [interval_entry(i) for i in range(INTERVALS)]
    entries += entries[:QUARTER]
    return [v for v, _ in entries], [s for _, s in entries]


HEADER = """\
* ====================================================================
* LOOKY -- RECONSTRUCTION, NOT 1975 CODE.
* THE SINE AND COSINE ROUTINES OF THE KSS SYSTEM ARE LOST; ONLY THEIR
* USE IN MAINMN2 SURVIVES. WHAT THE LISTING PROVES
* (docs/kss-system.md#looky):
*   ENTRY CELLS  'B *LOOKYSIN' = 44E8, 'B *LOOKYCOS' = 44E9 (P2 74,83,
*                100,106,339,346): PAGE-ZERO CELLS 00E8/00E9 HOLD THE
*                ENTRY ADDRESSES (FILLED BY THE EXECUTIVE, EXEC.ASM).
*   CALL         'RCPYI P,L' THEN 'B *LOOKYSIN': L = RETURN ADDRESS
*                (docs/isa.md#copy-reads-p); WE RETURN BY 'RCPY L,P'.
*   ARGUMENT     A = ANGLE/PI, B0 (X'8000' = -PI): THE CALLER MULTIPLIES
*                BY KR24/KP25/KJ9 'SCALING FOR SINE/COS' AND COPIES E.
*   RESULT       A = SIN OR COS, B0 (X'7FFF' = +1: CPITCHSM ETC. START
*                AT 7FFF); THE CALLER STORES A AT ONCE (P2 75, 84).
*   PRESERVED    T (P2 78-87 KEEP A PARTIAL SUM IN T ACROSS THE CALL)
*                AND B (STA CMROLLSM RIGHT AFTER IS X2-RELATIVE).
*                E, X1 AND L ARE CLOBBERED; C IS SET BY THE FINAL ADD,
*                OV IS NEVER CHANGED (NO OVERFLOW CAN OCCUR).
* OURS: A FULL-WAVE TABLE OF 512 INTERVALS OF 128 ARGUMENT STEPS WITH
* LINEAR INTERPOLATION BY MUL. 8 INSTRUCTIONS PER CALL (RETURN
* INCLUDED). THE INTEGERS VALUE(I), SLOPE(I) ARE CHOSEN PER INTERVAL TO
* MINIMIZE THE ERROR AGAINST ROUND(32768 SIN); THE TABLES ARE WRITTEN
* BY TOOLS/LOOKY_TABLE.PY (DO NOT EDIT THEM BY HAND). INDICES 512-639
* REPEAT 0-127: THE COSINE READS THE SAME TABLES A QUARTER WAVE ON.
* ERRORS AND INSTRUCTION COUNTS: TESTS/TEST_LOOKY.PY, DOCS/SOURCES.MD.
* ====================================================================
         DEF    SINE,COSINE
LOOKY    CSECT
*
*        SINE: A = SIN(PI*A), PHASE U = A MOD 2**16 = 128*I + R.
*
SINE     RCPY   Z,E          E:A = 0:U
         SCLD   9            E = I (U/128), A = R*512 (ZEROS BELOW)
         RCPY   E,X          X1 = I
         SCRS   1            A = R*256 = R/128 AS A B0 FRACTION, >= 0
         MUL    SLOPE,1      E = FLOOR(SLOPE(I)*R/256) (VIA ADRL)
         RCPY   E,A
         ADD    VALUE,1      A = VALUE(I) + E
         RCPY   L,P          RETURN
*
*        COSINE: COS(PI*A) = SIN(PI*(A+1/2)): INDEX I + 128.
*
COSINE   RCPY   Z,E          E:A = 0:U
         SCLD   9            E = I, A = R*512
         RCPY   E,X          X1 = I
         SCRS   1            A = R/128, B0
         MUL    SLOPE+128,1  E = FLOOR(SLOPE(I+128)*R/256) (VIA ADRL)
         RCPY   E,A
         ADD    VALUE+128,1  A = VALUE(I+128) + E
         RCPY   L,P          RETURN
*
         ADRL   SLOPE        THE SLOPE TABLE IS OUT OF P-RELATIVE REACH
         ADRL   SLOPE+128
*
"""


def data_lines(label: str, values: list[int], per_line: int) -> list[str]:
    """``DATA`` cards holding ``values``, the first one labelled, each saying its indices."""
    lines = []
    for start in range(0, len(values), per_line):
        chunk = values[start:start + per_line]
        field = ",".join(str(v) for v in chunk)
        name = label if start == 0 else ""
        card = f"{name:<9}DATA   {field:<{per_line * 7 - 1}} {start}-{start + len(chunk) - 1}"
        lines.append(card.rstrip())
    return lines


def source_text() -> str:
    """The whole LOOKY.asm."""
    value, slope = tables()
    body = ["*        VALUE(I): 32768*SIN(PI*I/256) NEAR, CHOSEN AS ABOVE (I = 0-639)."]
    body += data_lines("VALUE", value, 6)
    body += ["*", "*        SLOPE(I): ABOUT TWICE THE RISE OVER INTERVAL I (I = 0-639)."]
    body += data_lines("SLOPE", slope, 8)
    body += ["         END"]
    return HEADER + "\n".join(body) + "\n"


def main(argv: list[str] | None = None) -> int:
    return rewrite_or_check(TARGET, source_text(), __doc__.splitlines()[0],
                            "tools/looky_table.py", argv)


if __name__ == "__main__":
    sys.exit(main())
