"""Ctrl-C, bounded runs (docs/reliability.md#interrupts): no hang. Ctrl-C (SIGINT, sent with os.kill
to a child process) stops ``Machine.run`` (both interpreters), ``run_frames`` and ``sigma2 run``
promptly, at an instruction boundary; every run has a stated, sane default bound
(docs/machine.md#bounded-runs).

No outcome here depends on how fast an engine or the machine is: the child says "running" from
inside its first slice (``tiers.call`` or ``cpu.run_reference``, patched) and waits there until
the parent has sent SIGINT and then a line on its standard input, so the signal always arrives
during the run, whatever the engine could have finished in the meantime."""
from __future__ import annotations

import sys
import textwrap

import pytest
from click.testing import CliRunner

from helpers.sigint import PROMPT_S, interrupt
from sigma2 import Machine, cli, isa, machine
from sigma2.state import StopReason

LOOP = 0x0400
SPIN = isa.memory_word(isa.OP_B, 0, relative=True)              # B $

HANDSHAKE = textwrap.dedent("""
    import sys
    from sigma2 import cpu, tiers

    def _inside_the_run(module, name):
        '''Patch module.name: its first call says "running" and waits for the parent's line
        (sent after the parent's SIGINT), then every call runs as before.'''
        original = getattr(module, name)
        first = [True]

        def patched(*args, **kwargs):
            if first[0]:
                first[0] = False
                print("running", flush=True)
                sys.stdin.readline()
            return original(*args, **kwargs)
        setattr(module, name, patched)

    _inside_the_run(tiers, "call")
    _inside_the_run(cpu, "run_reference")
""")

CHILD = HANDSHAKE + textwrap.dedent(f"""
    import numpy as np
    from sigma2 import Machine
    from sigma2.frames import run_frames
    m = Machine()
    m.mem[{LOOP}] = {SPIN}
    m.p = {LOOP}
    try:
        if sys.argv[1] == "frames":
            run_frames(m, {LOOP}, {LOOP + 1}, [], np.zeros((3, 0), np.uint16), [],
                       budget_per_frame=2**62)
        else:
            m.run(max_instructions=2**62, fast=sys.argv[1] == "fast")
        print("not interrupted")
    except KeyboardInterrupt:
        # B $: one memory cycle per instruction, P back at the loop (docs/isa.md#cycles)
        print("interrupted", m.p, m.instructions, m.cycles, flush=True)
""")


@pytest.mark.parametrize("how", ["fast", "reference", "frames"])
def test_sigint_stops_a_runaway_run_at_an_instruction_boundary(how):
    status, out, seconds = interrupt([sys.executable, "-c", CHILD, how])
    assert status == 0 and seconds < PROMPT_S, out
    word, p, instructions, cycles = out.split()
    assert word == "interrupted" and int(p) == LOOP
    assert int(instructions) > 0 and int(cycles) == int(instructions)


@pytest.mark.parametrize("engine", [[], ["--reference"]])
def test_sigma2_run_prints_the_state_and_exits_130_on_ctrl_c(tmp_path, engine):
    image = tmp_path / "spin.img"
    image.write_text(f"{LOOP:04X} {SPIN:04X}\n")
    script = HANDSHAKE + ("from sigma2.cli import main\n"
                          f"main(['run', {str(image)!r}, '--max', '10000000000', *{engine!r}])")
    status, out, seconds = interrupt([sys.executable, "-c", script])
    assert status == cli.INTERRUPTED == 130 and seconds < PROMPT_S, out
    assert f"interrupted (Ctrl-C) at P={LOOP:04X}, between two instructions" in out
    assert "Traceback" not in out and "P=0400" in out
    assert "stopped: budget" not in out


def spinning(memory_words: int = 65536) -> Machine:
    m = Machine(memory_words)
    m.mem[LOOP] = SPIN
    m.p = LOOP
    return m


def test_run_until_alone_is_bounded_on_b_dollar():
    """``run(until=ADDR)`` on ``B $`` returns BUDGET after the documented default budget."""
    m = spinning()
    assert m.run(until=0x0500) is StopReason.BUDGET
    assert m.instructions == machine.DEFAULT_BUDGET_FAST == 100_000_000


def test_the_reference_default_budget(monkeypatch):
    assert machine.DEFAULT_BUDGET_REFERENCE == 1_000_000
    monkeypatch.setattr(machine, "DEFAULT_BUDGET_REFERENCE", 25_000)   # CI time
    m = spinning()
    assert m.run(until=0x0500, fast=False) is StopReason.BUDGET
    assert m.instructions == 25_000             # more than one REFERENCE_CHUNK: chunks add up


@pytest.mark.parametrize("extra", [0, 3])
def test_breakpoints_at_and_past_a_chunk_boundary(extra):
    """The reference path runs in chunks of interrupts.REFERENCE_CHUNK steps; a breakpoint
    reached at or just after a chunk's end stops there, as without chunks."""
    from sigma2 import interrupts
    n = interrupts.REFERENCE_CHUNK
    m = Machine()
    m.mem[LOOP:LOOP + n + 5] = isa.RESET_OV_WORD                       # straight-line RDs
    m.p = LOOP
    until = LOOP + n + extra
    assert m.run(until=until, max_instructions=10 * n, fast=False) is StopReason.BREAKPOINT
    assert (m.p, m.instructions) == (until, n + extra)


def image_file(tmp_path) -> str:
    path = tmp_path / "spin.img"
    path.write_text(f"{LOOP:04X} {SPIN:04X}\n")
    return str(path)


def test_sigma2_run_default_budgets(tmp_path, monkeypatch):
    image = image_file(tmp_path)
    result = CliRunner().invoke(cli.main, ["run", image])
    assert result.exit_code == 0 and "stopped: budget at P=0400" in result.output
    assert "10000000 instructions" in result.output
    monkeypatch.setitem(cli.RUN_DEFAULT, "reference", 3_000)         # CI time; the wiring
    result = CliRunner().invoke(cli.main, ["run", image, "--reference"])
    assert result.exit_code == 0 and "3000 instructions" in result.output


def test_sigma2_run_max_is_bounded(tmp_path):
    image = image_file(tmp_path)
    result = CliRunner().invoke(cli.main, ["run", image, "--max", "9223372036854775807"])
    assert result.exit_code == 2 and "0..10000000000" in result.output


def test_trace_output_is_bounded(tmp_path):
    image = image_file(tmp_path)
    result = CliRunner().invoke(cli.main, ["run", image, "--trace"])
    lines = result.output.splitlines()
    assert result.exit_code == 0 and len(lines) == cli.RUN_DEFAULT["trace"] + 3 == 10_003
    assert lines[0].startswith("0400 4800  B") and lines[-3] == "stopped: budget at P=0400"
    result = CliRunner().invoke(cli.main, ["run", image, "--trace", "--max", "1000001"])
    assert result.exit_code == 2 and "at most 1,000,000" in result.output
