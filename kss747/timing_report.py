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
- ``account`` / ``from_flight`` -> ``TimingReport``; its text and JSON are
  ``kss747.timing_text`` (``format_text``, ``to_json``), the Appendix-B listing with executions
  and microseconds per line ``kss747.timing_listing`` (``listing_profile``,
  ``program_listings``).
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field, fields, replace
from importlib import resources
from typing import Mapping, Sequence

import numpy as np

from kss747 import checks, notebook, output_timing, scenario_params
from kss747.errors import TimingReportError
from kss747.frame import FRAME_S
from kss747.harness import Flight, build_image
from sigma2 import isa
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
class ReportTables:
    """The report's Tables 3 (system '4089', motion program) and 4 ('408F', whole system)."""

    table3: PrintedTable
    table4: PrintedTable
    frame_ms: float
    stated_average_ms: float       # "the average computation time ... amounts to 7 msec"
    resolution_ms: float
    source: str


def load_tables() -> ReportTables:
    """Read ``kss747/data/timing_tables.json`` (the report's Tables 3 and 4 as printed)."""
    data = json.loads(resources.files("kss747").joinpath("data", TABLES_FILE).read_text())

    def table(d: dict) -> PrintedTable:
        return PrintedTable(d["system"], d["caption"], tuple(d["header"]), d["source_line"],
                            d["averaged_after_s"], *(np.array(d[k], dtype=float)
                                                     for k in ("max_ms", "min_ms", "avg_ms")))
    return ReportTables(table(data["table3"]), table(data["table4"]), data["frame_ms"],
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
    tables: ReportTables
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
