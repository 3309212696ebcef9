"""Limits on a time history of poses: the report's Table 1 (per axis) and the actuator stroke and
speed (per leg), checked frame by frame (``check_limits``)."""
from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from kss747 import checks
from kss747.errors import PoseShapeError
from kss747.frame import FRAME_S

from .datafile import geometry_or_default, number, numbers, read_json, refuse, unknown_keys
from .geometry import Geometry
from .kinematics import leg_lengths
from .poses import AXES, ROTATIONAL, as_frames

TABLE1 = "table1.json"
"""The report's Table 1, in ``kss747/data/``."""


@dataclass(frozen=True, eq=False)
class AxisLimits:
    """Per-axis limits in SI (m, m/s, m/s^2, m/s^3; rad, rad/s, rad/s^2), each (6,) in AXES order.
    ``jerk`` is inf where none is given."""

    position_min: np.ndarray
    position_max: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    jerk: np.ndarray
    source: str = ""


UNITS = {"position_units": ("m", "deg"), "velocity_units": ("m/s", "deg/s"),
         "acceleration_units": ("g", "deg/s^2"), "jerk_units": ("g/s", "deg/s^3")}
"""The units Table-1 files give their columns in (translational, rotational axes); a file may
state them (``null`` for a column without limits) but not change them."""
LARGEST = 1e6
"""The largest magnitude of a Table-1 entry (in its file's units)."""
COLUMNS = ("position_min", "position_max", "velocity", "acceleration", "jerk")


def _table1_from_dict(d: Any, where: str) -> AxisLimits:
    """The limits of a Table-1 file's parsed JSON; every problem in one GeometryError."""
    if not isinstance(d, dict):
        refuse(where, ["expected a JSON object at the top level"])
    problems: list[str] = []
    unknown_keys(d, {"g_m_s2", "axes", *COLUMNS, *UNITS}, problems)
    g0 = number(d.get("g_m_s2"), "g_m_s2", problems, 1.0, 100.0, "m/s^2")
    if d.get("axes", list(AXES)) != list(AXES):
        problems.append(f"axes: must be {list(AXES)}, got {json.dumps(d['axes'])[:60]}")
    for key, (trans, rot) in UNITS.items():
        if key in d and (not isinstance(d[key], list) or len(d[key]) != 6 or any(
                u not in (None, rot if r else trans) for u, r in zip(d[key], ROTATIONAL))):
            problems.append(f"{key}: must be 3 x {trans!r} then 3 x {rot!r} (or null), got "
                            f"{json.dumps(d[key])[:60]}")
    columns = {}
    for key in COLUMNS:
        columns[key] = numbers(d.get(key), key, problems, (6,), -LARGEST, LARGEST, "",
                               null_ok=key not in ("position_min", "position_max"))
        sign = -1.0 if key == "position_min" else 1.0  # positions bracket neutral; rates > 0
        problems += [f"{key}[{i}]: must be {'negative' if sign < 0 else 'positive'}, got {v:g}"
                     for i, v in enumerate(columns[key] or []) if not v * sign > 0]
    refuse(where, problems)
    deg = np.where(ROTATIONAL, math.pi / 180.0, 1.0)
    trans = np.where(ROTATIONAL, math.pi / 180.0, g0)
    scales = {"position_min": deg, "position_max": deg, "velocity": deg, "acceleration": trans,
              "jerk": trans}
    source = d.get("_source", "")
    return AxisLimits(**{k: np.array(columns[k]) * scales[k] for k in COLUMNS},
                      source=source if isinstance(source, str) else json.dumps(source))


def load_table1(path: str | Path | None = None) -> AxisLimits:
    """Read the report's Table 1 (``kss747/data/table1.json``, or a file of the same form:
    positions in m and deg, velocities m/s and deg/s, accelerations g and deg/s^2, jerks g/s;
    ``null`` for a rate without a limit)."""
    d, where = read_json(path, TABLE1, "Table-1 file")
    return _table1_from_dict(d, where)


@dataclass(frozen=True)
class Violation:
    """One quantity over one limit in one frame. ``value`` and ``limit`` in SI (m, rad, /s...)."""

    frame: int
    time: float     # s
    kind: str       # 'stroke', 'leg speed', 'position', 'velocity', 'acceleration', 'jerk'
    item: str       # 'leg 1'..'leg 6' or an axis name
    value: float
    limit: float

    @property
    def unit(self) -> str:
        """The unit ``display`` shows value and limit in (deg for the rotational axes, else SI)."""
        if self.kind == "stroke":
            return "m"
        if self.kind == "leg speed":
            return "m/s"
        base = "deg" if self.item in AXES[3:] else "m"
        power = _KIND_POWER[self.kind]
        return base + ("" if power == 0 else "/s" if power == 1 else f"/s^{power}")

    def display(self) -> str:
        """One report line: time, frame, kind, item, value and limit."""
        scale = 180.0 / math.pi if self.item in AXES[3:] else 1.0
        return (f"t={self.time:9.3f} s  frame {self.frame:6d}  {self.kind:12s} {self.item:6s} "
                f"{self.value * scale:+11.4f} {self.unit:9s} limit {self.limit * scale:+11.4f}")


