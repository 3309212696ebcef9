"""``sigma2 run`` and ``sigma2 dasm``: output, and one located message (no traceback) on bad
input."""
from __future__ import annotations

import pytest
from click.testing import CliRunner

from sigma2.cli import main

PROGRAM = "* LDA 5 / ADD 6 / RCLA A,A / RD X'C0' / undefined\n" \
          "0400 8005\n0401 A006\n0402 7CF7\n0403 10C0\n0404 2C00\n0005 7FFF\n0006 0001\n"


def run_cli(tmp_path, args, image=PROGRAM):
    path = tmp_path / "prog.img"
    path.write_text(image)
    result = CliRunner().invoke(main, [args[0], str(path), *args[1:]])
    return result


def test_run_until_prints_state_and_timing(tmp_path):
    result = run_cli(tmp_path, ["run", "--until", "0404"])
    assert result.exit_code == 0, result.output
    assert "stopped: breakpoint at P=0404" in result.output
    assert "A=8000 OV=0 C=0" in result.output
    assert "4 instructions, 7 memory cycles, 6.3 us" in result.output


def test_run_fault_is_one_located_message(tmp_path):
    result = run_cli(tmp_path, ["run", "--max", "10"])
    assert result.exit_code == 1
    assert "machine fault at 0404: 2C00 DATA X'2C00': undefined instruction" in result.output
    assert "Traceback" not in result.output


def test_trace_shows_p_disassembly_and_registers_after_each_step(tmp_path):
    result = run_cli(tmp_path, ["run", "--trace", "--max", "3"])
    lines = result.output.splitlines()
    assert lines[0].startswith("0400 8005  LDA X'0005'")
    assert "A=7FFF OV=0" in lines[0]
    assert "A=8000 OV=1 C=0" in lines[1]
    assert lines[2].startswith("0402 7CF7  RCLA A,A")
    assert "stopped: budget at P=0403" in result.output


def test_dasm_lists_every_word(tmp_path):
    result = run_cli(tmp_path, ["dasm"], image="0010 6402\n0011 44FD\n0012 7D3E\n0013 8800\n")
    assert result.output.splitlines() == ["0010 6402  BAZ $+2               ; 0012",
                                          "0011 44FD  B *X'00FD'", "0012 7D3E  RADDI *E,T",
                                          "0013 8800  LDA $                 ; 0013"]


def test_bad_image_line_is_located(tmp_path):
    result = run_cli(tmp_path, ["run"], image="0400 8005\n0401 80G5\n")
    assert result.exit_code == 1
    assert "prog.img:2:6: '80G5' is not 1 to 4 hexadecimal digits" in result.output


def test_missing_image_is_a_message(tmp_path):
    result = CliRunner().invoke(main, ["run", str(tmp_path / "none.img")])
    assert result.exit_code == 1 and "cannot read image" in result.output
    assert "Traceback" not in result.output


def test_bad_address_option(tmp_path):
    result = run_cli(tmp_path, ["run", "--until", "XYZ"])
    assert result.exit_code == 2 and "not a hexadecimal address" in result.output


def test_trace_stops_for_the_same_reason_as_a_plain_run(tmp_path):
    """Breakpoint first, then budget, in both (RD X'C0' then B $-1 back to it)."""
    image = "0400 10C0\n0401 4BFF\n"
    plain = run_cli(tmp_path, ["run", "--max", "1", "--until", "0401"], image=image)
    traced = run_cli(tmp_path, ["run", "--max", "1", "--until", "0401", "--trace"], image=image)
    assert "stopped: breakpoint at P=0401" in plain.output
    assert "stopped: breakpoint at P=0401" in traced.output
    assert traced.output.splitlines()[0].startswith("0400 10C0  RD X'C0'")


@pytest.mark.parametrize("line, column, field", [
    ("-1 FFFF", 1, "-1"), ("0400 -1", 6, "-1"), ("+4 0001", 1, "+4"), ("0x400 0001", 1, "0x400"),
    ("4_8 0001", 1, "4_8"), ("0400 10000", 6, "10000"), ("0400 0400 0400", 1, None)])
def test_image_fields_are_plain_hex(tmp_path, line, column, field):
    result = run_cli(tmp_path, ["run"], image=f"0400 10C0\n{line}\n")
    assert result.exit_code == 1 and "Traceback" not in result.output
    assert f"prog.img:2:{column}:" in result.output
    if field:
        assert repr(field) in result.output


def test_image_entry_line_is_the_default_start(tmp_path):
    image = "* entry 0401\n0400 2C00\n0401 10C0\n0402 4800\n"
    result = run_cli(tmp_path, ["run", "--until", "0402"], image=image)
    assert result.exit_code == 0, result.output
    assert "1 instructions" in result.output


@pytest.mark.parametrize("command", ["run", "dasm"])
def test_empty_image_is_an_error(tmp_path, command):
    result = run_cli(tmp_path, [command], image="* nothing here\n")
    assert result.exit_code == 1
    assert result.output.startswith("error: ") and "holds no words" in result.output


def test_huge_budget_is_a_usage_error(tmp_path):
    result = run_cli(tmp_path, ["run", "--max", str(2**64)])
    assert result.exit_code == 2 and "Traceback" not in result.output


def test_fetch_outside_memory_names_no_word(tmp_path):
    from sigma2 import Machine, MachineFault
    m = Machine(memory_words=256)
    m.p = 0x0100
    with pytest.raises(MachineFault) as info:
        m.run(max_instructions=1)
    assert info.value.word is None
    assert str(info.value) == ("machine fault at 0100: instruction fetch outside memory "
                               "(0..00FF)")
    with pytest.raises(ValueError):
        m.run(max_instructions=2**63)


def test_a_closed_pipe_ends_the_listing_quietly(tmp_path):
    """`sigma2 dasm big.img | head -1`: the reader closing stdout is no error of the image
    (it printed 'error: : Broken pipe', a message without a location): exit 1, nothing on
    stderr, as click does for its own output."""
    import subprocess
    import sys
    path = tmp_path / "big.img"
    path.write_text("".join(f"{a:04X} 8005\n" for a in range(0x400, 0x8400)))
    proc = subprocess.Popen([sys.executable, "-c", "from sigma2.cli import main; main()",
                             "dasm", str(path)], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    assert proc.stdout.readline().startswith(b"0400 8005")
    proc.stdout.close()
    stderr = proc.stderr.read().decode()
    assert proc.wait(timeout=600) == 1
    assert stderr == ""



def test_a_full_standard_output_names_it(tmp_path):
    """`sigma2 dasm x.img > /dev/full` said 'error: : No space left on device' (no location)."""
    import os
    import subprocess
    import sys
    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full here")
    path = tmp_path / "x.img"
    path.write_text(PROGRAM)
    with open("/dev/full", "w") as full:
        proc = subprocess.run([sys.executable, "-c", "from sigma2.cli import main; main()",
                               "dasm", str(path)], stdout=full, stderr=subprocess.PIPE,
                              text=True, timeout=600)    # a hang guard
    assert proc.returncode == 1
    assert proc.stderr == "error: standard output: No space left on device\n"
