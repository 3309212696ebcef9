"""The figures of one flight (``kss747 fly --plot``, ``Flight.plot``), drawn from a
``kss747.harness.Flight`` with ``kss747.plots``' rules (a Figure returned, written only to a
given path, a grid on every panel, a time ``window``).

Every curve is named by ``kss747.channels.label`` ("simulator bank (MROLLC)"); angles are
drawn in degrees, attitudes unwrapped (``np.unwrap`` with a 360 deg period: a heading crossing
north does not jump by 360 deg). Limits are drawn as the limit check judges them: the
velocities, accelerations and jerks of the commanded poses and the leg lengths and speeds are
``Flight.limits``' own arrays (``kss747.platform.check_limits``: backward differences of the
commands), and each of ``Flight.limits.violations`` is marked (a red x) at its time and value
in the panel that draws its quantity.

Layouts (``LAYOUTS``): ``full``, every axis of aircraft, simulator and base; ``fig1``, the
report's Fig. 1 (bank, roll rate, roll acceleration: aircraft vs simulator) above the roll
command as the limit check judges it, for any scenario.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from kss747 import channels, plots, scenario_params
from kss747.errors import Kss747ArgumentError
from kss747.platform import AXES, load_table1

DEG = 180 / math.pi
LAYOUTS = ("full", "fig1")
"""``kss747 fly --layout``: the whole flight, or Fig. 1's roll panels."""
LEG_STYLES = (("C0", "-"), ("C1", "--"), ("C2", "-."), ("C3", ":"),
              ("C4", (0, (6, 2, 1, 2, 1, 2))), ("C5", (0, (1, 1))))
"""Colour and line style of legs 1..6: no two legs alike."""
JERK_STYLES = (("0.15", "-"), ("0.45", "-"), ("0.7", "-"))
"""Jerk of x, y, z: greys, apart from the legs' colours in the same panel."""
VIOLATION = {"color": "red", "marker": "x", "linestyle": "none", "markersize": 7,
             "label": "over its limit (check_limits)"}
"""How a limit violation is marked."""
ROTATIONAL = (  # axis, pose index, aircraft (angle, rate, acceleration), simulator words,
    ("roll", 5, ("phi", "p", "pdot"), ("MROLLC", "MROLLMD", "SROLLDD"), "p"),  # cab rate
    ("pitch", 4, ("theta", "q", "qdot"), ("MPITCHC", "MPITCHMD", "SPITCHDD"), "q"),
    ("yaw", 3, ("psi", "r", "rdot"), ("MYAWC", "MYAWMD", "MYAWDD"), "r"),
)
KINDS = (("attitude", "deg"), ("rate", "deg/s"), ("acceleration", "deg/s^2"))


def _angle(x: np.ndarray) -> np.ndarray:
    """rad -> deg, unwrapped (period 360 deg)."""
    return np.unwrap(np.asarray(x, float) * DEG, period=360.0)


def _mark(ax: Any, flight, s: slice, kinds: tuple[str, ...], items, scale) -> None:
    """Mark each violation of ``kinds`` (of ``items``, all if None) within the frames ``s`` at
    (time, value * scale(v))."""
    frames = range(flight.frames)[s]
    found = [v for v in flight.limits.violations if v.kind in kinds and v.frame in frames
             and (items is None or v.item in items)]
    if found:
        ax.plot([v.time for v in found], [v.value * scale(v) for v in found], **VIOLATION)


def _rotational(axes: Any, flight, row: int, s: slice) -> None:
    """One rotational axis in three panels: aircraft, simulator, achieved."""
    axis, pose, craft, sim, rate = ROTATIONAL[row]
    t, a, got = flight.t[s], flight.history.aircraft, flight.achieved
    achieved = ((f"achieved_{AXES[pose]}", got.poses[:, pose]),
                (f"achieved_{rate}", got.rates[:, "pqr".index(rate)]), None)
    for col, (ax, (what, unit)) in enumerate(zip(axes, KINDS)):
        convert = _angle if col == 0 else (lambda x: np.asarray(x, float) * DEG)
        if craft[col] in a:
            y, label = convert(a[craft[col]]), channels.label(craft[col])
            if craft[col] == "psi":                 # the simulator's heading starts at 0
                y, label = y - y[0], label + ", change from the start"
            ax.plot(t, y[s], color="C0", label=label)
        ax.plot(t, convert(flight.si[sim[col]])[s], color="C1", label=channels.label(sim[col]))
        if achieved[col] is not None:
            key, y = achieved[col]
            ax.plot(t, convert(y)[s], "--", color="C2", label=channels.label(key))
        ax.set_title(f"{axis} {what}")
        ax.set_ylabel(unit)
        ax.legend(loc="best", fontsize=7)
    _mark(axes[0], flight, s, ("position",), (AXES[pose],), lambda v: DEG)


