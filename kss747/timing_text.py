"""A ``kss747.timing_report.TimingReport`` as text (``format_text``: Tables 3 and 4 beside the
model, the class breakdown, the sensitivity) and as JSON (``to_json``, ``kss747 timing
--json``)."""
from __future__ import annotations

import textwrap
from dataclasses import asdict
from typing import Mapping

import numpy as np

from kss747 import output_timing, scenario_params
from kss747.frame import FRAME_S
from kss747.timing_report import (
    BANDS,
    FRAME_MS,
    MOTION_PROGRAMS,
    QUANTISATION_NOTE,
    SENSITIVITY_PARAMETERS,
    TimingReport,
)
from sigma2.state import Counter


def _duration(seconds: float) -> str:
    minutes, rest = divmod(int(round(seconds)), 60)
    return f"-AVERAGE AFTER {minutes:02d} MINUTES {rest:02d} SECONDS-"


def _ms(value: float) -> str:
    return f"{value:04.1f}"


def _table3_lines(report: TimingReport) -> list[str]:
    """The emulated frame in the Table 3 layout (quantised), then beside Table 3 as printed."""
    t3, b, q = report.tables.table3, report.bands, report.quantised
    stated = report.tables.stated_average_ms
    lines = [f"TIMING FOR SYSTEM 'KSS747' (emulated: {' + '.join(report.programs)}; "
             f"quantised to {report.tables.resolution_ms} ms, {report.quantisation})",
             _duration(report.frames * FRAME_S), "BAND MAX MIN AVG (IN MSEC)"]
    lines += [f"#{k:02d} {_ms(q.max_ms[k])} {_ms(q.min_ms[k])} {_ms(q.avg_ms[k])}"
              for k in range(BANDS)]
    lines += ["", f"Beside Table 3 (TIMING FOR SYSTEM '{t3.system}', report line "
              f"{t3.source_line}, {t3.averaged_after_s} s): modelled ms exact, printed ms, "
              "ratio modelled/printed, share of the 50 ms frame",
              "BAND   MODEL MAX   MIN   AVG | TABLE 3 MAX  MIN  AVG | RATIO MAX  MIN  AVG "
              "| SHARE MODEL T3"]
    for k in range(BANDS):
        lines.append(
            f"#{k:02d} {b.frames[k]:5d}x {b.max_ms[k]:5.2f} {b.min_ms[k]:5.2f} {b.avg_ms[k]:5.2f}"
            f" |        {_ms(t3.max_ms[k])} {_ms(t3.min_ms[k])} {_ms(t3.avg_ms[k])}"
            f" |      {b.max_ms[k] / t3.max_ms[k]:4.2f} {b.min_ms[k] / t3.min_ms[k]:4.2f}"
            f" {b.avg_ms[k] / t3.avg_ms[k]:4.2f} |      {b.avg_ms[k] / FRAME_MS:5.1%}"
            f" {t3.avg_ms[k] / FRAME_MS:5.1%}")
    mean_ms = report.frame_us.mean() / 1000.0
    return lines + output_timing.lines(report, output_timing.split(report, report.looky_calls)) + [
        f"all frames: modelled {mean_ms:.3f} ms; Table 3 AVG column mean {t3.avg_ms.mean():.3f} "
        f"ms, the report's text {stated} ms; ratio {mean_ms / stated:.3f}",
        f"quantisation: {QUANTISATION_NOTE}"]


def _table4_lines(report: TimingReport) -> list[str]:
    """Table 4 per band beside the modelled frame on the ground and beside Table 3."""
    t3, t4 = report.tables.table3, report.tables.table4
    c = report.table4_comparison()
    lines = [f"Beside Table 4 (TIMING FOR SYSTEM '{t4.system}', whole system, aircraft on "
             f"ground; modelled from {c['frames_used']} frames)",
             "BAND  T4 AVG | MODEL MOTION  SHARE  LEFT FOR FLIGHT | T3 AVG  SHARE  LEFT"]
    for k in range(BANDS):
        lines.append(f"#{k:02d}   {_ms(t4.avg_ms[k])} |      {c['modelled_ms'][k]:6.3f} "
                     f"{c['modelled_share'][k]:6.1%}          {c['left_for_flight_ms'][k]:6.2f}"
                     f" |   {_ms(t3.avg_ms[k])} {c['table3_share'][k]:6.1%} "
                     f"{c['left_after_table3_ms'][k]:5.1f}")
    t4_mean, model_mean, t3_mean = t4.avg_ms.mean(), np.mean(c["modelled_ms"]), t3.avg_ms.mean()
    return lines + [f"mean  {t4_mean:5.2f} |      {model_mean:6.3f} {model_mean / t4_mean:6.1%}"
                    f"          {t4_mean - model_mean:6.2f} |   {t3_mean:4.2f} "
                    f"{t3_mean / t4_mean:6.1%} {t4_mean - t3_mean:5.1f}"]


