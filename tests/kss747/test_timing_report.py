"""kss747.timing_report: modelled time per frame and program beside the report's Tables 3 and 4
(docs/timing.md), under the timing model (docs/isa.md#timing)."""
from __future__ import annotations

import itertools
import json
import re
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from kss747 import harness, timing_listing
from kss747 import timing_report as tr
from kss747.cli import cli
from sigma2 import Machine
from sigma2.asm import assemble_file, check
from sigma2.asm.linker import link
from sigma2.asm.objfile import object_text, read_object
from sigma2.state import N_COUNTERS, Counter
from sigma2.timing import DEFAULT_TIMING, TimingModel

SEED = Path(__file__).resolve().parents[2] / "asm" / "original" / "baarspul-1975.txt"

# A frame of two "programs": PART1 squares a non-zero INPUT (the path depends on the input),
# PART2 counts RESULT up three times in a BIX loop; the frame ends at FINISH.
SOURCE = """\
         DEF      START
         ASECT
         ORG      X'20'
INPUT    DATA     0
RESULT   DATA     0
PROG     CSECT
START    LDA      INPUT
         BAZ      SKIP
         MUL      INPUT
         SALD     1
         RCPY     E,A
SKIP     STA      RESULT
PART2    LDX      M3
LOOP     IM       RESULT
         BIX      LOOP
FINISH   B        $
M3       DATA     -3
         END      START
"""
BASE = 0x0400
# Hand count, docs/isa.md#cycles (fetch + operand cycles): LDA 2, BAZ 1, MUL 2 (+6.3 us), SALD 1
# (+0.1 us per position), RCPY 1, STA 2 | LDX 2, then 3 x (IM 3, BIX 1).
PART1_SQUARE = (6, 2 + 1 + 2 + 1 + 1 + 2, 1, 0, 1)      # instructions, cycles, MUL, DIV, shifts
PART1_ZERO = (3, 2 + 1 + 2, 0, 0, 0)                    # LDA, BAZ taken, STA
PART2 = (7, 2 + 3 * (3 + 1), 0, 0, 0)


@pytest.fixture(scope="module")
def program(tmp_path_factory):
    """The assembled and linked test program: (assembly, memory image, symbol addresses)."""
    src = tmp_path_factory.mktemp("prog") / "PROG.asm"
    src.write_text(SOURCE)
    assembly = check(assemble_file(str(src)))
    obj = src.with_suffix(".obj")
    obj.write_text(object_text([assembly]))
    image = link(read_object(str(obj)), {"PROG": BASE})
    assert not image.errors
    memory = np.zeros(0x10000, dtype=np.uint16)
    for address, word in image.words.items():
        memory[address] = word
    symbols = {name: BASE + s.value.offset if s.value.section == "PROG" else s.value.offset
               for name, s in assembly.symbols.items()}
    return assembly, memory, symbols


def fly_program(program, inputs, fast=True):
    """Run one frame per input word as the harness does (write INPUT, P := START, run to
    FINISH): per-frame counts per range [PART1, PART2, other] and the whole run's profile."""
    _, memory, sym = program
    m = Machine()
    m.mem[:] = memory
    m.enable_profile()
    ranges = [(sym["START"], sym["PART2"] - 1), (sym["PART2"], sym["FINISH"])]
    counts = np.zeros((len(inputs), len(ranges) + 1, N_COUNTERS), dtype=np.int64)
    for frame, word in enumerate(inputs):
        before = m.profile.copy()
        m.mem[sym["INPUT"]] = word
        m.p = sym["START"]
        m.run(until=sym["FINISH"], max_instructions=1000, fast=fast)
        delta = m.profile - before
        for i, (first, last) in enumerate(ranges):
            counts[frame, i] = delta[first:last + 1].sum(axis=0)
        counts[frame, -1] = delta.sum(axis=0) - counts[frame, :-1].sum(axis=0)
    return counts, m.profile, m.mem