def _commands(axes: Any, flight, s: slice) -> None:
    """The six commands (the poses the check judges) beside the achieved pose, and the legs
    against their stroke ends; position and stroke violations marked."""
    t, got, poses = flight.t[s], flight.achieved, flight.poses
    words = ("MXC", "MYC", "MZ", "MYAWC", "MPITCHC", "MROLLC")     # variables.MOTION_BLOCK
    for k, word in enumerate(words):
        ax, convert = (axes[0], np.asarray) if k < 3 else (axes[1], _angle)
        line, = ax.plot(t, convert(poses[:, k])[s], label=channels.label(word))
        ax.plot(t, convert(got.poses[:, k])[s], "--", color=line.get_color(),
                label=channels.label(f"achieved_{AXES[k]}"))
    for ax, title, unit, group, scale in (
            (axes[0], "position commands, achieved (dashed)", "m", AXES[:3], 1.0),
            (axes[1], "attitude commands, achieved (dashed)", "deg", AXES[3:], DEG)):
        _mark(ax, flight, s, ("position",), group, lambda v, k=scale: k)
        ax.set_title(title)
        ax.set_ylabel(unit)
        ax.legend(loc="best", fontsize=6)
    ax, g = axes[2], flight.geometry
    handles = []
    for i, (colour, style) in enumerate(LEG_STYLES):
        handles += ax.plot(t, got.legs[s, i], color=colour, linestyle=style, lw=1.4,
                           label=channels.label(f"achieved_leg{i + 1}"))
        ax.plot(t, flight.limits.lengths[s, i], color=colour, linestyle=style, lw=0.6,
                label=channels.label(f"leg{i + 1}"))
    for end in (g.leg_min, g.leg_max):
        ax.axhline(end, color="k", linestyle="--", linewidth=1, label="stroke end")
    _mark(ax, flight, s, ("stroke",), None, lambda v: 1.0)
    ax.set_title("legs: achieved, commanded (thin), stroke ends")
    ax.set_ylabel("m")
    marks = [h for h in ax.get_lines() if h.get_label() == VIOLATION["label"]]
    ax.legend(handles=handles + marks, loc="best", fontsize=6)


def _percent(ax: Any, t, s, values, limits, labels, styles) -> None:
    """Each column of ``values`` as % of its (symmetric) limit; the +-100 % lines."""
    for x, limit, label, (colour, style) in zip(values.T, limits, labels, styles):
        if np.isfinite(limit):
            ax.plot(t, x[s] / limit * 100, color=colour, linestyle=style, label=label)
    for sign in (1, -1):
        ax.axhline(100 * sign, color="k", linestyle="--", linewidth=1)
    ax.set_ylabel("% of the limit")


def _limits(axes: Any, flight, s: slice) -> None:
    """The commanded velocity, acceleration and jerk of each axis and the leg speeds, as %
    of their limits (Table 1, the stroke's speed): the limit check's own arrays."""
    rep, lim, t = flight.limits, load_table1(), flight.t[s]
    names = [f"{channels.name(f'achieved_{a}').split()[-1]} ({a})" for a in AXES]
    styles = LEG_STYLES                              # six axes, six legs: one style each
    for ax, kind, values, limit in ((axes[0], "velocity", rep.velocities, lim.velocity),
                                    (axes[1], "acceleration", rep.accelerations,
                                     lim.acceleration)):
        _percent(ax, t, s, values, limit, names, styles)
        _mark(ax, flight, s, (kind,), None, lambda v: 100 / abs(v.limit))
        ax.set_title(f"commanded {kind} as the limit check judges it", fontsize=10)
    _percent(axes[2], t, s, rep.jerks[:, :3], lim.jerk[:3], [f"jerk {n}" for n in names[:3]],
             JERK_STYLES)
    speed = flight.geometry.leg_speed_max
    _percent(axes[2], t, s, rep.leg_speeds, np.full(6, speed),
             [f"leg {i + 1} speed" for i in range(6)], styles)
    _mark(axes[2], flight, s, ("jerk", "leg speed"), None, lambda v: 100 / abs(v.limit))
    axes[2].set_title("commanded jerk, leg speeds as checked")
    for ax in axes:
        ax.legend(loc="best", fontsize=6, ncol=2)


def _title(flight, what: str) -> str:
    scenario = scenario_params.titled(flight.scenario, scenario_params.recorded(flight.meta))
    return f"kss747 fly: {scenario} - {what}"