def _breakdown_lines(report: TimingReport) -> list[str]:
    """Per program, per instruction class and per path, mean per frame."""
    lines = ["Per program (mean per frame): instructions, cycles, MUL, DIV, shift positions, "
             "us, ms"]
    mean_counts, mean_us = report.counts.mean(axis=0), report.microseconds.mean(axis=0)
    for name, c, us in zip(report.programs, mean_counts, mean_us):
        lines.append(f"  {name:<8} {c[Counter.INSTRUCTIONS]:9.1f} {c[Counter.CYCLES]:9.1f} "
                     f"{c[Counter.MUL]:7.1f} {c[Counter.DIV]:6.1f} {c[Counter.SHIFT]:7.1f} "
                     f"{us:10.1f} {us / 1000:7.3f}")
    lines += ["", "Per instruction class (mean per frame): executions, cycles, us, share of "
              "the frame"]
    total_us = report.frame_us.mean()
    lines += [f"  {r.mnemonic:<5} {r.executions:9.1f} {r.cycles:9.1f} {r.microseconds:10.1f} "
              f"{r.microseconds / total_us:6.1%}" for r in report.classes]
    items = ", ".join(f"{r.mnemonic}\xa0{r.executions:.2f}" for r in report.mnemonics)
    lines += [line.replace("\xa0", " ") for line in textwrap.wrap(
        f"By mnemonic (executions per frame): {items}", 96, subsequent_indent="  ")]
    lines += ["", "Per path: frames; mean instructions per frame per program; mean ms"]
    for row in report.path_rows():
        per = "  ".join(f"{name} {n:.0f}" for name, n in row["instructions"].items())
        lines.append(f"  {row['path']:<16} {row['frames']:6d}  {per}  "
                     f"{sum(row['microseconds'].values()) / 1000:.3f} ms")
    return lines


def _sensitivity_lines(report: TimingReport) -> list[str]:
    """What would make the mean frame take Table 3's time, and the band spreads."""
    s, b, t3 = report.sensitivity, report.bands, report.tables.table3
    lines = [f"Sensitivity: what would make the mean frame ({s['modelled_us'] / 1000:.3f} ms) "
             f"take Table 3's {s['target_us'] / 1000:g} ms (one parameter changed at a time)"]
    for name, row in s["parameters"].items():
        if row["to_match"] is None:
            lines.append(f"  {name:<19} model {row['model']:6.2f} us -> no value: none ran")
            continue
        ratio = "" if row["ratio"] is None else f" (x{row['ratio']:.2f})"
        lines.append(f"  {name:<19} model {row['model']:6.2f} us -> {row['to_match']:8.3f} us"
                     f"{ratio}")
    spread, printed = b.max_ms - b.min_ms, t3.max_ms - t3.min_ms
    return lines + [
        f"  all times x{s['uniform_factor']:.3f}",
        f"  or {s['extra_cycles_per_instruction']:.2f} more memory cycles for every instruction",
        f"  or {s['unaccounted_us'] / 1000:.3f} ms of other work per frame: about "
        f"{s['unaccounted_instructions']:.0f} instructions at this flight's "
        f"{s['us_per_instruction']:.2f} us per instruction",
        f"  band MAX - MIN: modelled {spread.min():.3f}..{spread.max():.3f} ms, Table 3 "
        f"{printed.min():.1f}..{printed.max():.1f} ms; band AVG: modelled "
        f"{b.avg_ms.min():.3f}..{b.avg_ms.max():.3f} ms, Table 3 "
        f"{t3.avg_ms.min():.1f}..{t3.avg_ms.max():.1f} ms"]


def format_text(report: TimingReport) -> str:
    """Both tables and the breakdowns, as ``kss747 timing`` prints them."""
    scenario = scenario_params.titled(report.scenario, report.params)
    head = [f"kss747 timing: scenario {scenario}, {report.frames} frames of {FRAME_MS:g} ms; "
            f"{report.model.describe()}"]
    blocks = (head, _table3_lines(report), _table4_lines(report), _breakdown_lines(report),
              _sensitivity_lines(report))
    return "\n\n".join("\n".join(block) for block in blocks) + "\n"


def to_json(report: TimingReport, extra: Mapping[str, object] | None = None) -> dict:
    """Everything of the report as JSON-ready data (``kss747 timing --json``)."""
    programs = {name: {"instructions": report.counts[:, i, Counter.INSTRUCTIONS].tolist(),
                       "cycles": report.counts[:, i, Counter.CYCLES].tolist(),
                       "muls": report.counts[:, i, Counter.MUL].tolist(),
                       "divs": report.counts[:, i, Counter.DIV].tolist(),
                       "shifts": report.counts[:, i, Counter.SHIFT].tolist(),
                       "microseconds": report.microseconds[:, i].tolist()}
                for i, name in enumerate(report.programs)}
    t3 = report.tables.table3
    split = output_timing.split(report, report.looky_calls)
    return {
        "scenario": report.scenario, "params": dict(report.params), "frames": report.frames,
        "frame_ms": FRAME_MS,
        **(extra or {}),
        "model": {**{name: getattr(report.model, name) for name in SENSITIVITY_PARAMETERS},
                  "describe": report.model.describe()},
        "programs": list(report.programs),
        "summary": {"frame_ms": report.frame_us.mean() / 1000.0,
                    "motion_programs": list(MOTION_PROGRAMS),
                    **output_timing.summary(report, split),
                    "looky_calls": dict(report.looky_calls),
                    "table3_stated_ms": report.tables.stated_average_ms,
                    "table3_avg_column_mean_ms": float(t3.avg_ms.mean())},
        "per_frame": {"path": report.paths.tolist(), "programs": programs,
                      "frame_microseconds": report.frame_us.tolist(),
                      "motion_microseconds": split.motion.tolist(),
                      "output_microseconds": split.output.tolist()},
        "bands": {"modelled": report.bands.rows(), "quantised": report.quantised.rows(),
                  "table3": [{"band": k, "max_ms": t3.max_ms[k], "min_ms": t3.min_ms[k],
                              "avg_ms": t3.avg_ms[k]} for k in range(BANDS)]},
        "quantisation": {"step_ms": report.tables.resolution_ms, "mode": report.quantisation,
                         "note": QUANTISATION_NOTE},
        "table4_comparison": report.table4_comparison(),
        "classes": [asdict(r) for r in report.classes],
        "mnemonics": [asdict(r) for r in report.mnemonics],
        "paths": report.path_rows(),
        "sensitivity": report.sensitivity,
        "source": report.tables.source,
    }