# ---------------------------------------------------------------- Tables 3 and 4 as printed
def _printed(title: str):
    lines = SEED.read_text().splitlines()
    at = lines.index(f"TIMING FOR SYSTEM '{title}'")
    rows = [re.fullmatch(r"#(\d\d) (\d\d\.\d) (\d\d\.\d) (\d\d\.\d)", line)
            for line in lines[at + 3:at + 19]]
    return at + 1, lines[at:at + 3], rows


@pytest.mark.parametrize("key,title", [("table3", "4089"), ("table4", "408F")])
def test_tables_are_what_the_report_prints(key, title):
    """kss747/data/timing_tables.json holds every figure of Tables 3 and 4 as the OCR text of
    the report prints them (bands #00..#15, MAX MIN AVG in ms), and the headers."""
    line, header, rows = _printed(title)
    table = getattr(tr.load_tables(), key)
    assert table.system == title and table.source_line == line
    assert list(table.header) == header
    assert [int(r[1]) for r in rows] == list(range(16))
    for column, values in ((2, table.max_ms), (3, table.min_ms), (4, table.avg_ms)):
        assert [float(r[column]) for r in rows] == values.tolist()
    minutes, seconds = re.search(r"AFTER (\d\d) MINUTES (\d\d) SECONDS", header[1]).groups()
    assert table.averaged_after_s == 60 * int(minutes) + int(seconds)


def test_stated_average_frame_and_resolution():
    """The report's text: executed each 50 msec, average computation time 7 msec (Table 3);
    every printed figure is a multiple of 0.5 ms (the resolution the report's clock shows)."""
    tables = tr.load_tables()
    text = " ".join(SEED.read_text().split())
    assert "executed each 50 msec" in text and tables.frame_ms == 50.0 == tr.FRAME_MS
    assert "amounts to 7 msec, see Table 3" in text and tables.stated_average_ms == 7.0
    figures = np.concatenate([getattr(t, c) for t in (tables.table3, tables.table4)
                              for c in ("max_ms", "min_ms", "avg_ms")])
    assert tables.resolution_ms == 0.5 and np.all(figures * 2 == np.round(figures * 2))
    assert tr.quantise(figures, 0.5, "floor").tolist() == figures.tolist()


# ---------------------------------------------------------------- the accounting
@pytest.mark.parametrize("fast", [False, True], ids=["cpu", "fast"])
def test_hand_counted_frames(program, fast):
    """Hand count of cycles (docs/isa.md#cycles): a known instruction sequence gives its
    hand-counted cycles and time; the path taken (BAZ on the input) changes the count."""
    counts, _, mem = fly_program(program, [3, 0], fast=fast)
    assert counts[0].tolist() == [list(PART1_SQUARE), list(PART2), [0] * N_COUNTERS]
    assert counts[1].tolist() == [list(PART1_ZERO), list(PART2), [0] * N_COUNTERS]
    us = DEFAULT_TIMING.microseconds(counts)
    assert us[0, 0] == pytest.approx(9 * 0.9 + 6.3 + 0.1)
    assert us[1, 0] == pytest.approx(5 * 0.9) and us[:, 1] == pytest.approx([14 * 0.9] * 2)
    assert mem[program[2]["RESULT"]] == 3                # 0 squared, then counted up 3 times


