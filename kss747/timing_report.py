"""Modelled CPU time of a flight beside the seed's Tables 3 and 4 (docs/timing.md).

Inputs, all from one flight (nothing here runs the machine): the per-frame counters per program
(``counts[frame, range, counter]``, counters in ``sigma2`` order: instructions, memory cycles,
MULs, DIVs, shift positions), the per-address profile of the same run (``profile[address,
counter]``, summed over the frames) with the memory it ran, the path of each frame, and a
``sigma2.timing.TimingModel`` (docs/isa.md#timing: an assumption, named in every report).

- ``load_tables``: the report's Tables 3 and 4 as printed (``kss747/data/timing_tables.json``);
- ``band_statistics``: the Table 3 layout, band k = the frames whose index is k mod 16;
- ``quantise``: the 0.5 ms resolution of the 1975 printout (floor: see ``QUANTISATION_NOTE``);
- ``frame_paths``: freeze, or ground / air with +hold, +return-to-ground, per frame;
- ``class_breakdown``: executions and time per instruction class or mnemonic (the profile);
- ``sensitivity``: the model parameter value that would make a frame take a target time;
- ``account`` / ``from_flight`` -> ``TimingReport`` (``format_text``, ``to_json``);
  ``listing_profile`` / ``program_listings``: the Appendix-B listing with executions and
  microseconds per line.
"""
from __future__ import annotations

import json
import math
import textwrap
from dataclasses import asdict, dataclass, field, fields, replace
from importlib import resources
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from kss747 import checks, notebook, output_timing, scenario_params
from kss747.audit.lines import annotated
from kss747.errors import TimingReportError
from kss747.frame import FRAME_S
from kss747.harness import Flight, build_image
from sigma2 import isa
from sigma2.asm import assemble_file, module_name
from sigma2.state import N_COUNTERS, Counter
from sigma2.timing import TimingModel

TABLES_FILE = "timing_tables.json"
BANDS = 16
"""Rows #00..#15 of Tables 3 and 4; band k holds the frames whose index is k mod 16."""
FRAME_MS = FRAME_S * 1000.0
MOTION_PROGRAMS = ("MAINMN1", "MAINMN2", "LOOKY")
"""The motion programs proper: Appendix B and the sine/cosine routine they call (its calls
from MOTOUT, the output program, are MOTOUT's: ``kss747.output_timing``)."""
QUANTISATION = ("floor", "round", "ceil")
QUANTISATION_NOTE = (
    "Every figure of Tables 3 and 4 is a multiple of 0.5 ms, so the 1975 timing program read a "
    "0.5 ms clock. A tick counter read at the start and the end of a computation counts the tick "
    "edges passed: floor(t / 0.5 ms) when the computation starts on a tick (the 50 ms frame is "
    "100 ticks of such a clock), floor or floor + 1 when the clock runs free. The printed AVG "
    "figures are multiples of 0.5 ms too, so the average was quantised as well. Default: floor "
    "per frame, and floor of the mean of the quantised frames.")
SENSITIVITY_PARAMETERS = tuple(f.name for f in fields(TimingModel))
"""The TimingModel parameters (docs/isa.md#timing): cycle_us, mul_extra_us, div_extra_us,
shift_us_per_count."""


# ---------------------------------------------------------------- Tables 3 and 4 as printed
@dataclass(frozen=True)
class PrintedTable:
    """One timing printout of the report: 16 bands of MAX, MIN, AVG in ms."""

    system: str
    caption: str
    header: tuple[str, ...]
    source_line: int               # line of "TIMING FOR SYSTEM" in asm/original/baarspul-1975.txt
    averaged_after_s: int
    max_ms: np.ndarray
    min_ms: np.ndarray
    avg_ms: np.ndarray


@dataclass(frozen=True)
class Tables:
    """The report's Tables 3 (system '4089', motion program) and 4 ('408F', whole system)."""

    table3: PrintedTable
    table4: PrintedTable
    frame_ms: float
    stated_average_ms: float       # "the average computation time ... amounts to 7 msec"
    resolution_ms: float
    source: str


