"""The reconstructed executive (asm/reconstructed/EXEC.asm) running frames of the linked image.

Rules checked (docs/kss-system.md#executive-protocol; Part 1 / Part 2 line numbers of
Appendix B): a frame runs fault-free from FRAME_START to FRAME_END on both interpreters; B = 1000
on entry to MAINMN2 (P2 relies on MAINMN1's B, it never loads BASE10); ACTFLG04 & 0880 makes both
programs exit at once (P1 27-30, P2 25-30); the six commands go to MOTION-6..MOTION-1 and
MZ = MOTION-4 gets BUMPS added (P2 631-647); LOOKY keeps T and B (P2 78-87).
"""
import numpy as np
import pytest

from kss747 import harness
from kss747.harness import build_image
from sigma2 import Machine
from sigma2.errors import MachineFault
from sigma2.timing import range_microseconds

FRAME_BUDGET = 5_000
COMMANDS = ("MXC", "MYC", "MZC", "MYAWC", "MPITCHC", "MROLLC")
MOVING = {"MFXWB": 0x0C00, "MFYWB": 0x0300, "MFZWB": 0xF800, "VPR": 0x0200, "VPRD": 0x0400,
          "VHR": 0x0100, "VHRD": 0x0300, "VRR": 0x0180, "VRRD": 0x0500, "VVXBP": 0x2000,
          "BUMPS": 0x0123}
"""Inputs (words) that move every channel: off ground (VBOG = 0), non-zero ground speed."""


def machine() -> Machine:
    m = Machine()
    m.mem[:] = build_image().memory
    return m


def frame(m: Machine, fast: bool = True, inputs: dict | None = None) -> None:
    """One frame of the protocol: write the inputs, P = FRAME_START, run to FRAME_END."""
    symbols = build_image().symbols
    for name, word in (inputs or {}).items():
        m.mem[symbols[name]] = word
    m.p = harness.FRAME_START
    reason = m.run(until=harness.FRAME_END, max_instructions=FRAME_BUDGET, fast=fast)
    assert reason.value == "breakpoint", f"frame did not reach FRAME_END: {reason}"


def state(m: Machine):
    return m.mem.copy(), m.regs.copy(), m.flags.copy(), m.counts.copy()


def test_frame_constants_come_from_the_link():
    image = build_image()
    assert harness.FRAME_START == image.entry == image.symbols["EXEC"]
    assert harness.FRAME_END == image.symbols["FRAMEEND"]
    first, last = image.sections["EXEC"]
    assert first <= harness.FRAME_START < harness.FRAME_END <= last
    assert int(image.memory[harness.FRAME_END]) == 0x4800      # B $: the machine parks there


@pytest.mark.parametrize("inputs", [None, MOVING], ids=["rest", "moving"])
def test_frames_run_fault_free_and_identically_on_both_interpreters(inputs):
    runs = []
    for fast in (False, True):
        m = machine()
        for _ in range(3):
            frame(m, fast, inputs)
        runs.append(state(m))
    for reference, compiled in zip(*runs):
        np.testing.assert_array_equal(reference, compiled)


def test_b_is_1000_on_entry_to_mainmn2_and_untouched_between_the_programs():
    """B between the programs (docs/kss-system.md#b-handoff): MAINMN2 assumes the B = 1000 MAINMN1
    leaves; the executive keeps it."""
    symbols = build_image().symbols
    m = machine()
    m.regs[5] = 0xBEEF                      # whatever the last frame left: the executive sets B
    m.p = harness.FRAME_START
    assert m.run(until=symbols["MAINMN1"], max_instructions=FRAME_BUDGET).value == "breakpoint"
    assert m.register("B") == 0x0800
    assert m.run(until=symbols["BACK1"], max_instructions=FRAME_BUDGET).value == "breakpoint"
    assert m.register("B") == 0x1000        # MAINMN1 exit (P1 721) leaves B = 1000
    assert m.run(until=symbols["MAINMN2"], max_instructions=FRAME_BUDGET).value == "breakpoint"
    assert m.register("B") == 0x1000
    assert m.run(until=harness.FRAME_END, max_instructions=FRAME_BUDGET).value == "breakpoint"
    assert m.register("B") == 0x0800        # P2 638-639: restored before the exit


@pytest.mark.parametrize("flags", [0x0080, 0x0800, 0x0880])
def test_freeze_makes_both_programs_exit_at_once(flags):
    image = build_image()
    m = machine()
    for _ in range(30):
        frame(m, inputs=MOVING)
    assert any(m.mem[image.symbols[c]] for c in COMMANDS)
    before = m.mem.copy()
    m.enable_profile()
    frame(m, inputs={"ACTFLG04": flags})
    before[image.symbols["ACTFLG04"]] = flags
    np.testing.assert_array_equal(m.mem, before)      # motion holds: nothing written
    executed = set(np.flatnonzero(m.profile[:, 0]).tolist())
    first1, first2 = image.symbols["MAINMN1"], image.symbols["MAINMN2"]
    exec_first, exec_last = image.sections["EXEC"]
    in_section = {name: {a for a in executed if first <= a <= last}
                  for name, (first, last) in image.sections.items()}
    assert in_section["MAINMN1"] == set(range(first1, first1 + 4))
    assert in_section["MAINMN2"] == set(range(first2, first2 + 6))
    assert in_section["EXEC"] == set(range(exec_first, harness.FRAME_END))
    assert image.symbols["MOTOUT"] in in_section["MOTOUT"]    # the output program still runs
    assert executed == set().union(*in_section.values())