def test_class_breakdown_from_the_profile(program):
    """Per class (docs/isa.md#classes): executions and time per frame from the per-address profile
    and the class of the word at each address; the classes' times add up to the frames'."""
    counts, profile, mem = fly_program(program, [3, 0, 5, 0])
    rows = {r.mnemonic: r for r in tr.class_breakdown(profile, mem, DEFAULT_TIMING, 4)}
    assert {k: v.executions for k, v in rows.items()} == {
        "LDA": 1, "BC": 1 + 3, "MUL": 0.5, "S": 0.5, "COPY": 0.5, "STA": 1, "LDX": 1,
        "IM": 3}                                          # BC: BAZ + 3 BIX per frame
    assert rows["MUL"].microseconds == pytest.approx(0.5 * (2 * 0.9 + 6.3))
    assert rows["S"].microseconds == pytest.approx(0.5 * (0.9 + 0.1))
    assert rows["IM"].cycles == 9
    total = sum(r.microseconds for r in rows.values())
    assert total == pytest.approx(DEFAULT_TIMING.microseconds(counts).sum() / 4)
    detail = tr.class_breakdown(profile, mem, DEFAULT_TIMING, 4, detail=True)
    assert {r.mnemonic: r.executions for r in detail} == {
        "LDA": 1, "BAZ": 1, "BIX": 3, "MUL": 0.5, "SALD": 0.5, "RCPY": 0.5, "STA": 1,
        "LDX": 1, "IM": 3}
    assert sum(r.microseconds for r in detail) == pytest.approx(total)


def test_per_program_split_adds_up(program):
    """The programs' instruction counts and times add up to the frame's (every frame)."""
    counts, profile, mem = fly_program(program, [7, 0] * 20)
    report = tr.account("test", counts, ("PART1", "PART2", "other"), np.array(["air"] * 40),
                        profile, mem, DEFAULT_TIMING)
    per_frame = profile.sum(axis=0)[Counter.INSTRUCTIONS]
    assert report.counts[:, :, Counter.INSTRUCTIONS].sum() == per_frame
    assert report.counts[:, :, Counter.INSTRUCTIONS].sum(axis=1).tolist() == [13, 10] * 20
    np.testing.assert_allclose(report.frame_us, report.microseconds.sum(axis=1))
    assert report.program_us(("PART1",)) == pytest.approx(report.microseconds[:, 0])


def test_profile_from_other_frames_is_refused(program):
    counts, profile, mem = fly_program(program, [7, 0] * 10)
    with pytest.raises(tr.TimingReportError, match="not from the same frames"):
        tr.account("test", counts[:-1], ("PART1", "PART2", "other"), np.array(["air"] * 19),
                   profile, mem, DEFAULT_TIMING)


# ---------------------------------------------------------------- the Table 3 layout
def test_bands_are_frames_mod_16():
    """Table 3 layout: band k holds the frames whose index is k mod 16; MAX, MIN, mean."""
    rng = np.random.default_rng(3)
    frame_ms = rng.uniform(4, 9, 16 * 7 + 5)          # bands 0-4 get 8 frames, 5-15 get 7
    stats = tr.band_statistics(frame_ms)
    for k in range(16):
        members = [ms for index, ms in enumerate(frame_ms) if index % 16 == k]
        assert stats.frames[k] == len(members) == (8 if k < 5 else 7)
        assert (stats.max_ms[k], stats.min_ms[k]) == (max(members), min(members))
        assert stats.avg_ms[k] == pytest.approx(sum(members) / len(members))
    with pytest.raises(tr.TimingReportError, match="16 bands"):
        tr.band_statistics(frame_ms[:15])


def test_quantisation_to_the_1975_clock():
    """0.5 ms: floor (a tick counter started on a tick), round, ceil; an exact multiple stays
    itself even when the float sum lands a hair below it."""
    ms = np.array([6.0, 6.0 - 1e-12, 6.49, 6.5, 6.74, 6.76])
    assert tr.quantise(ms, 0.5, "floor").tolist() == [6.0, 6.0, 6.0, 6.5, 6.5, 6.5]
    assert tr.quantise(ms, 0.5, "round").tolist() == [6.0, 6.0, 6.5, 6.5, 6.5, 7.0]
    assert tr.quantise(ms, 0.5, "ceil").tolist() == [6.0, 6.0, 6.5, 6.5, 7.0, 7.0]
    frames = np.tile([6.1, 6.2, 6.9, 8.6], 8)          # band k gets 6.1, 6.2, 6.9, 8.6 by k % 4
    q = tr.quantised_bands(frames, 0.5)
    assert q.max_ms.tolist() == [6.0, 6.0, 6.5, 8.5] * 4 and q.avg_ms.tolist() == q.max_ms.tolist()
    with pytest.raises(tr.TimingReportError, match="unknown quantisation"):
        tr.quantise(ms, 0.5, "nearest")