def load_tables() -> Tables:
    """Read ``kss747/data/timing_tables.json`` (the report's Tables 3 and 4 as printed)."""
    data = json.loads(resources.files("kss747").joinpath("data", TABLES_FILE).read_text())

    def table(d: dict) -> PrintedTable:
        return PrintedTable(d["system"], d["caption"], tuple(d["header"]), d["source_line"],
                            d["averaged_after_s"], *(np.array(d[k], dtype=float)
                                                     for k in ("max_ms", "min_ms", "avg_ms")))
    return Tables(table(data["table3"]), table(data["table4"]), data["frame_ms"],
                  data["stated_average_ms"], data["resolution_ms"], data["_source"])


# ---------------------------------------------------------------- the Table 3 layout
@dataclass(frozen=True)
class BandStats:
    """MAX, MIN, AVG (ms) of the frames of each band (index mod 16), and how many frames."""

    frames: np.ndarray
    max_ms: np.ndarray
    min_ms: np.ndarray
    avg_ms: np.ndarray

    def rows(self) -> list[dict]:
        return [{"band": k, "frames": int(self.frames[k]), "max_ms": float(self.max_ms[k]),
                 "min_ms": float(self.min_ms[k]), "avg_ms": float(self.avg_ms[k])}
                for k in range(len(self.frames))]


def band_statistics(frame_ms: np.ndarray, bands: int = BANDS) -> BandStats:
    """Band k = frames k, k + 16, k + 32, ...: their maximum, minimum and mean time."""
    frame_ms = np.asarray(frame_ms, dtype=np.float64)
    if len(frame_ms) < bands:
        raise TimingReportError(f"{len(frame_ms)} frames do not fill the {bands} bands of "
                                f"Table 3: fly at least {bands * FRAME_S:g} s")
    groups = [frame_ms[k::bands] for k in range(bands)]
    return BandStats(np.array([len(g) for g in groups]), np.array([g.max() for g in groups]),
                     np.array([g.min() for g in groups]), np.array([g.mean() for g in groups]))


def quantise(ms, step_ms: float, mode: str = "floor") -> np.ndarray:
    """Times in ms to multiples of ``step_ms`` (``QUANTISATION_NOTE``); values are first rounded
    to 1e-9 ms so that a time the model makes exactly 6.0 ms is not floored to 5.5."""
    if mode not in QUANTISATION:
        raise TimingReportError(f"unknown quantisation {mode!r} (one of {', '.join(QUANTISATION)})")
    ticks = np.round(np.asarray(ms, dtype=np.float64) / step_ms, 9)
    return getattr(np, mode)(ticks) * step_ms


def quantised_bands(frame_ms: np.ndarray, step_ms: float, mode: str = "floor") -> BandStats:
    """The band statistics as the 1975 printout would show them: each frame quantised, then
    MAX, MIN, and the mean of the quantised frames quantised again."""
    stats = band_statistics(quantise(frame_ms, step_ms, mode))
    return replace(stats, avg_ms=quantise(stats.avg_ms, step_ms, mode))


# ---------------------------------------------------------------- frame paths
def frame_paths(freeze, hold, return_to_ground, on_ground) -> np.ndarray:
    """The path each frame took through the programs: ``freeze`` (ACTFLG04 & 0880: both exit at
    once), else ``ground`` (VBOG < 0) or ``air``, joined by ``+hold`` when STOPFLAG is set at the
    frame end (the 21 frames of a ground/air transition: MAINMN1 skips its filters) and by
    ``+return-to-ground`` when DISOP075 bit 12 is 0 (MAINMN2 clears the Euler terms)."""
    flags = [np.asarray(f, dtype=bool) for f in (freeze, hold, return_to_ground, on_ground)]
    if len({len(f) for f in flags}) != 1:
        raise TimingReportError("the path inputs have different numbers of frames")
    freeze, hold, rtg, ground = flags
    paths = np.where(ground, "ground", "air").astype(object)
    paths[hold] += "+hold"
    paths[rtg] += "+return-to-ground"
    paths[freeze] = "freeze"
    return paths