def plot_flight(path: str | Path | None, flight, geometry: Any = None, *,
                write: plots.Write | None = None, window: tuple[float, float] | None = None,
                layout: str = "full"):
    """The figure of ``flight`` in ``layout`` (``LAYOUTS``) within ``window`` (t0, t1) s
    (``plots.span``; the whole flight if None). ``full``: per rotational axis the aircraft's
    attitude, rate and acceleration beside the simulator's (command, Euler rate after washout,
    body-axis acceleration sum as the program computes it) and what the base achieves; the
    specific force per axis (aircraft at the program's pilot station, commanded cab
    ``Flight.cab_specific_force``, achieved cab); the six commands beside the achieved pose;
    the legs achieved and commanded (thin) against the stroke ends; the commanded rates as %
    of their limits. ``fig1``: ``plot_fig1``. The Figure, written to ``path`` if given (by
    ``write`` if given, ``plots._writer``). ``geometry``: unused, the flight's own."""
    if layout not in LAYOUTS:
        raise Kss747ArgumentError(f"layout must be one of {', '.join(LAYOUTS)}, not "
                                  f"{layout!r:.40}")
    if layout == "fig1":
        return plot_fig1(path, flight, write=write, window=window)
    write = plots._writer(path, write)
    s = plots.span(flight.t, window)
    fig, axes = plots.new_figure(6, 3, (15, 20), sharex=True)
    for row in range(3):
        _rotational(axes[row], flight, row, s)
    t, a, cab, got = flight.t[s], flight.history.aircraft, flight.cab_specific_force, \
        flight.achieved
    for col, axis in enumerate("xyz"):
        ax = axes[3, col]
        if f"f{axis}_station" in a:
            ax.plot(t, a[f"f{axis}_station"][s], label=channels.label(f"f{axis}_station"))
        ax.plot(t, cab[s, col], label=channels.label(f"cab_f{axis}"))
        ax.plot(t, got.specific_force[s, col], "--", label=channels.label(f"achieved_f{axis}"))
        ax.set_title(f"specific force {axis} (body axes)")
        ax.set_ylabel("m/s^2")
        ax.legend(loc="best", fontsize=7)
    _commands(axes[4], flight, s)
    _limits(axes[5], flight, s)
    for ax in axes[5]:
        ax.set_xlabel("t (s)")
    return plots._save(fig, path, write, _title(flight, "aircraft and simulator, MAINMN1/"
                                                "MAINMN2 (1975) on the emulated Sigma 2"),
                       rect=(0, 0, 1, 0.98))


def plot_fig1(path: str | Path | None, flight, *, write: plots.Write | None = None,
              window: tuple[float, float] | None = None):
    """Fig. 1's layout for ``flight``: bank, roll rate and roll acceleration, aircraft vs
    simulator (and achieved); below, the roll command as the limit check judges it (the
    command MROLLC, its backward-difference rate and acceleration, in deg, deg/s, deg/s^2)
    against Table 1's limits, violations marked. The Figure, written to ``path`` if given."""
    write = plots._writer(path, write)
    s = plots.span(flight.t, window)
    fig, axes = plots.new_figure(2, 3, (15, 8), sharex=True)
    _rotational(axes[0], flight, 0, s)
    rep, lim, t, k = flight.limits, load_table1(), flight.t[s], AXES.index("phi")
    checked = (("position", _angle(flight.poses[:, k]), (lim.position_min[k],
                                                         lim.position_max[k]), "deg"),
               ("velocity", rep.velocities[:, k] * DEG, (-lim.velocity[k], lim.velocity[k]),
                "deg/s"),
               ("acceleration", rep.accelerations[:, k] * DEG,
                (-lim.acceleration[k], lim.acceleration[k]), "deg/s^2"))
    for ax, (kind, y, ends, unit) in zip(axes[1], checked):
        ax.plot(t, y[s], color="C1", label=f"commanded roll {kind}, as checked (MROLLC)")
        for end in ends:
            ax.axhline(end * DEG, color="k", linestyle="--", linewidth=1)
        _mark(ax, flight, s, (kind,), ("phi",), lambda v: DEG)
        ax.set_title(f"roll {kind}, as checked (dashed: Table 1)")
        ax.set_ylabel(unit)
        ax.set_xlabel("t (s)")
        ax.legend(loc="best", fontsize=7)
    return plots._save(fig, path, write,
                       _title(flight, "Fig. 1 layout: roll, aircraft vs simulator"))


def plot_fig1_scales(path: str | Path | None, flights: dict, agreement: dict, *,
                     write: plots.Write | None = None):
    """Fig. 1's three panels (aircraft vs simulator) in one row per VRRD scale of ``flights``
    (scale -> ``Flight``), each row's roll-acceleration agreement (``kss747.fig1``) noted. The
    Figure, written to ``path`` if given (by ``write`` if given)."""
    write = plots._writer(path, write)
    fig, axes = plots.new_figure(len(flights), 3, (15, 4 * len(flights)), sharex=True)
    for row, (scale, f) in enumerate(flights.items()):
        _rotational(axes[row], f, 0, slice(None))
        for ax in axes[row]:
            ax.set_title(f"{ax.get_title()}, VRRD at {scale:g} rad/s^2")
        a = agreement[scale]
        axes[row, 2].text(0.02, 0.05, f"slope {a['slope']:.2f}, r = {a['correlation']:.3f}",
                          transform=axes[row, 2].transAxes)
    for ax in axes[-1]:
        ax.set_xlabel("t (s)")
    return plots._save(fig, path, write, "Fig. 1 (aileron-step): aircraft vs simulator under "
                       "both VRRD scales")