def test_frame_paths():
    """Freeze overrides everything; otherwise ground or air, +hold, +return-to-ground."""
    freeze = [1, 1, 0, 0, 0, 0, 0]
    hold = [1, 0, 1, 1, 0, 0, 0]
    rtg = [1, 0, 1, 0, 1, 0, 0]
    ground = [1, 1, 1, 0, 1, 1, 0]
    assert tr.frame_paths(freeze, hold, rtg, ground).tolist() == [
        "freeze", "freeze", "ground+hold+return-to-ground", "air+hold",
        "ground+return-to-ground", "ground", "air"]
    with pytest.raises(tr.TimingReportError, match="numbers of frames"):
        tr.frame_paths(freeze, hold, rtg, ground[:-1])


@pytest.mark.parametrize("scenario,runs", [
    ("liftoff", [("ground+hold", 21), ("ground", 119), ("air+hold", 21), ("air", 79)]),
    ("freeze", [("air", 60), ("freeze", 40), ("air", 140)]),
    ("return-to-ground", [("air", 160), ("ground+hold+return-to-ground", 10),
                          ("ground+hold", 11), ("ground", 59)]),
])
def test_paths_of_real_flights(scenario, runs):
    """The paths of the kinematic scenarios (12 s): the 21-frame hold at start-up on the ground
    and at each ground/air transition (docs/kss-system.md#ground-air-hold), freeze frames, the
    return-to-ground button; a frozen frame costs only the two programs' freeze tests and exits."""
    report = tr.from_flight(harness.fly(scenario, 12.0, profile=True), DEFAULT_TIMING)
    assert [(k, len(list(g))) for k, g in itertools.groupby(report.paths)] == runs
    rows = {row["path"]: row for row in report.path_rows()}
    assert list(rows) == list(dict.fromkeys(path for path, _ in runs))
    if "freeze" in rows:
        assert rows["freeze"]["instructions"]["MAINMN1"] == 4       # LDA, AND, BAZ, B *PROGRETN
        assert rows["freeze"]["instructions"]["LOOKY"] == 6 * 8     # MOTOUT's calls only
        assert rows["freeze"]["instructions"]["MOTOUT"] == pytest.approx(   # MOTOUT runs on
            rows["air"]["instructions"]["MOTOUT"], abs=8)                 # (limits: branches)
    for row in rows.values():
        mask = report.paths == row["path"]
        assert row["instructions"]["MAINMN2"] == pytest.approx(
            report.counts[mask, 1, Counter.INSTRUCTIONS].mean())


# ---------------------------------------------------------------- sensitivity
@pytest.mark.parametrize("parameter", sorted(tr.SENSITIVITY_PARAMETERS))
def test_sensitivity_value_reproduces_the_target(parameter):
    """The parameter value the sensitivity block states really gives the target time."""
    counts = np.array([2000, 5000, 100, 10, 300])
    value = tr.parameter_to_match(DEFAULT_TIMING, counts, parameter, 7000.0)
    model = TimingModel(**{**{p: getattr(DEFAULT_TIMING, p) for p in tr.SENSITIVITY_PARAMETERS},
                           parameter: value})
    assert model.microseconds(counts) == pytest.approx(7000.0)
    assert np.isnan(tr.parameter_to_match(DEFAULT_TIMING, np.array([1, 1, 0, 0, 0]),
                                          "mul_extra_us", 7000.0))


