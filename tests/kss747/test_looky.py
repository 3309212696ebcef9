"""LOOKY, the reconstructed sine/cosine routines (asm/reconstructed/LOOKY.asm), run on the machine
for all 65,536 arguments.

Rules (docs/kss-system.md#looky; Appendix B Part 2 lines 70-120, 339-346):
argument A = angle/pi as a B0 fraction (8000 = -pi), result sin/cos as a B0 fraction with +1 as
7FFF; called by `RCPYI P,L` / `B *LOOKYSIN` (or `*LOOKYCOS`), return by `RCPY L,P`; T and B
preserved. The figures asserted here are those of
docs/sources.md#looky-the-sine-and-cosine-routines-lookyasm.
"""
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from kss747 import looky
from kss747.harness import build_image
from sigma2 import Machine

ROOT = Path(__file__).resolve().parents[2]
MAX_ERROR_LSB = 1
RMS_BOUND_LSB = {"sin": 0.398, "cos": 0.398}   # measured 0.3974 (10,349 off by 1)
INSTRUCTIONS_PER_CALL = 8


def reference(function: str, args: np.ndarray) -> np.ndarray:
    """round(32768 sin/cos(pi * arg / 32768)), +1 clipped to 7FFF (arg a signed B0 word)."""
    f = np.sin if function == "sin" else np.cos
    return np.clip(np.rint(f(np.pi * args / 32768) * 32768), -32768, 32767).astype(np.int64)


def signed(words: np.ndarray) -> np.ndarray:
    return words.astype(np.uint16).view(np.int16).astype(np.int64)


@pytest.fixture(scope="module", params=["sin", "cos"])
def sweep(request):
    """Every argument 0000..FFFF through one routine on the fast path, with a profile
    (``kss747.looky.sweep``)."""
    image = build_image()
    return image, looky.sweep(request.param, image)


def test_error_against_numpy_for_every_argument(sweep):
    _, run = sweep
    args = signed(np.arange(65536))
    err = signed(run.result) - reference(run.function, args)
    assert np.abs(err).max() <= MAX_ERROR_LSB
    assert np.sqrt(np.mean(err.astype(float) ** 2)) <= RMS_BOUND_LSB[run.function]


def test_special_values(sweep):
    """+1 is 7FFF, -1 is 8000, 0 at the zeros: sin(0), sin(+-pi/2), sin(-pi); cos likewise."""
    _, run = sweep
    got = {a: int(run.result[a]) for a in (0x0000, 0x4000, 0x8000, 0xC000)}
    want = {"sin": {0x0000: 0, 0x4000: 0x7FFF, 0x8000: 0, 0xC000: 0x8000},
            "cos": {0x0000: 0x7FFF, 0x4000: 0, 0x8000: 0x8000, 0xC000: 0}}[run.function]
    assert got == want


def test_t_and_b_preserved_and_ov_untouched_for_every_argument(sweep):
    _, run = sweep
    args = np.arange(65536, dtype=np.uint16)
    np.testing.assert_array_equal(run.t, args)
    np.testing.assert_array_equal(run.b, ~args)
    assert not run.overflow.any()


def test_instructions_per_call(sweep):
    """Every call runs the entry's 8 straight-line instructions once: min = max = 8."""
    image, run = sweep
    entry = image.symbols["SINE" if run.function == "sin" else "COSINE"]
    first, last = image.sections["LOOKY"]
    counts = run.profile[first:last + 1, 0]
    calls = run.calls
    assert calls == 65536
    ran = np.flatnonzero(counts) + first
    assert list(ran) == list(range(entry, entry + INSTRUCTIONS_PER_CALL))
    assert (counts[ran - first] == calls).all()
    assert int(image.memory[entry + INSTRUCTIONS_PER_CALL - 1]) == 0x7492     # RCPY L,P


@pytest.mark.parametrize("function", ["sin", "cos"])
def test_reference_interpreter_per_call(function):
    """Stepped calls on cpu.py: the counted instructions per call and the same results as the
    fast sweep's reference values, across all four quadrants and the wrap points."""
    image = build_image()
    entry = image.symbols["SINE" if function == "sin" else "COSINE"]
    args = [0x0000, 0x007F, 0x0080, 0x3FFF, 0x4000, 0x7FFF, 0x8000, 0x8001, 0xBFFF, 0xC000,
            0xFFFF, 0x1234, 0x9ABC]
    m = Machine()
    m.mem[:] = image.memory
    for a in args:
        m.set_register("A", a)
        m.set_register("L", 0x7777)
        m.p = entry
        before = m.instructions
        assert m.run(until=0x7777, max_instructions=100, fast=False).value == "breakpoint"
        assert m.instructions - before == INSTRUCTIONS_PER_CALL
        got = int(signed(np.array([m.register("A")]))[0])
        want = int(reference(function, signed(np.array([a])))[0])
        assert abs(got - want) <= MAX_ERROR_LSB


def test_tables_are_what_the_generator_writes():
    """LOOKY.asm's tables are tools/looky_table.py's output, byte for byte."""
    run = subprocess.run([sys.executable, str(ROOT / "tools" / "looky_table.py"), "--check"],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr


def test_the_readme_shows_the_routine_as_assembled():
    """docs/sources.md "LOOKY, the sine and cosine routines": its code block is LOOKY.asm's
    SINE."""
    readme = (ROOT / "docs" / "sources.md").read_text()
    section = readme.split("### LOOKY, the sine and cosine routines", 1)[1]
    block = re.search(r"```text\n(.*?)```", section, re.S).group(1)
    source = (ROOT / "asm" / "reconstructed" / "LOOKY.asm").read_text()
    assert block in source
    assert len(block.splitlines()) == INSTRUCTIONS_PER_CALL
