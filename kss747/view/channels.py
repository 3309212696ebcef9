"""What the page shows of a saved flight: the series (every frame), the charts that draw them,
the motion base, and the limit violations (``platform.check_limits`` of the commanded poses).

Per axis the aircraft as the program reads it (its inputs in the file, ``in_<SYMBOL>``) beside
the simulator (the program's words): for roll and pitch the attitude (asin of VSNRB, VSNPB; the
heading is no input, so yaw shows the command alone), the body rate and acceleration against
the Euler rate after washout and the program's acceleration sum, as ``kss747 fly --plot``
draws them; for x, y, z the command and the specific force, the aircraft's at the motion
centroid as MAINMN1 forms it ((UBCD, VBCD, WBCD) less gravity in body axes) against the cab's
(``harness.cab_specific_force``). Achieved motion, where the file has it, is drawn beside the
commands. Angles are shown in deg, everything else in SI.
"""
from __future__ import annotations

import math

import numpy as np

from kss747 import platform as pf
from kss747 import variables as V
from kss747.harness import cab_specific_force

from .flightfile import ACHIEVED_LEGS, ACHIEVED_POSE, LEGS, SavedFlight

DEG = 180.0 / math.pi
ROTATIONAL = (  # axis, pose index, aircraft (attitude | None, rate, acceleration), simulator
    ("roll", 5, ("in_VSNRB", "in_VRR", "in_VRRD"), ("MROLLMD", "SROLLDD")),
    ("pitch", 4, ("in_VSNPB", "in_VPR", "in_VPRD"), ("MPITCHMD", "SPITCHDD")),
    ("yaw", 3, (None, "in_VHR", "in_VHRD"), ("MYAWMD", "MYAWDD")),
)
TRANSLATIONAL = (("x", 0, "UBCD"), ("y", 1, "VBCD"), ("z", 2, "WBCD"))
"""axis, pose index, the program's acceleration at the motion centroid (body axes)."""
KINDS = ("stroke", "leg speed", "position", "velocity", "acceleration", "jerk")
"""The limits ``check_limits`` judges, in the order of the page's limit strip."""
EPISODES = 1000
"""Violation episodes (one limit of one leg or axis over it in consecutive frames) listed at
most, the earliest first; the strip marks every frame."""


def _chart(title: str, unit: str, scale: float, traces: list, band=None, marks=()) -> dict:
    """One chart: traces [series, label, role ('aircraft', 'simulator', 'achieved', 'leg')],
    drawn times ``scale`` in ``unit``; ``band`` [low, high] SI: a limit drawn dashed;
    ``marks`` [(kind, item bits)]: the violations marked on its time line (``limits``)."""
    return {"title": title, "unit": unit, "scale": scale, "band": band,
            "marks": [[KINDS.index(kind), bits] for kind, bits in marks],
            "traces": [{"series": s, "label": label, "role": role}
                       for s, label, role in traces]}


def _axis_marks(index: int) -> list:
    """The per-axis limits of pose axis ``index`` (``KINDS`` after the legs')."""
    return [(kind, 1 << index) for kind in KINDS[2:]]


def _attitude_series(saved: SavedFlight, name: str) -> np.ndarray:
    """The aircraft's angle whose sine the input ``name`` is (rad, within +-90 deg)."""
    return np.arcsin(np.clip(saved.column(name), -1.0, 1.0))


def _position_chart(axis: str, index: int, achieved: bool, aircraft: list) -> dict:
    """The command of pose axis ``index`` (the achieved pose beside it), ``aircraft`` traces
    first, Table 1's position limits dashed."""
    command = V.MOTION_BLOCK[index]
    rotational = index >= 3
    traces = [*aircraft, (command, f"simulator {axis} command ({command})", "simulator")]
    if achieved:
        traces.append((ACHIEVED_POSE[index], f"achieved {axis}", "achieved"))
    table1 = pf.load_table1()
    return _chart(f"{axis} {'attitude' if rotational else 'position'}"
                  + (f" ({pf.AXES[index]})" if rotational else ""), "deg" if rotational else "m",
                  DEG if rotational else 1.0, traces,
                  [table1.position_min[index], table1.position_max[index]], _axis_marks(index))


def _rotational_row(saved: SavedFlight, achieved: bool, floats: dict, words: dict,
                    axis: str, index: int, aircraft: tuple, simulator: tuple) -> list:
    """The charts of one rotational axis (``ROTATIONAL``), their series put in ``floats`` and
    ``words``."""
    sine, rate, acc = aircraft
    craft = []
    if sine:
        floats[f"aircraft_{axis}"] = _attitude_series(saved, sine)
        craft = [(f"aircraft_{axis}", f"aircraft {axis} angle, asin({sine[3:]})", "aircraft")]
    row = [_position_chart(axis, index, achieved, craft)]
    for what, unit, craft_series, sim in (("rate", "deg/s", rate, simulator[0]),
                                          ("acceleration", "deg/s²", acc, simulator[1])):
        floats[craft_series] = saved.column(craft_series)
        words[sim] = saved.words(sim), V.variable(sim).lsb
        row.append(_chart(f"{axis} {what}", unit, DEG, [
            (craft_series, f"aircraft body {what} ({craft_series[3:]})", "aircraft"),
            (sim, f"simulator ({sim}: {V.variable(sim).description})", "simulator")],
            marks=_axis_marks(index)))
    return row