def test_commands_reach_the_motion_block_with_bumps_on_mz():
    symbols = build_image().symbols
    m = machine()
    for _ in range(30):
        frame(m, inputs=MOVING)
    commands = [int(m.mem[symbols[c]]) for c in COMMANDS]
    assert sum(1 for c in commands if c) >= 4           # the channels really move
    block = [int(m.mem[symbols["MOTION"] - 6 + k]) for k in range(6)]
    assert symbols["MZ"] == symbols["MOTION"] - 4
    expected = list(commands)
    expected[2] = (commands[2] + MOVING["BUMPS"]) & 0xFFFF
    assert block == expected


def test_looky_keeps_t_and_b_in_every_call_of_a_frame():
    """Step through a moving frame; at each LOOKY entry note T, B and the return address L,
    and demand them unchanged when P gets back there (P2 78-87)."""
    symbols = build_image().symbols
    entries = {symbols["SINE"], symbols["COSINE"]}
    m = machine()
    for _ in range(25):
        frame(m, inputs=MOVING)
    m.p = harness.FRAME_START
    calls, pending = [], None
    for _ in range(FRAME_BUDGET):
        m.step()
        if m.p in entries:
            pending = (m.register("L"), m.register("T"), m.register("B"))
        elif pending and m.p == pending[0]:
            calls.append((pending, (m.p, m.register("T"), m.register("B"))))
            pending = None
        if m.p == harness.FRAME_END:
            break
    assert m.p == harness.FRAME_END
    assert len(calls) == 6 + 6               # P2 lines 74, 83, 100, 106, 339, 346; MOTOUT
    for entry, back in calls:
        assert entry == back


def test_rest_frame_instruction_count():
    """The figure of docs/sources.md#the-executive-protocol-execasm: frame 0 of the image (inputs as
    linked) and the split per program."""
    image = build_image()
    m = machine()
    m.enable_profile()
    frame(m)
    per_section = {name: int(m.profile[first:last + 1, 0].sum())
                   for name, (first, last) in image.sections.items()}
    assert per_section == {"EXEC": 11, "LOOKY": 12 * 8, "MAINMN1": 363, "MAINMN2": 379,
                           "MOTOUT": 1496}      # LOOKY: 6 calls from MAINMN2, 6 from MOTOUT
    assert m.instructions == sum(per_section.values()) == 2345
    assert per_section["MAINMN1"] + per_section["MAINMN2"] + 6 * 8 == 790   # before MOTOUT
    us = {name: round(range_microseconds(m.profile, first, last), 1)
          for name, (first, last) in image.sections.items()}
    assert us == {"EXEC": 18.9, "LOOKY": 206.4, "MAINMN1": 989.3, "MAINMN2": 1035.9,
                  "MOTOUT": 3280.7}
    assert round(m.microseconds, 1) == 5531.2              # the timing model (docs/isa.md#timing)


def test_a_runaway_frame_is_stopped_by_the_budget():
    """Protocol: the caller bounds a frame; a broken image faults or stops, never hangs."""
    m = machine()
    m.mem[harness.FRAME_END - 1] = 0x4800    # B $ in place of 'B MAINMN2': never reaches the end
    m.p = harness.FRAME_START
    assert m.run(until=harness.FRAME_END, max_instructions=FRAME_BUDGET).value == "budget"
    m.mem[harness.FRAME_START] = 0x0000      # WD with no handler: a located machine fault
    m.p = harness.FRAME_START
    with pytest.raises(MachineFault):
        m.run(until=harness.FRAME_END, max_instructions=FRAME_BUDGET)


@pytest.mark.parametrize("flags", [0x0001, 0xF77F])
def test_other_actflg04_bits_do_not_freeze(flags):
    """Only 0880 is tested (P1 28 'AND BIT4&8', DATA X'0880'): every other bit runs the frame."""
    image = build_image()
    frozen, running = machine(), machine()
    frame(frozen, inputs={"ACTFLG04": 0x0880})
    frame(running, inputs={"ACTFLG04": flags})
    plain = machine()
    frame(plain)
    assert frozen.instructions == 11 + 4 + 6 + 1496 + 6 * 8    # MOTOUT runs in a freeze
    assert running.instructions == plain.instructions
    running.mem[image.symbols["ACTFLG04"]] = 0
    np.testing.assert_array_equal(running.mem, plain.mem)