def test_sensitivity_block():
    """A frame of 4 instructions / 8 cycles, no MUL: the cycle time that makes 7 ms, no MUL
    value at all (None, valid JSON), 7 ms - 7.2 us left = so many instructions and cycles."""
    s = tr.sensitivity(DEFAULT_TIMING, np.array([4, 8, 0, 0, 0]), 7000.0)
    assert s["modelled_us"] == pytest.approx(7.2)
    assert s["parameters"]["cycle_us"]["to_match"] == pytest.approx(7000.0 / 8)
    assert s["parameters"]["mul_extra_us"] == {"model": 6.3, "to_match": None, "ratio": None}
    assert s["unaccounted_instructions"] == pytest.approx((7000.0 - 7.2) / 1.8)
    assert s["extra_cycles_per_instruction"] == pytest.approx((7000.0 - 7.2) / (4 * 0.9))
    assert s["uniform_factor"] == pytest.approx(7000.0 / 7.2)


# ---------------------------------------------------------------- the per-line profile
def test_listing_profile_counts_each_line(program):
    """--listing: each listing row with a word shows its address's executions over the flight
    and its modelled us per frame; rows without a word are kept as they are."""
    assembly, _, _ = program
    counts, profile, mem = fly_program(program, [3, 0, 0, 0])
    text = timing_listing.listing_profile(assembly, {"PROG": BASE}, profile, DEFAULT_TIMING, 4)
    lines = text.splitlines()

    def figures(source: str) -> list[str]:
        return next(line for line in lines if line.endswith(source)).split()[:2]

    assert figures("START    LDA      INPUT") == ["4", f"{2 * 0.9:.3f}"]     # 4 x 2 cycles / 4
    assert figures("MUL      INPUT") == ["1", f"{(2 * 0.9 + 6.3) / 4:.3f}"]  # input 3 only
    assert figures("LOOP     IM       RESULT") == ["12", f"{3 * 3 * 0.9:.3f}"]
    assert figures("FINISH   B        $") == ["0", "0.000"]                  # the frame end
    assert figures("PART2    LDX      M3")[0] == "4"
    assert figures("M3       DATA     -3") == ["0", "0.000"]                 # data, never run
    assert any(line.startswith(" " * 21 + " |") and "ASECT" in line for line in lines)
    profiled = [float(line.split()[1]) for line in lines[1:]
                if re.match(r"\s*\d+ +\d+\.\d+ \|", line)]
    assert sum(profiled) == pytest.approx(DEFAULT_TIMING.microseconds(counts).sum() / 4,
                                          abs=0.01)


# ---------------------------------------------------------------- the real programs
def test_per_program_split_on_a_real_frame():
    """One frame of the linked image (harness protocol, at rest in the air): the programs'
    instruction counts (MAINMN1, MAINMN2, LOOKY, EXEC, MOTOUT: the image's sections) add up to
    the frame's, nothing runs elsewhere, and LOOKY costs 8 instructions per call."""
    image = harness.build_image()
    m = Machine()
    m.mem[:] = image.memory
    m.mem[image.symbols["DISOP075"]] = 0x0008                 # bit 12 set: no return to ground
    m.enable_profile()
    m.p = harness.FRAME_START
    m.run(until=harness.FRAME_END, max_instructions=20_000)
    per = {name: m.profile[first:last + 1].sum(axis=0)
           for name, (first, last) in image.sections.items()}
    assert set(per) == {"MAINMN1", "MAINMN2", "LOOKY", "EXEC", "MOTOUT"}
    assert sum(int(c[Counter.INSTRUCTIONS]) for c in per.values()) == m.instructions
    assert all(c[Counter.INSTRUCTIONS] > 0 for c in per.values())
    assert per["LOOKY"][Counter.INSTRUCTIONS] % 8 == 0
    frame_us = sum(DEFAULT_TIMING.microseconds(c) for c in per.values())
    assert frame_us == pytest.approx(m.microseconds)
    listings = timing_listing.program_listings(image.sources, image.sections, m.profile,
                                               DEFAULT_TIMING, 1)
    executed = [int(line.split()[0]) for line in listings.splitlines()
                if re.match(r"\s*\d+ +\d+\.\d+ \|", line)]
    assert sum(executed) == m.instructions                      # every executed word is listed
    assert [line.split()[1] for line in listings.splitlines() if line.startswith("====")] == [
        "MAINMN1", "MAINMN2", "LOOKY", "EXEC", "MOTOUT"]