_KIND_POWER = {"position": 0, "velocity": 1, "acceleration": 2, "jerk": 3}


@dataclass(frozen=True, eq=False)
class LimitReport:
    """Result of ``check_limits``.

    time        (N,) s
    status      (N,) str, 'ok' or 'over' (some limit exceeded in that frame)
    violations  every (frame, quantity) over its limit, in frame order
    lengths, leg_speeds, velocities, accelerations, jerks   (N, 6) SI; rates are backward
                differences over dt, NaN (not checked) for the first 1, 2, 3 frames.
    """

    time: np.ndarray
    status: np.ndarray
    violations: tuple[Violation, ...]
    lengths: np.ndarray
    leg_speeds: np.ndarray
    velocities: np.ndarray
    accelerations: np.ndarray
    jerks: np.ndarray

    @property
    def ok(self) -> bool:
        """No limit exceeded in any frame."""
        return not self.violations

    def summary(self, max_lines: int = 50) -> str:
        """Counts, then the first ``max_lines`` violations one per line."""
        n = len(self.time)
        over = int(np.sum(self.status == "over"))
        lines = [f"{n} frames, {over} over a limit, {len(self.violations)} violation(s)"]
        lines += [v.display() for v in self.violations[:max_lines]]
        if len(self.violations) > max_lines:
            lines.append(f"... and {len(self.violations) - max_lines} more")
        return "\n".join(lines)


def _backward(a: np.ndarray, order: int, dt: float) -> np.ndarray:
    """The ``order``-th backward difference of (N, 6) ``a`` over ``dt`` s, NaN in the first
    frames."""
    out = np.full_like(a, np.nan)
    if a.shape[0] > order:
        out[order:] = np.diff(a, n=order, axis=0) / dt ** order
    return out


def limits_or_table1(limits: AxisLimits | None) -> AxisLimits:
    """``limits`` if it is an ``AxisLimits``, Table 1 (``load_table1()``) if None; anything else
    is a ``Kss747ArgumentTypeError`` (``kss747.checks``)."""
    return checks.optional(limits, checks.instance, AxisLimits, "limits") or load_table1()


def check_limits(poses: Any, dt: float = FRAME_S, geometry: Geometry | None = None,
                 limits: AxisLimits | None = None, t0: float = 0.0) -> LimitReport:
    """Check a time history of (N, 6) poses [m, rad], one every ``dt`` s from ``t0``.

    Per leg: length within [leg_min, leg_max] and |extension rate| <= leg_speed_max.
    Per axis (``limits``, default Table 1): position within [min, max], |velocity|,
    |acceleration| and |jerk| within their limits (rotational rates are Euler-angle rates).
    Rates are backward differences (v_n = (p_n - p_(n-1)) / dt, ...), as a real-time monitor
    sees them; values exactly at a limit pass.
    """
    g = geometry_or_default(geometry)
    lim = limits_or_table1(limits)
    p, _ = as_frames(poses, "poses")
    step = checks.real(dt, "dt", "a number of seconds")
    if not (math.isfinite(step) and step > 0):
        raise PoseShapeError(f"dt: must be a positive number of seconds, got {dt!r}")
    dt = step
    t0 = checks.real(t0, "t0", "a number of seconds")
    n = p.shape[0]
    time = t0 + dt * np.arange(n)
    lengths = leg_lengths(p, g)
    speeds = _backward(lengths, 1, dt)
    vel, acc, jerk = (_backward(p, k, dt) for k in (1, 2, 3))
    legs = [f"leg {i + 1}" for i in range(6)]
    rules = [  # kind, values, lower limit (6,), upper limit (6,), item names
        ("stroke", lengths, np.full(6, g.leg_min), np.full(6, g.leg_max), legs),
        ("leg speed", speeds, np.full(6, -g.leg_speed_max), np.full(6, g.leg_speed_max), legs),
        ("position", p, lim.position_min, lim.position_max, AXES),
        ("velocity", vel, -lim.velocity, lim.velocity, AXES),
        ("acceleration", acc, -lim.acceleration, lim.acceleration, AXES),
        ("jerk", jerk, -lim.jerk, lim.jerk, AXES),
    ]
    found = []  # per mask over its bound: (frames, check index, columns, values, limits)
    for ci, (_, values, low, high, _) in enumerate(rules):
        with np.errstate(invalid="ignore"):
            below, above = values < low, values > high
        for mask, bound in ((below, low), (above, high)):
            if mask.any():
                frames, cols = np.nonzero(mask)
                found.append((frames, np.full(len(frames), ci), cols, values[frames, cols],
                              bound[cols]))
    if found:
        frames, ci, cols, over, bound = (np.concatenate(a) for a in zip(*found))
    else:
        frames = ci = cols = np.zeros(0, np.int64)
        over = bound = np.zeros(0)
    order = np.lexsort((cols, ci, frames))    # stable: frame, check, column, then mask order
    violations = tuple(
        Violation(f, t, rules[i][0], rules[i][4][c], v, b) for f, t, i, c, v, b in zip(
            *(a[order].tolist() for a in (frames, time[frames], ci, cols, over, bound))))
    status = np.full(n, "ok", dtype="<U4")
    status[frames] = "over"
    return LimitReport(time, status, violations, lengths, speeds, vel, acc, jerk)