def series_and_charts(saved: SavedFlight) -> tuple[dict, dict, list]:
    """({name: (F,) SI}, {name: (uint16 words (F,), lsb)}, [row of charts]) of ``saved``:
    the series as floats and, for the program's own (signed) words, as words; the legs
    (``LEGS``, ``ACHIEVED_LEGS``) are the page's transform of the poses. FlightFileError for
    an array the page needs and the file lacks."""
    words = {s: (saved.words(s), V.variable(s).lsb) for s in V.MOTION_BLOCK}
    floats = {}
    achieved = saved.achieved_poses is not None
    if achieved:
        floats |= {s: saved.achieved_poses[:, i] for i, s in enumerate(ACHIEVED_POSE)}
    rows = [_rotational_row(saved, achieved, floats, words, *axis) for axis in ROTATIONAL]
    craft_force = _aircraft_specific_force(saved)
    cab_force = cab_specific_force({s: saved.column(s) for s in (
        "MXMDD", "MYMDD", "MZMDD", "MYAWSM", "MPITCHSM", "MROLLSM")})
    for axis, index, acc in TRANSLATIONAL:
        floats[f"aircraft_f{axis}"] = craft_force[:, index]
        floats[f"cab_f{axis}"] = cab_force[:, index]
        rows.append([_position_chart(axis, index, achieved, []),
                     _chart(f"{axis} specific force (body / cab axes)", "m/s²", 1.0, [
                         (f"aircraft_f{axis}", f"aircraft at the motion centroid ({acc} less g)",
                          "aircraft"),
                         (f"cab_f{axis}", "simulator cab (MXMDD.., tilt)", "simulator")],
                         marks=_axis_marks(index))])
    legs = [(s, f"leg {i + 1}", "leg") for i, s in enumerate(LEGS)]
    if achieved:
        legs += [(s, f"achieved leg {i + 1}", "achieved") for i, s in enumerate(ACHIEVED_LEGS)]
    g = pf.default_geometry()
    rows.append([_chart("leg lengths (dashed: stroke ends)", "m", 1.0, legs,
                        [g.leg_min, g.leg_max], [(KINDS[0], 63), (KINDS[1], 63)])])
    return floats, words, rows


def _aircraft_specific_force(saved: SavedFlight) -> np.ndarray:
    """(F, 3) m/s^2, body axes: (UBCD, VBCD, WBCD) - R^T (0, 0, g), the attitude from the
    inputs VSNPB, VCSPB, VSNRB (cos phi = sqrt(1 - VSNRB^2): |phi| < 90 deg)."""
    st, ct, sp = (saved.column(s) for s in ("in_VSNPB", "in_VCSPB", "in_VSNRB"))
    cp = np.sqrt(np.clip(1.0 - sp * sp, 0.0, 1.0))
    gravity = V.G * np.stack([-st, sp * ct, cp * ct], axis=1)
    return np.stack([saved.column(s) for _, _, s in TRANSLATIONAL], axis=1) - gravity


def limits(saved: SavedFlight) -> tuple[dict, dict]:
    """({"limit_<kind>": (uint16 (F,) bit i set where item i (leg or axis) is over, lsb 1)},
    summary): the commanded poses checked by ``platform.check_limits``, as ``kss747 fly``
    does."""
    report = pf.check_limits(saved.poses)
    items = {k: [f"leg {i}" for i in range(1, 7)] if k in KINDS[:2] else list(pf.AXES)
             for k in KINDS}
    v = report.violations
    frame = np.array([x.frame for x in v], np.int64)
    kind = np.array([KINDS.index(x.kind) for x in v], np.int64)
    item = np.array([items[x.kind].index(x.item) for x in v], np.int64)
    masks = np.zeros((len(KINDS), saved.frames), np.uint16)
    np.bitwise_or.at(masks, (kind, frame), (1 << item).astype(np.uint16))
    series = {f"limit_{k}": (masks[i], 1.0) for i, k in enumerate(KINDS)}
    order = np.lexsort((frame, item, kind))
    frame, kind, item = frame[order], kind[order], item[order]
    new = np.ones(len(v), bool)
    new[1:] = (kind[1:] != kind[:-1]) | (item[1:] != item[:-1]) | (frame[1:] != frame[:-1] + 1)
    starts = np.flatnonzero(new)
    ends = np.r_[starts[1:], len(v)]
    size = np.array([abs(x.value) for x in v])[order]
    episodes = []
    for a, b in sorted(zip(starts, ends), key=lambda r: frame[r[0]])[:EPISODES]:
        peak = v[order[a + int(np.argmax(size[a:b]))]]
        scale = DEG if peak.item in pf.AXES[3:] else 1.0
        episodes.append([int(kind[a]), int(item[a]), int(frame[a]), int(frame[b - 1]),
                         f"{peak.value * scale:+.4g} {peak.unit} at {peak.time:.2f} s "
                         f"(limit {peak.limit * scale:+.4g})"])
    summary = {"kinds": list(KINDS), "items": items, "violations": len(v),
               "frames_over": int(np.sum(report.status == "over")),
               "episodes_total": len(starts), "episodes": episodes}
    return series, summary
