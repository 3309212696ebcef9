"""The fixed-point audit (docs/fixed-point-audit.md): OV and shift-loss events per address
counted alike by every engine that counts, classified by the one rule of
``kss747.audit.overflow``, a planted constant's overflow named at its listing line, the headroom
and quantisation tables, and ``kss747 audit`` (JSON shape, the annotated listing, bad input)."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from kss747 import audit, compare, harness
from kss747 import variables as V
from kss747.audit import columns as audit_columns
from kss747.audit import headroom as hr
from kss747.audit import lines as ln
from kss747.audit import overflow as ov
from kss747.audit import quantisation as qn
from kss747.audit import report
from kss747.cli import cli
from kss747.dec_constants import patched_image
from sigma2 import Machine, semantics, tiers
from sigma2.frames import run_frames
from sigma2.state import MAX_BUDGET

PLANT = (("KP2", -0.49),)
"""KP2 (MAINMN1 line 360, the pitch washout's position gain) with its sign turned: theta_hp
diverges in ``liftoff`` and its double-precision sum overflows from about frame 160 on."""
PLANTED_LINE = ("MAINMN1", 200, "RADDC  E,A")
"""The RADDC that adds the carry into MPITCHM's high word (Part 1 line 200): its OV is the
value of theta_hp not fitting its word."""


def kss747(*args):
    return CliRunner().invoke(cli, ["audit", *args])


def _window(image, scenario: str, first: int, last: int, fast: bool,
            translate_after: int = 0) -> Machine:
    """A machine that flew ``scenario``'s frames 0..first-1 unprofiled (fast), then first..last-1
    profiled on the reference (``fast=False``) or the fast path (translated from its first
    instruction, or after ``translate_after``)."""
    addresses, words = harness.input_words(scenario, last * 0.05)
    record = harness.symbol_addresses(V.RECORDED, image)
    m = Machine(translate_after=translate_after)
    m.mem[:] = image.memory
    frame = (harness.FRAME_START, harness.FRAME_END)
    if first:
        run_frames(m, *frame, addresses, words[:first], record, fast=True)
    m.enable_profile()
    run_frames(m, *frame, addresses, words[first:last], record, fast=fast)
    return m


@pytest.mark.parametrize("scenario, plant, first, last", [("aileron-step", (), 0, 40),
                                                          ("liftoff", PLANT, 150, 190)])
def test_every_counting_engine_counts_the_same_events_per_address(scenario, plant, first, last):
    """semantics.execute_counted is the one statement: cpu.py, the profiled compiled loop and
    the profiled translated code count the same OV and shift-loss events at every address (the
    planted window holds every kind: low-word carries, CP comparisons, value overflows, shift
    losses)."""
    image = patched_image(plant)
    fast = _window(image, scenario, first, last, True)
    assert tiers.ran_translated(fast)
    interpreted = _window(image, scenario, first, last, True, MAX_BUDGET)
    assert not tiers.translates(interpreted)
    reference = _window(image, scenario, first, last, False)
    for engine in (fast, interpreted):
        np.testing.assert_array_equal(engine.events, reference.events)
        np.testing.assert_array_equal(engine.profile, reference.profile)
    assert fast.events.shape[1] == semantics.N_EVENTS
    kinds = {ov.event_kind(image.memory, int(a)) for a in np.flatnonzero(fast.events[:, 0])}
    assert len(np.flatnonzero(fast.events[:, 0])) >= 20
    if plant:
        assert kinds == set(ov.KINDS)
        assert fast.events[:, ov.SHIFT_LOSS].sum() > 0


def test_the_rule_classifies_the_words_of_the_image():
    """ADD low / RADDC high (Part 1 line 186, MOTOUT's 32-bit SUB with borrow) are low-word
    carries, a CP a comparison, the RADDC of a high word and the SALS of MAINMN2 values."""
    image = harness.build_image()
    lines = ln.program_lines(image)
    by_line = {(line.program, line.line): a for a, line in lines.items()}
    memory = image.memory
    assert ov.event_kind(memory, by_line["MAINMN1", 186]) == "low-word"      # ADD MPITCHDL
    assert ov.carry_taken_at(memory, by_line["MAINMN1", 186]) == by_line["MAINMN1", 190]
    assert ov.event_kind(memory, by_line["MAINMN1", 146]) == "compare"       # CP LTCNDT
    assert ov.event_kind(memory, by_line["MAINMN1", 200]) == "value"         # RADDC E,A
    assert ov.event_kind(memory, by_line["MAINMN1", 175]) == "value"         # RADD E,T
    assert ov.event_kind(memory, by_line["MAINMN2", 41]) == "value"          # SALS 1
    sub_nl = next(a for a, line in lines.items() if line.program == "MOTOUT"
                  and line.mnemonic == "SUB" and line.operand == "NL")
    assert ov.event_kind(memory, sub_nl) == "low-word"


@pytest.fixture(scope="module")
def planted():
    image = patched_image(PLANT)
    return audit.audit("liftoff", 12.0, image=image), image


def test_a_planted_constant_overflows_and_the_audit_names_its_line(planted):
    a, image = planted
    named = [(o.line.program, o.line.line, " ".join(o.line.text.split()[:2]))
             for o in a.value_overflows]
    assert (PLANTED_LINE[0], PLANTED_LINE[1], " ".join(PLANTED_LINE[2].split())) in named
    shifts = [o for o in a.value_overflows if o.shift_losses]
    assert shifts and all(o.line.mnemonic == "SALS" for o in shifts)
    assert a.totals["value"] == sum(o.count for o in a.value_overflows) > 0
    assert report.headline(a).startswith("VALUE OVERFLOWS")
    flight = harness.fly("liftoff", 12.0, image=image, profile=True)
    cols = audit_columns.flight_values(flight, image)
    assert cols["value_overflows"] == a.totals["value"]
    assert cols["first_value_overflow"].startswith(f"{a.value_overflows[0].address:04X} ")


def test_the_image_as_built_has_no_value_overflow_and_the_measured_addresses():
    """Zero is a result to show; a measurement on an independent CPU (20 s): about 100
    OV per address at 25 addresses of MAINMN1/2 in aileron-step, e.g. 206D 2074 212F 247F
    2523."""
    a = audit.audit("aileron-step", 20.0)
    assert a.value_overflows == () and a.totals["value"] == 0
    assert "value overflows : none" in report.headline(a)
    main = [o for o in a.overflow if o.line.program in ("MAINMN1", "MAINMN2")]
    assert len(main) == 25 and {o.kind for o in main} == {"low-word"}
    assert {0x206D, 0x2074, 0x212F, 0x247F, 0x2523} <= {o.address for o in main}
    assert all(40 <= o.count <= 150 for o in main)


def test_headroom_is_the_largest_word_over_full_scale(planted):
    a, _ = planted
    flight = harness.fly("liftoff", 12.0, image=patched_image(PLANT))
    for symbol in ("MPITCHM", "MXC", "UWD"):
        w = np.abs(V.signed_words(flight.words[symbol]))
        assert a.headroom[symbol].max_fraction == w.max() / 32768
        assert a.headroom[symbol].frames_near == int(np.sum(w >= hr.NEAR * 32768))
    low = a.headroom["MPITCHL"]
    high = V.signed_words(flight.words["MPITCHM"])
    pair = high * 65536 + flight.words["MPITCHL"].astype(np.int64)
    assert low.max_fraction == np.abs(pair).max() / 2**31 and low.pair == "MPITCHM"
    assert a.headroom["MPITCHM"].pair == "MPITCHL"
    shares = [h.max_fraction for h in a.headroom.values() if h.kind in hr.SCALED]
    assert shares == sorted(shares, reverse=True)
    worst = hr.tightest(a.headroom)                 # the sines and cosines aside (+1 = 7FFF)
    assert not hr.bounded_by_scale(worst.symbol) and hr.bounded_by_scale("CMROLLSM")
    assert worst.max_fraction == max(h.max_fraction for h in a.headroom.values()
                                     if h.kind in hr.SCALED and not hr.bounded_by_scale(h.symbol))


@pytest.mark.parametrize("kind, error, word", [
    ("rounding", np.full(100, 0.4), np.zeros(100)),
    ("deadband", np.r_[np.linspace(0, 5, 50), np.full(50, 5.0)], np.full(100, 7.0)),
    ("limit cycle", np.tile([1.0, -1.0], 50), np.tile([1.0, -1.0], 50)),
    ("drift", np.linspace(0, 10, 100), np.arange(100.0) * 3),
    ("bounded", np.tile([2.0, -1.0, 0.5, -2.0], 25), np.arange(100.0)),
])
def test_the_quantisation_rule_names_each_kind(kind, error, word):
    assert qn.error_kind(error, word, word - error) == kind


def test_quantisation_is_the_comparison_s_error_attributed_to_its_lines(planted):
    a, image = planted
    c = compare.compare_words("liftoff", compare.words_by_symbol(
        harness.fly("liftoff", 12.0, image=image).input_words[1]), image)
    for symbol in ("MXC", "MPITCHDD", "MPITCHL"):
        assert a.quantisation[symbol].max_lsb == c.rows[symbol].max_lsb
        assert a.quantisation[symbol].rms_lsb == c.rows[symbol].rms_lsb
    stores = [(line.program, line.line, line.mnemonic)
              for line in a.quantisation["MPITCHDM"].lines]
    assert stores == [("MAINMN1", 185, "MUL"), ("MAINMN1", 191, "STA")]
    assert set(a.quantisation) == set(c.rows)


def test_json_has_the_documented_shape_and_every_address():
    result = kss747("--scenario", "aileron-step", "--seconds", "3", "--json")
    assert result.exit_code == 0, result.output
    out = json.loads(result.output)
    assert set(out["headroom"]) == set(V.VARIABLES)
    for h in out["headroom"].values():
        assert {"max_fraction", "frames_near"} <= set(h) and 0 <= h["max_fraction"] <= 1
    flight = harness.fly("aileron-step", 3.0, profile=True)
    assert [o["address"] for o in out["overflow"]] and sorted(
        o["address"] for o in out["overflow"]) == [f"{a:04X}" for a in
                                                   np.flatnonzero(flight.events[:, 0])]
    for o in out["overflow"]:
        assert {"address", "program", "line", "source", "count", "kind"} <= set(o)
        assert o["kind"] in ov.KINDS and o["count"] == flight.events[int(o["address"], 16), 0]
    for q in out["quantisation"].values():
        assert {"max_lsb", "rms_lsb", "kind"} <= set(q) and q["kind"] in qn.KINDS


def test_the_annotated_listing_names_counts_and_headroom(tmp_path):
    path = tmp_path / "audit.lst"
    result = kss747("--scenario", "aileron-step", "--seconds", "3", "--listing", str(path))
    assert result.exit_code == 0, result.output
    text = path.read_text()
    flight = harness.fly("aileron-step", 3.0, profile=True)
    count = int(flight.events[0x206D, 0])
    row = next(r for r in text.splitlines() if "ADD    MPITCHDL" in r)
    assert row.split("|")[0].split() == [str(count), "low-word"]
    room = np.abs(V.signed_words(flight.words["MXC"])).max() / 32768
    row = next(r for r in text.splitlines() if r.endswith("STA    MXC"))
    assert row.split("|")[0].split() == [f"{room:.1%}"]
    assert text.count("==== ") == 5 and "==== MOTOUT" in text


def test_bad_input_is_one_error_line(tmp_path):
    result = kss747("--scenario", "no-such")
    assert result.exit_code == 1 and result.output.startswith("Error: unknown scenario")
    result = kss747("--seconds", "-1")
    assert result.exit_code == 2 and "Error: Invalid value for '--seconds'" in result.output
    result = kss747("--seconds", "0.07")
    assert result.exit_code == 1 and "Error:" in result.output and "50 ms" in result.output
    result = kss747("--scenario", "rest", "--param", "severity=3", "--seconds", "1")
    assert result.exit_code == 2 and "has no parameters" in result.output
    scenario = tmp_path / "s.csv"
    scenario.write_text("t\n0\n")
    before = scenario.read_bytes()
    result = kss747("--scenario", str(scenario), "--listing", str(scenario))
    assert result.exit_code == 1 and result.output.startswith("Error: ")
    assert scenario.read_bytes() == before
    result = kss747("--scenario", "rest", "--seconds", "1", "--listing",
                    str(tmp_path / "no" / "dir" / "x.lst"))
    assert result.exit_code == 1 and result.output.startswith("Error: ")
    assert "Traceback" not in result.output


def test_a_flight_without_the_profile_cannot_be_audited():
    with pytest.raises(audit.AuditError, match="profile"):
        audit.of_flight(harness.fly("rest", 0.5))


@pytest.mark.parametrize("block, args", [(0, []),
                                         (1, ["--scenario", "turbulence", "--param",
                                              "severity=6"])])
def test_readme_excerpts_are_what_the_command_prints(block, args):
    """The README's section on the audit and docs/fixed-point-audit.md#takeoff: every line of the
    takeoff's and the severe-turbulence flight's excerpts is a line of ``kss747 audit`` (60 s)."""
    root = Path(__file__).resolve().parents[3]
    readme = (root / "README.md").read_text()
    section = readme.split("\n## The fixed-point audit (`kss747 audit`)")[1].split("\n## ")[0]
    page = (root / "docs" / "fixed-point-audit.md").read_text().split('<a id="takeoff">')[1]
    shown = [line for text in (section, page)
             for line in text.split("```\n")[1 + 2 * block].split("```")[0].splitlines()]
    result = kss747(*args)
    assert result.exit_code == 0, result.output
    printed = set(result.output.splitlines())
    assert len(shown) >= 6 and [line for line in shown if line not in printed] == []