# ---------------------------------------------------------------- kss747 timing
@pytest.fixture(scope="module")
def liftoff_json():
    """``kss747 timing --json`` on 12 s of the kinematic liftoff (both holds, ground and air)."""
    result = CliRunner().invoke(cli, ["timing", "--scenario", "liftoff", "--seconds", "12",
                                       "--json"])
    assert result.exit_code == 0, result.output
    return json.loads(result.output, parse_constant=pytest.fail)       # no NaN / Infinity


def test_json_carries_the_numbers(liftoff_json):
    """--json: per frame and program instructions, cycles and microseconds (the model's time of
    those counts), the 16 bands computed from the frames, the class breakdown adding up to the
    frames, the model's parameters, Table 3 as printed."""
    data = liftoff_json
    assert data["frames"] == 240 and data["scenario"] == "liftoff"
    assert data["programs"] == ["MAINMN1", "MAINMN2", "LOOKY", "EXEC", "MOTOUT", "other"]
    assert data["model"]["cycle_us"] == DEFAULT_TIMING.cycle_us
    per = data["per_frame"]["programs"]
    for name in data["programs"]:
        counts = np.stack([per[name][k] for k in ("instructions", "cycles", "muls", "divs",
                                                  "shifts")], axis=1)
        np.testing.assert_allclose(per[name]["microseconds"],
                                   [DEFAULT_TIMING.microseconds(c) for c in counts])
    frame_us = np.sum([per[name]["microseconds"] for name in data["programs"]], axis=0)
    np.testing.assert_allclose(data["per_frame"]["frame_microseconds"], frame_us)
    bands = data["bands"]["modelled"]
    assert len(bands) == 16 == len(data["bands"]["table3"]) == len(data["bands"]["quantised"])
    for k, band in enumerate(bands):
        members = frame_us[k::16] / 1000
        assert band["frames"] == len(members) == 15
        assert band["max_ms"] == pytest.approx(members.max())
        assert band["avg_ms"] == pytest.approx(members.mean())
    assert data["bands"]["table3"][0] == {"band": 0, "max_ms": 9.0, "min_ms": 6.0, "avg_ms": 7.0}
    assert sum(c["microseconds"] for c in data["classes"]) == pytest.approx(frame_us.mean())
    assert {c["mnemonic"] for c in data["classes"]} >= {"LDA", "STA", "MUL", "DIV", "COPY"}
    assert {c["mnemonic"] for c in data["mnemonics"]} >= {"RCPY", "SALD", "BIX", "RD", "BAZ"}
    assert sum(c["executions"] for c in data["mnemonics"]) == pytest.approx(
        sum(c["executions"] for c in data["classes"]))
    assert [p["path"] for p in data["paths"]] == ["ground+hold", "ground", "air+hold", "air"]
    assert data["per_frame"]["path"][:22] == ["ground+hold"] * 21 + ["ground"]
    sens = data["sensitivity"]
    assert sens["target_us"] == 7000.0 and sens["modelled_us"] == pytest.approx(frame_us.mean())


