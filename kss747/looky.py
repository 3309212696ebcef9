"""LOOKY, the image's sine / cosine routines (asm/reconstructed/LOOKY.asm), run on the machine
for all 65,536 arguments.

``sweep(function, image)``: a driver loop (``DRIVER``, assembled at ``DRIVER_AT``) calls
``LOOKYSIN`` or ``LOOKYCOS`` as MAINMN2 does (``RCPYI P,L`` / ``B *cell``) for every argument
word 0000..FFFF in turn, with T = the argument, B = its complement and OV = 0 before each call,
and stores A, OV, T and B after it; the machine is profiled (``Machine.enable_profile``) so that
the instructions each call runs can be read per address. ``result_words(image)``: the A words of
both routines. Argument and result are B0 fractions: angle / pi (8000 = -pi), sin or cos with
+1 as 7FFF (docs/kss-system.md#looky).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kss747.errors import Kss747Error
from sigma2 import Machine
from sigma2.asm import assemble_lines, check
from sigma2.state import Counter, StopReason
from sigma2.text import split_lines

CELLS = {"sin": "LOOKYSIN", "cos": "LOOKYCOS"}
"""The page-zero cell holding each routine's entry (``B *cell``)."""
DRIVER_AT = 0x7000
"""Load address of the driver loop (clear of the image, which ends below 4000)."""
CHUNK = 8192
"""Arguments per driver run: each result buffer holds a chunk."""
BUFFERS = {"OUTA": 0x8000, "OUTV": 0xA000, "OUTT": 0xC000, "OUTB": 0xE000}
"""Where the driver stores A, OV (0 or FFFF), T and B after each call of a chunk."""
INSTRUCTIONS_PER_ARGUMENT = 40
"""Instruction budget per argument of a driver run (the driver's loop runs at most 23, the
call 8)."""
DRIVER = """\
         ASECT
         ORG    X'{at:04X}'
LOOP     LDA    ARG
         RCPY   A,T          T = ARGUMENT
         RCPY   *A,B         B = NOT ARGUMENT
         RD     X'C0'        OV = 0
         RCPYI  P,L
CALL     B      *X'{cell:02X}'       LOOKYSIN / LOOKYCOS
         STA    *OUTA        RESULT
         RCPY   Z,A
         BNO    $+2
         RCPY   *Z,A         -1 IF THE CALL SET OV
         STA    *OUTV
         RCPY   T,A
         STA    *OUTT
         RCPY   B,A
         STA    *OUTB
         IM     OUTA
         IM     OUTV
         IM     OUTT
         IM     OUTB
         IM     ARG
         IM     COUNT
         LDA    COUNT
         BAN    LOOP
DONE     B      $
ARG      DATA   0
COUNT    DATA   0
OUTA     DATA   0
OUTV     DATA   0
OUTT     DATA   0
OUTB     DATA   0
         END
"""


class LookyError(Kss747Error):
    """The LOOKY sweep could not run (an unknown routine, a driver that does not finish)."""


@dataclass(frozen=True, eq=False)
class Sweep:
    """One routine run for every argument word 0000..FFFF (index = argument).

    result, t, b: uint16[65536], A, T and B after the call; overflow: bool[65536], OV after it;
    calls: how often the driver's call instruction ran; profile: int64[65536, N_COUNTERS], the
    counters per instruction address over the whole sweep (``Machine.profile``); labels: the
    driver's labels (``LOOP``, ``CALL``, ``DONE``, ...)."""

    function: str
    result: np.ndarray
    overflow: np.ndarray
    t: np.ndarray
    b: np.ndarray
    calls: int
    profile: np.ndarray
    labels: dict[str, int]


def sweep(function: str, image) -> Sweep:
    """Run ``function`` ("sin" | "cos") of ``image`` (a ``harness.KssImage``) for every
    argument on the fast path (see the module docstring)."""
    if function not in CELLS:
        raise LookyError(f"unknown LOOKY routine {function!r} (sin or cos)")
    text = DRIVER.format(at=DRIVER_AT, cell=image.symbols[CELLS[function]])
    a = check(assemble_lines(split_lines(text), "looky-driver.asm"))
    labels = {name: value for name, (value, _) in a.symbol_table().items()}
    m = Machine()
    m.mem[:] = image.memory
    for w in a.words:
        m.mem[w.loc] = w.word
    m.enable_profile()
    out = {name: [] for name in BUFFERS}
    for start in range(0, 65536, CHUNK):
        m.mem[labels["ARG"]] = start
        m.mem[labels["COUNT"]] = (-CHUNK) & 0xFFFF
        for name, address in BUFFERS.items():
            m.mem[labels[name]] = address
        m.p = labels["LOOP"]
        stop = m.run(until=labels["DONE"], max_instructions=INSTRUCTIONS_PER_ARGUMENT * CHUNK)
        if stop is not StopReason.BREAKPOINT:
            raise LookyError(f"the {function} driver did not reach DONE for arguments "
                             f"{start:04X}..{start + CHUNK - 1:04X} (P={m.p:04X})")
        for name, address in BUFFERS.items():
            out[name].append(m.mem[address:address + CHUNK].copy())
    words = {name: np.concatenate(parts) for name, parts in out.items()}
    return Sweep(function, words["OUTA"], words["OUTV"] != 0, words["OUTT"], words["OUTB"],
                 int(m.profile[labels["CALL"], Counter.INSTRUCTIONS]), m.profile, labels)


def result_words(image) -> tuple[np.ndarray, np.ndarray]:
    """(sin words, cos words), uint16[65536] each: LOOKYSIN's and LOOKYCOS's result for every
    argument word (index = argument)."""
    return sweep("sin", image).result, sweep("cos", image).result