# ---------------------------------------------------------------- instruction classes
@dataclass(frozen=True)
class ClassRow:
    """One instruction class (docs/isa.md#classes): executions, memory cycles and time per frame."""

    mnemonic: str
    executions: float
    cycles: float
    microseconds: float


def class_breakdown(profile: np.ndarray, memory: np.ndarray, model: TimingModel,
                    frames: int, detail: bool = False) -> list[ClassRow]:
    """Per instruction class (bits 0-3 of the word at each executed address; the programs do
    not modify their code), or with ``detail`` per mnemonic (RCPY, SALD, BIX ...; an unnamed
    COPY code counts as COPY): executions, cycles and modelled us per frame, the profile's
    MUL/DIV/shift extras included. Classes never executed are left out; the largest first."""
    executed = np.nonzero(profile[:, Counter.INSTRUCTIONS])[0]
    totals: dict[str, np.ndarray] = {}
    for address in executed:
        decoded = isa.decode(int(memory[address]))
        name = (decoded.mnemonic if detail else None) or isa.CLASSES[decoded.op].mnemonic
        totals[name] = totals.get(name, 0) + profile[address]
    rows = [ClassRow(name, c[Counter.INSTRUCTIONS] / frames, c[Counter.CYCLES] / frames,
                     model.microseconds(c) / frames) for name, c in totals.items()]
    return sorted(rows, key=lambda r: (-r.microseconds, r.mnemonic))


# ---------------------------------------------------------------- sensitivity
def _mean_us(counts: np.ndarray, model: TimingModel) -> float:
    """The model's time of a vector of mean counts (not integers, so not ``microseconds``'s
    counts vector): the same unit costs."""
    return float(np.asarray(counts, dtype=np.float64) @ model.costs())


def parameter_to_match(model: TimingModel, counts: np.ndarray, parameter: str,
                       target_us: float) -> float:
    """The value of one TimingModel parameter (the others as in ``model``) that gives the
    counts vector ``counts`` the time ``target_us``; NaN when that counter is zero. The model is
    linear in each parameter, so two evaluations of it fix the value."""
    if parameter not in SENSITIVITY_PARAMETERS:
        raise TimingReportError(f"no timing parameter {parameter!r}")
    at = [_mean_us(counts, replace(model, **{parameter: v})) for v in (0.0, 1.0)]
    slope = at[1] - at[0]
    return float((target_us - at[0]) / slope) if slope else math.nan


def sensitivity(model: TimingModel, counts: np.ndarray, target_us: float) -> dict:
    """For each parameter of the model: the value that would make ``counts`` (mean counts of a
    frame, at least one instruction) take ``target_us``, and its ratio to the model's value
    (None when the counter it multiplies is zero); the uniform factor; and the time left
    unaccounted, also as instructions at this frame's mean time per instruction and as extra
    memory cycles per instruction."""
    base = _mean_us(counts, model)
    rows = {}
    for name in SENSITIVITY_PARAMETERS:
        value = parameter_to_match(model, counts, name, target_us)
        known = not math.isnan(value)
        rows[name] = {"model": getattr(model, name), "to_match": value if known else None,
                      "ratio": value / getattr(model, name)
                      if known and getattr(model, name) else None}
    instructions = float(counts[Counter.INSTRUCTIONS])
    per_instruction = base / instructions
    return {"target_us": target_us, "modelled_us": base, "uniform_factor": target_us / base,
            "parameters": rows, "unaccounted_us": target_us - base,
            "us_per_instruction": per_instruction,
            "unaccounted_instructions": (target_us - base) / per_instruction,
            "extra_cycles_per_instruction": (target_us - base) / (instructions * model.cycle_us)}