def test_text_prints_both_tables():
    """kss747 timing prints the Table 3 layout and the Table 4 comparison."""
    result = CliRunner().invoke(cli, ["timing", "--scenario", "rest", "--seconds", "1"])
    assert result.exit_code == 0, result.output
    out = result.output
    assert "TIMING FOR SYSTEM 'KSS747'" in out and "BAND MAX MIN AVG (IN MSEC)" in out
    assert "Beside Table 3 (TIMING FOR SYSTEM '4089'" in out
    assert "Beside Table 4 (TIMING FOR SYSTEM '408F'" in out
    rows = [line for line in out.splitlines() if re.match(r"#\d\d ", line)]
    assert [r[:3] for r in rows[:16]] == [f"#{k:02d}" for k in range(16)]
    assert "09.0 06.0 07.0" in rows[16]                       # band #00 of Table 3, as printed
    assert "Sensitivity" in out and "cycle_us" in out


def test_listing_written_and_errors_are_one_line(tmp_path):
    """--listing writes the per-line profile whole; bad paths and scenarios: one message."""
    out = tmp_path / "profile.txt"
    result = CliRunner().invoke(cli, ["timing", "--scenario", "rest", "--seconds", "1",
                                       "--listing", str(out)])
    assert result.exit_code == 0, result.output
    text = out.read_text()
    assert "==== MAINMN1" in text and "MAINMN1  LDA    ACTFLG04" in text
    for args, message in (
            (["--listing", str(tmp_path / "no" / "x.txt")], "does not exist"),
            (["--scenario", "no-such-scenario"], "no-such-scenario"),
            (["--seconds", "0.5"], "0.5")):
        result = CliRunner().invoke(cli, ["timing", *args])
        assert result.exit_code != 0 and message in result.output
        assert "Traceback" not in result.output


def test_flight_counts_are_the_frames_own():
    """fly(..., profile=True): frame 0's per-program counters are what running that frame by
    hand with Machine.run counts at the sections' addresses, and the profile is the flight's."""
    flight = harness.fly("rest", 1.0, profile=True)
    image = harness.build_image()
    m = Machine()
    m.mem[:] = image.memory
    addresses, words = flight.input_words
    m.mem[addresses] = words[0]
    m.enable_profile()
    m.p = harness.FRAME_START
    m.run(until=harness.FRAME_END, max_instructions=20_000)
    by_hand = [m.profile[first:last + 1].sum(axis=0) for first, last in image.sections.values()]
    assert flight.range_names == (*image.sections, "other")
    np.testing.assert_array_equal(flight.counts[0, :-1], by_hand)
    np.testing.assert_array_equal(flight.profile.sum(axis=0), flight.counts.sum(axis=(0, 1)))
    assert harness.fly("rest", 1.0).profile is None
    executed = np.nonzero(flight.profile[:, Counter.INSTRUCTIONS])[0]   # classes read from the
    np.testing.assert_array_equal(flight.memory[executed], image.memory[executed])  # code as linked


def test_readme_excerpt_is_what_the_command_prints():
    """docs/timing.md (Timing against Tables 3 and 4): every line of the excerpt is a line of
    ``kss747 timing`` (default scenario and duration)."""
    section = (Path(__file__).resolve().parents[2] / "docs" / "timing.md").read_text()
    excerpt = section.split("```\n")[1].split("```")[0]
    result = CliRunner().invoke(cli, ["timing"])
    assert result.exit_code == 0, result.output
    printed = set(result.output.splitlines())
    shown = [line for line in excerpt.splitlines() if line != "..."]
    assert len(shown) > 40 and [line for line in shown if line not in printed] == []


def test_a_listing_on_standard_output_is_alone_there(tmp_path):
    """Defect: `kss747 timing --listing -` wrote the per-line profile and the report both to
    standard output, one after the other; as for `fly` (docs/reliability.md#outputs), stdout now
    holds the file alone and the report goes to stderr."""
    result = CliRunner().invoke(cli, ["timing", "--scenario", "rest", "--seconds", "0.8",
                                       "--listing", "-"])
    assert result.exit_code == 0, result.output
    assert result.stdout.startswith("==== MAINMN1") and "kss747 timing:" not in result.stdout
    assert result.stderr.startswith("kss747 timing: scenario rest")
