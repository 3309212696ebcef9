"""The audit as text (``audit_text``), as JSON (``audit_json``) and as the annotated listing
(``listing``): what ``kss747 audit`` prints and writes."""
from __future__ import annotations

from collections.abc import Callable

from kss747 import scenario_params
from kss747.audit import Audit
from kss747.audit import headroom as hr
from kss747.audit import lines as ln
from kss747.audit import quantisation as qn
from kss747.frame import FRAME_S

TOP = 25
"""Rows of the headroom and quantisation tables in the text (the JSON has every one)."""
NOTE_WIDTH = 22


def audit_json(a: Audit, seconds: float) -> dict:
    """``{"scenario", "seconds", "frames", "interpreter", "params", "totals", "headroom":
    {SYMBOL: {...}}, "overflow": [{...}], "quantisation": {SYMBOL: {...}}, "rules"}``: every
    variable and every address that set OV (``Headroom`` / ``Overflow`` / ``Quantisation``
    ``.as_json``)."""
    return {"scenario": a.scenario, "seconds": seconds, "frames": a.frames,
            "interpreter": a.interpreter, "params": dict(a.params), "totals": dict(a.totals),
            "headroom": {s: h.as_json() for s, h in a.headroom.items()},
            "overflow": [o.as_json() for o in a.overflow],
            "quantisation": {s: q.as_json() for s, q in a.quantisation.items()},
            "rules": {"near": hr.NEAR, "quantisation_min_frames": qn.MIN_FRAMES}}


def _more(shown: int, total: int) -> list[str]:
    return [f"  ... {total - shown} more (kss747 audit --json lists every one)"] \
        if total > shown else []


def _headroom_lines(a: Audit) -> list[str]:
    rows = [h for h in a.headroom.values() if h.kind in hr.SCALED]
    out = [(f"headroom: largest |word| / 32768 (a pair: its high word; its low word's row the "
           f"32-bit pair), frames at >= {hr.NEAR:.0%} of full scale"),
           f"  {'symbol':9} {'role':6} {'max':>8} {'near':>6} {'at s':>8} {'value':>12} unit"]
    for h in rows[:TOP]:
        out.append(f"  {h.symbol:9} {h.role:6} {h.max_fraction:8.2%} {h.frames_near:6d} "
                   f"{h.frame * FRAME_S:8.2f} {h.max_si:+12.5g} {h.unit}"
                   + (" (sine/cosine: +1 is 7FFF)" if hr.bounded_by_scale(h.symbol) else ""))
    return out + _more(min(TOP, len(rows)), len(rows))


def _overflow_lines(a: Audit) -> list[str]:
    t = a.totals
    out = [(f"overflow: {t['addresses']} address(es) set OV: {t['value']} value overflow(s) at "
           f"{t['value_addresses']} address(es), {t['low-word']} low-word carries, "
           f"{t['compare']} CP comparisons (rule: docs/fixed-point-audit.md)")]
    if not a.overflow:
        return out + ["  none: no instruction set OV"]
    out.append(f"  {'addr':4} {'program':8} {'line':>5} {'count':>7} {'kind':8} {'shifts':>6}  "
               "source")
    for o in a.overflow:
        line = o.line
        where = f"{line.program:8} {line.line:5d}" if line else f"{'-':8} {'-':>5}"
        source = " ".join(line.text.split()) if line else o.instruction
        out.append(f"  {o.address:04X} {where} {o.count:7d} {o.kind:8} {o.shift_losses:6d}  "
                   f"{source}")
    return out


def _quantisation_lines(a: Audit) -> list[str]:
    rows = list(a.quantisation.values())
    kinds = {k: sum(1 for q in rows if q.kind == k) for k in qn.KINDS}
    out = ["quantisation: emulator - as-programmed float model (kss747.reference); kinds: "
           + ", ".join(f"{k} {n}" for k, n in kinds.items()),
           (f"  {'symbol':9} {'max LSB':>8} {'rms LSB':>8} {'max SI':>11} {'unit':7} "
           f"{'kind':11} lines")]
    for q in rows[:TOP]:
        where = ", ".join(f"{line.program} {line.line}" for line in q.lines) or "-"
        out.append(f"  {q.symbol:9} {q.max_lsb:8.2f} {q.rms_lsb:8.2f} {q.max_si:11.4g} "
                   f"{q.unit:7} {q.kind:11} {where}")
    return out + _more(min(TOP, len(rows)), len(rows))


def headline(a: Audit) -> str:
    """The first finding: the value overflows, or that there are none."""
    found = a.value_overflows
    if not found:
        return (f"value overflows : none ({a.totals['addresses']} address(es) set OV, every one "
                "a low-word carry or a CP comparison)")
    where = "; ".join(f"{o.address:04X} {o.line.program} line {o.line.line}" if o.line
                      else f"{o.address:04X}" for o in found)
    return f"VALUE OVERFLOWS : {sum(o.count for o in found)} at {len(found)} address(es): {where}"


def audit_text(a: Audit) -> str:
    """The three tables, headed by the scenario and the headline."""
    head = [(f"kss747 audit: scenario {a.scenario}, {a.frames} frames x 50 ms = "
            f"{a.frames * FRAME_S:g} s (profiled, {a.interpreter} engine)")]
    if a.params:
        head.append(f"parameters      : {scenario_params.assigned(a.params)}")
    worst = hr.tightest(a.headroom)
    head.append(headline(a))
    if worst is not None:
        head.append(f"closest to full : {worst.symbol} {worst.max_fraction:.2%} of full scale "
                    f"at {worst.frame * FRAME_S:.2f} s (sines and cosines aside)")
    return "\n\n".join(["\n".join(head), "\n".join(_headroom_lines(a)),
                        "\n".join(_overflow_lines(a)), "\n".join(_quantisation_lines(a))])


def _note(a: Audit, lines) -> Callable[[int], str]:
    """The note of one address: its OV count and kind, and the headroom of the word it
    stores (an STA of a variable)."""
    counted = {o.address: o for o in a.overflow}

    def note(address: int) -> str:
        o = counted.get(address)
        count = f"{o.count:6d} {o.kind:8}" if o else f"{'':15}"
        line = lines.get(address)
        h = None
        if line is not None and line.mnemonic == "STA":
            h = a.headroom.get(line.operand.split(",")[0])
        room = f"{h.max_fraction:6.1%}" if h is not None else ""
        return f"{count} {room:>6}"
    return note


def annotated_listing(a: Audit, image) -> str:
    """The listings of the image's programs (MAINMN1, MAINMN2, LOOKY, EXEC, MOTOUT), each row
    that holds a word annotated with the times its address set OV, the kind, and for an STA
    of a variable that word's largest share of full scale over the flight."""
    lines = ln.program_lines(image)
    note = _note(a, lines)
    parts = [(f"{'OV':>6} {'KIND':8} {'MAX':>6} | fixed-point audit of {a.scenario}, "
             f"{a.frames} frames: the times each word set OV and the kind, and for an STA of "
             "a variable the largest |word| / 32768 it stored")]
    for name, assembly in ln.assemblies(image.sources, image.sections).items():
        first, last = image.sections[name]
        parts.append(f"==== {name}, {first:04X}-{last:04X}")
        parts.append(ln.annotated(assembly, {name: first}, note, NOTE_WIDTH))
    return "\n".join(parts) + "\n"