# ---------------------------------------------------------------- the report
@notebook.summarised(notebook.timing_summary)
@dataclass(frozen=True)
class TimingReport:
    """Everything ``kss747 timing`` prints or writes, computed from one flight."""

    scenario: str
    model: TimingModel
    programs: tuple[str, ...]                # range names; the last one is "other"
    counts: np.ndarray                       # int64[frames, programs, N_COUNTERS]
    microseconds: np.ndarray                 # float[frames, programs]
    paths: np.ndarray                        # str per frame
    bands: BandStats                         # whole frame, modelled
    quantised: BandStats                     # the same at the 1975 resolution
    quantisation: str
    tables: Tables
    classes: list[ClassRow]
    mnemonics: list[ClassRow]
    sensitivity: dict
    looky_calls: Mapping[str, int] = field(default_factory=dict)   # by caller, over the flight
    params: Mapping[str, object] = field(default_factory=dict)   # the scenario's, if any

    @property
    def frames(self) -> int:
        return len(self.paths)

    @property
    def frame_us(self) -> np.ndarray:
        """Modelled time of each whole frame (every range, "other" included), us."""
        return self.microseconds.sum(axis=1)

    def program_us(self, names: Sequence[str]) -> np.ndarray:
        """Modelled time per frame of the named programs together (those present), us."""
        columns = [i for i, name in enumerate(self.programs) if name in names]
        return self.microseconds[:, columns].sum(axis=1)

    def table4_comparison(self) -> dict:
        """Table 4 (whole system on the ground) per band against the motion programs: their
        share of it and what is left for the flight program, from the modelled ground frames
        and from Table 3 as printed."""
        ground = self.paths == "ground"
        frames = np.nonzero(ground)[0] if ground.any() else np.arange(self.frames)
        motion = self.frame_us[frames] / 1000.0
        by_band = np.array([motion[frames % BANDS == k].mean() if (frames % BANDS == k).any()
                            else motion.mean() for k in range(BANDS)])
        t3, t4 = self.tables.table3.avg_ms, self.tables.table4.avg_ms
        return {"frames_used": "ground" if ground.any() else "all (no ground frame)",
                "table4_avg_ms": t4.tolist(), "modelled_ms": by_band.tolist(),
                "modelled_share": (by_band / t4).tolist(),
                "left_for_flight_ms": (t4 - by_band).tolist(), "table3_avg_ms": t3.tolist(),
                "table3_share": (t3 / t4).tolist(), "left_after_table3_ms": (t4 - t3).tolist()}

    def path_rows(self) -> list[dict]:
        """Per path taken (in the order they first occur): frames, and per program the mean
        instructions and us per frame."""
        rows = []
        for path in dict.fromkeys(self.paths):
            mask = self.paths == path
            instructions = self.counts[mask, :, Counter.INSTRUCTIONS].mean(axis=0)
            rows.append({"path": path, "frames": int(mask.sum()),
                         "instructions": dict(zip(self.programs, instructions.tolist())),
                         "microseconds": dict(zip(self.programs,
                                                  self.microseconds[mask].mean(axis=0).tolist()))})
        return rows


def account(scenario: str, counts: np.ndarray, programs: Sequence[str], paths: np.ndarray,
            profile: np.ndarray, memory: np.ndarray, model: TimingModel,
            quantisation: str = "floor",
            looky_calls: Mapping[str, int] | None = None) -> TimingReport:
    """Build the report from one flight's counters ``counts[frame, program, counter]``, its
    per-address ``profile`` (summed over the same frames), the ``memory`` it ran and its LOOKY
    calls by caller (``output_timing.looky_calls``; none: LOOKY counts to the motion
    programs)."""
    counts = np.asarray(counts, dtype=np.int64)
    if counts.ndim != 3 or counts.shape[1:] != (len(programs), N_COUNTERS):
        raise TimingReportError(f"counters of shape {counts.shape} do not match "
                                f"{len(programs)} programs x {N_COUNTERS} counters")
    if len(paths) != len(counts):
        raise TimingReportError(f"{len(paths)} frame paths for {len(counts)} frames")
    if not np.array_equal(profile.sum(axis=0), counts.sum(axis=(0, 1))):
        raise TimingReportError("the per-address profile is not from the same frames as the "
                                "per-program counters (their totals differ)")
    tables = load_tables()
    us = model.microseconds(counts)
    frame_ms = us.sum(axis=1) / 1000.0
    return TimingReport(
        scenario=scenario, model=model, programs=tuple(programs), counts=counts,
        microseconds=us, paths=np.asarray(paths, dtype=object),
        bands=band_statistics(frame_ms),
        quantised=quantised_bands(frame_ms, tables.resolution_ms, quantisation),
        quantisation=quantisation, tables=tables,
        classes=class_breakdown(profile, memory, model, len(counts)),
        mnemonics=class_breakdown(profile, memory, model, len(counts), detail=True),
        sensitivity=sensitivity(model, counts.sum(axis=1).mean(axis=0),
                                tables.stated_average_ms * 1000.0),
        looky_calls=dict(looky_calls or {}))


def from_flight(flight, model: TimingModel, quantisation: str = "floor") -> TimingReport:
    """The report of a ``kss747.harness.Flight`` flown with ``profile=True``: its counters per
    range, its profile and memory, and each frame's path from its discrete inputs and the
    STOPFLAG word at the frame end."""
    checks.instance(flight, Flight, "flight")
    checks.instance(model, TimingModel, "model")
    checks.text(quantisation, "quantisation")
    if flight.profile is None:
        raise TimingReportError("the flight carries no per-address profile: fly it with "
                                "profile=True")
    paths = frame_paths(flight.discretes["freeze"], flight.words["STOPFLAG"] != 0,
                        flight.discretes["return_to_ground"], flight.discretes["on_ground"])
    image = build_image()
    calls = output_timing.looky_calls(flight.profile, flight.memory, image.sections,
                                      image.symbols)
    report = account(flight.scenario, flight.counts, flight.range_names, paths, flight.profile,
                     flight.memory, model, quantisation, calls)
    return replace(report, params=scenario_params.recorded(flight.meta))


# ---------------------------------------------------------------- text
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


# ---------------------------------------------------------------- the per-line profile
def listing_profile(assembly, bases: Mapping[str, int], profile: np.ndarray,
                    model: TimingModel, frames: int) -> str:
    """The listing of an error-free ``sigma2.asm`` assembly (Appendix B layout) with, before
    each row that holds a word, the executions of its address over the flight and its modelled
    us per frame; ``bases`` maps each CSECT to its load address. A statement prints one row per
    word (at least one), so rows and words are walked together, each row's location column
    checked against its word."""
    if assembly.errors:
        raise TimingReportError(f"{assembly.file}: the assembly has errors; no profile")

    def note(address: int) -> str:
        counts = profile[address]
        return f"{counts[Counter.INSTRUCTIONS]:9d} {model.microseconds(counts) / frames:11.3f}"
    header = (f"{'EXECS':>9} {'US/FRAME':>11} | executions over {frames} frames and modelled us "
              f"per frame; {model.describe()}")
    return header + "\n" + annotated(assembly, bases, note, 21)


def program_listings(sources: Sequence[str], sections: Mapping[str, tuple[int, int]],
                     profile: np.ndarray, model: TimingModel, frames: int) -> str:
    """``listing_profile`` of every source whose module is one of ``sections`` (the image's
    CSECTs: MAINMN1, MAINMN2, LOOKY, EXEC), in the order of ``sections``, each headed by its
    name and total us per frame."""
    by_module = {module_name(path): path for path in sources}
    parts = []
    for name, (first, last) in sections.items():
        if name not in by_module:
            continue
        assembly = assemble_file(by_module[name])
        us = model.microseconds(profile[first:last + 1].sum(axis=0)) / frames
        head = (f"==== {name} ({Path(by_module[name]).name}), {first:04X}-{last:04X}: "
                f"{us:.1f} us per frame")
        parts.append(head + "\n" + listing_profile(assembly, {name: first}, profile, model,
                                                   frames))
    return "\n".join(parts)
