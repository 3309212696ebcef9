"""Every figure of kss747, drawn with matplotlib (imported only when a figure is drawn).

Callers hand over plain data (arrays in SI, titles); nothing here computes kinematics or runs
the machine. The format comes from the file name's suffix (PNG if none) and is checked by
``figure_format`` before any run, so a bad name never costs a run.
"""
from __future__ import annotations

import io
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np

from kss747 import scenario_params
from kss747 import variables as V
from kss747.errors import OutputError, PlotError
from kss747.outputs import check_output, write_file
from sigma2.text import printable


def _pyplot() -> Any:
    """matplotlib.pyplot on the file-only Agg backend."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def figure_format(path: str | Path) -> str:
    """The image format named by ``path``'s suffix (``png`` if none); PlotError if matplotlib
    cannot write it."""
    from matplotlib.backend_bases import FigureCanvasBase
    fmt = Path(path).suffix[1:].lower() or "png"
    if fmt not in FigureCanvasBase.get_supported_filetypes():
        raise PlotError(f"{path}: cannot write plot: unknown image format {fmt!r} "
                        "(use .png, .pdf, .svg ...)")
    return fmt


def check_plot(path: str | Path) -> str:
    """Refuse ``path`` (PlotError) unless its format is known and it can be written; return the
    format."""
    fmt = figure_format(path)
    try:
        check_output(path)
    except OutputError as exc:
        raise PlotError(str(exc)) from None
    return fmt


Write = Callable[[str, bytes], None]
"""Where a figure goes: ``write(path, data)``, e.g. a command's ``OutputSet.write``."""


def _writer(path: str | Path, write: Write | None) -> Write:
    """``write`` (whose owner checked ``path``), else ``write_file`` with ``path`` checked now;
    either way the format is, before anything is drawn."""
    if write is None:
        check_plot(path)
        return write_file
    figure_format(path)
    return write


def _save(fig: Any, path: str | Path, write: Write, title: str, dpi: float = 100,
          title_size: float | None = None, rect: tuple | None = None) -> None:
    """Title ``fig``, show every text in it printable (``sigma2.text.printable``: a file name
    that is not UTF-8; matplotlib cannot lay such text out), lay it out (within ``rect``),
    render it in memory, hand it to ``write``, close it."""
    from matplotlib.text import Text
    buffer = io.BytesIO()
    try:
        fig.suptitle(title, **({} if title_size is None else {"fontsize": title_size}))
        for item in fig.findobj(Text):
            item.set_text(printable(item.get_text()))
        fig.tight_layout(rect=rect)
        fig.savefig(buffer, format=figure_format(path), dpi=dpi)
    finally:
        _pyplot().close(fig)
    try:
        write(str(path), buffer.getvalue())
    except OutputError as exc:
        raise PlotError(str(exc)) from None


# ------------------------------------------------------------------ the motion base

@dataclass(frozen=True, eq=False)
class BasePose:
    """One drawn pose of a motion base, all in O_e (m, z down).

    base, top  (6, 3) base and platform joints; centre (3,) the centroid; x_axis (3,) the
    platform's x axis (unit); binding: 0-based legs at a stroke end (drawn red)."""

    base: np.ndarray
    top: np.ndarray
    centre: np.ndarray
    x_axis: np.ndarray
    binding: frozenset = frozenset()


@dataclass(frozen=True, eq=False)
class BasePanel:
    """One panel: ``pose`` drawn in ``view`` ('side', 'rear' or 'top'), over ``neutral`` drawn
    faint if given."""

    title: str
    view: str
    pose: BasePose
    neutral: BasePose | None = None


# view -> (horizontal, vertical) as (O_e coordinate index, sign); labels of the two axes
VIEWS = {"side": ((0, 1), (2, -1)), "rear": ((1, 1), (2, -1)), "top": ((1, 1), (0, 1))}
VIEW_LABELS = {"side": ("x forward (m)", "up (m)"), "rear": ("y right (m)", "up (m)"),
               "top": ("y right (m)", "x forward (m)")}


def _ring(points: np.ndarray) -> np.ndarray:
    """The joints in angular order about their mean, closed (first point repeated)."""
    rel = points - points.mean(axis=0)
    order = np.argsort(np.arctan2(rel[:, 1], rel[:, 0]))
    return points[np.r_[order, order[:1]]]


def _draw_base(ax: Any, pose: BasePose, view: str, colour: str, faint: bool) -> None:
    (h, hs), (v, vs) = VIEWS[view]

    def xy(pts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return pts[:, h] * hs, pts[:, v] * vs

    lw = 0.8 if faint else 1.4
    ax.plot(*xy(_ring(pose.base)), color="0.35", lw=lw)
    ax.plot(*xy(_ring(pose.top)), color=colour, lw=lw)
    for i in sorted(range(6), key=lambda i: i in pose.binding):  # the binding legs on top
        hot = i in pose.binding
        ax.plot(*xy(np.vstack([pose.base[i], pose.top[i]])), color="tab:red" if hot else colour,
                lw=2.6 if hot else lw * 0.8, alpha=0.5 if faint else 1.0)
    c = pose.centre[None, :]
    ink = "0.6" if faint else "k"
    ax.plot(*xy(np.vstack([c, c + 0.8 * pose.x_axis[None, :]])), color=ink, lw=lw)
    ax.plot(*xy(c), "o", color=ink, ms=3)


def plot_base_panels(path: str | Path, panels: list[BasePanel], title: str, *,
                     write: Write | None = None) -> None:
    """Draw up to 15 motion-base panels (3 x 5), one scale per view, to exactly ``path`` (by
    ``write`` if given, see ``_writer``)."""
    from matplotlib.transforms import Bbox
    write = _writer(path, write)
    plt = _pyplot()
    fig, axes = plt.subplots(3, 5, figsize=(20, 11.5))
    for ax, panel in zip(axes.flat, panels):
        if panel.neutral is not None:
            _draw_base(ax, panel.neutral, panel.view, "0.75", True)
        _draw_base(ax, panel.pose, panel.view, "tab:blue", False)
        ax.set_aspect("equal")
        ax.set_title(panel.title, fontsize=9)
        ax.set_xlabel(VIEW_LABELS[panel.view][0], fontsize=7)
        ax.set_ylabel(VIEW_LABELS[panel.view][1], fontsize=7)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
    for view in VIEWS:  # one scale per view, so the panels of a view compare at a glance
        same = [ax for ax, panel in zip(axes.flat, panels) if panel.view == view]
        box = Bbox.union([ax.dataLim for ax in same])
        for ax in same:
            ax.set_xlim(box.x0 - 0.2, box.x1 + 0.2)
            ax.set_ylim(box.y0 - 0.2, box.y1 + 0.2)
    _save(fig, path, write, title, dpi=80, title_size=10)


# ------------------------------------------------------------------ the flight (kss747 fly --plot)

_ROTATIONAL_PANELS = (  # axis, aircraft (angle, rate, acceleration), simulator words,
    ("roll", ("phi", "p", "pdot"), ("MROLLC", "MROLLMD", "SROLLDD"), 5, 0),  # achieved pose
    ("pitch", ("theta", "q", "qdot"), ("MPITCHC", "MPITCHMD", "SPITCHDD"), 4, 1),  # and rate
    ("yaw", ("psi", "r", "rdot"), ("MYAWC", "MYAWMD", "MYAWDD"), 3, 2),
)


def plot_flight(path: str | Path, flight: Any, geometry: Any = None, *,
                write: Write | None = None) -> None:
    """The Fig. 1-style figure of a ``kss747.harness.Flight``: per rotational axis the
    aircraft's attitude, rate and acceleration beside the simulator's (command, Euler rate after
    washout, body-axis acceleration sum as the program computes it) and what the base achieves
    (``Flight.achieved``: attitude, cab rate); the specific force per axis (the aircraft at the
    program's pilot station, ``fx_station``.., the commanded cab ``Flight.cab_specific_force``,
    the achieved cab); the six commands beside the achieved pose; the six legs as commanded
    (thin) and achieved, with the stroke limits. To ``path`` by ``write`` if given
    (``_writer``)."""
    write = _writer(path, write)
    plt = _pyplot()
    t, a, si = flight.t, flight.history.aircraft, flight.si
    deg = 180 / np.pi
    fig, axes = plt.subplots(5, 3, figsize=(15, 17), sharex=True)
    got = flight.achieved
    for row, (axis, craft, sim, pose, rate) in enumerate(_ROTATIONAL_PANELS):
        achieved = (got.poses[:, pose], got.rates[:, rate], None)
        for col, (what, unit) in enumerate((("attitude", "deg"), ("rate", "deg/s"),
                                            ("acceleration", "deg/s^2"))):
            ax = axes[row, col]
            if craft[col] in a:
                ref = a[craft[col]] - (a[craft[col]][0] if craft[col] == "psi" else 0)
                ax.plot(t, ref * deg, label=f"aircraft {craft[col]}")
            ax.plot(t, si[sim[col]] * deg, label=f"simulator {sim[col]}")
            if achieved[col] is not None:
                ax.plot(t, achieved[col] * deg, "--", label=f"achieved {('', 'cab ')[col]}"
                        f"{(axis, craft[1])[col]}")
            ax.set_title(f"{axis} {what}")
            ax.set_ylabel(unit)
            ax.legend(loc="best", fontsize=8)
    cab = flight.cab_specific_force
    for col, axis in enumerate("xyz"):
        ax = axes[3, col]
        key = f"f{axis}_station"
        if key in a:
            ax.plot(t, a[key], label="aircraft, program's pilot station")
        ax.plot(t, cab[:, col], label="commanded cab (MXMDD.., tilt)")
        ax.plot(t, got.specific_force[:, col], "--", label="achieved cab")
        ax.set_title(f"specific force {axis} (body axes)")
        ax.set_ylabel("m/s^2")
        ax.legend(loc="best", fontsize=8)
    for i, name in enumerate(V.MOTION_BLOCK[:3]):
        line, = axes[4, 0].plot(t, si[name], label=name)
        axes[4, 0].plot(t, got.poses[:, i], "--", color=line.get_color(), label="achieved")
    axes[4, 0].set_title("position commands, achieved (dashed)")
    axes[4, 0].set_ylabel("m")
    for i, name in enumerate(V.MOTION_BLOCK[3:]):
        line, = axes[4, 1].plot(t, si[name] * deg, label=name)
        axes[4, 1].plot(t, got.poses[:, 3 + i] * deg, "--", color=line.get_color())
    axes[4, 1].set_title("attitude commands, achieved (dashed)")
    axes[4, 1].set_ylabel("deg")
    for i in range(6):
        line, = axes[4, 2].plot(t, got.legs[:, i], label=f"leg {i + 1}")
        axes[4, 2].plot(t, flight.legs[:, i], color=line.get_color(), linewidth=0.5)
    g = geometry or flight.geometry
    for end in (g.leg_min, g.leg_max):
        axes[4, 2].axhline(end, color="k", linestyle="--", linewidth=1)
    axes[4, 2].set_title("legs achieved, commanded (thin); dashed: stroke ends")
    axes[4, 2].set_ylabel("m")
    for ax in axes[4]:
        ax.legend(loc="best", fontsize=8)
        ax.set_xlabel("t (s)")
    scenario = scenario_params.titled(flight.scenario, scenario_params.recorded(flight.meta))
    _save(fig, path, write, f"kss747 fly: {scenario} - aircraft and simulator, "
          "MAINMN1/MAINMN2 (1975) on the emulated Sigma 2", rect=(0, 0, 1, 0.98))


# ------------------------------------------------------------------ kss747 compare

@dataclass(frozen=True, eq=False)
class ComparePanel:
    """One variable of a comparison: the three runs in SI (``written`` None where the
    as-written model has no such quantity) and emulator - as-programmed in LSB with its bound."""

    symbol: str
    unit: str
    emulator: np.ndarray
    programmed: np.ndarray
    written: np.ndarray | None
    diff_lsb: np.ndarray
    bound_lsb: float


def plot_compare(path: str | Path, t: np.ndarray, panels: list[ComparePanel], title: str, *,
                 write: Write | None = None) -> None:
    """A column per variable: the time histories of the three models above, the difference
    emulator - as-programmed (LSB) with the derived bound below; to ``path`` by ``write`` if
    given (``_writer``)."""
    write = _writer(path, write)
    plt = _pyplot()
    fig, axes = plt.subplots(2, len(panels), figsize=(4.5 * len(panels), 6), squeeze=False,
                             sharex=True, gridspec_kw={"height_ratios": [2, 1]})
    for col, p in enumerate(panels):
        top, bottom = axes[0, col], axes[1, col]
        if p.written is not None:
            top.plot(t, p.written, color="0.6", lw=2.5, label="as written (report, SI)")
        top.plot(t, p.programmed, color="C0", lw=1.2, label="as programmed (float)")
        top.plot(t, p.emulator, color="C3", lw=0.8, ls="--", label="emulated Sigma 2")
        top.set_title(p.symbol, fontsize=10)
        top.set_ylabel(p.unit)
        bottom.plot(t, p.diff_lsb, color="C3", lw=0.8)
        for sign in (1, -1):
            bottom.axhline(sign * p.bound_lsb, color="k", ls=":", lw=0.8)
        bottom.set_ylabel("emulator - programmed (LSB)")
        bottom.set_xlabel("t (s)")
    axes[0, 0].legend(fontsize=8)
    _save(fig, path, write, title + "   (dotted: derived bound)", title_size=10)


# ------------------------------------------------------------------ the OMCT

BODE_STYLES = {"emulated": ("tab:red", "-", "o", "emulated (1975 program on sigma2)"),
               "achieved": ("tab:orange", "-", "D", "achieved (MOTOUT and the base)"),
               "as_programmed": ("tab:blue", "--", "s", "as-programmed (float)"),
               "as_written": ("0.45", "-", "^", "as-written (report)"),
               "prediction": ("k", ":", None, "as-written, analytic (20 Hz)"),
               "continuous": ("tab:green", ":", None, "report's transfer functions (s)")}
"""Line colour, style, marker and legend of each curve of an OMCT Bode plot."""


def plot_bode(path: str | Path, omega: np.ndarray, curves: dict[str, np.ndarray],
              title: str, gain_unit: str, dense: np.ndarray | None = None, *,
              write: Write | None = None) -> None:
    """One OMCT test in the standard's layout: gain (log) over the phase (deg), both against
    log frequency (rad/s). ``curves``: name (``BODE_STYLES``) -> complex response at ``omega``,
    or at ``dense`` (rad/s) for the analytic curves; to ``path`` by ``write`` if given."""
    write = _writer(path, write)
    plt = _pyplot()
    fig, (ax_g, ax_p) = plt.subplots(2, 1, figsize=(7.5, 7), sharex=True)
    for name, h in curves.items():
        colour, style, marker, label = BODE_STYLES[name]
        w = omega if marker else dense
        ax_g.loglog(w, np.abs(h), color=colour, linestyle=style, marker=marker, ms=4,
                    label=label)
        ax_p.semilogx(w, np.degrees(np.unwrap(np.angle(h))), color=colour, linestyle=style,
                      marker=marker, ms=4)
    ax_g.set_ylabel(f"gain ({gain_unit})")
    ax_p.set_ylabel("phase (deg)")
    ax_p.set_xlabel("frequency (rad/s)")
    for ax in (ax_g, ax_p):
        ax.grid(True, which="both", alpha=0.3)
    ax_g.legend(fontsize=8)
    _save(fig, path, write, title, title_size=10)


# ------------------------------------------------------------------ Fig. 1, both VRRD scales

FIG1_PANELS = (("bank", "phi", "MROLLC", "deg"), ("roll rate", "p", "MROLLMD", "deg/s"),
               ("roll acceleration", "pdot", "SROLLDD", "deg/s^2"))
"""Fig. 1's three panels: title, aircraft channel, simulator word, unit."""


def plot_fig1_scales(path: str | Path, flights: dict, agreement: dict, *,
                     write: Write | None = None) -> None:
    """Fig. 1's three panels (aircraft vs simulator) in one row per VRRD scale of ``flights``
    (scale -> ``Flight``), each row's roll-acceleration agreement (``kss747.fig1``) noted. To
    ``path`` by ``write`` if given (``_writer``)."""
    write = _writer(path, write)
    plt = _pyplot()
    fig, axes = plt.subplots(len(flights), 3, figsize=(15, 4 * len(flights)), sharex=True,
                             squeeze=False)
    deg = 180 / np.pi
    for row, (scale, f) in enumerate(flights.items()):
        for ax, (what, craft, sim, unit) in zip(axes[row], FIG1_PANELS):
            ax.plot(f.t, f.history.aircraft[craft] * deg, label=f"aircraft {craft}")
            ax.plot(f.t, f.si[sim] * deg, label=f"simulator {sim}")
            ax.set_title(f"{what}, VRRD at {scale:g} rad/s^2")
            ax.set_ylabel(unit)
            ax.legend(loc="best", fontsize=8)
        a = agreement[scale]
        axes[row, 2].text(0.02, 0.05, f"slope {a['slope']:.2f}, r = {a['correlation']:.3f}",
                          transform=axes[row, 2].transAxes)
    for ax in axes[-1]:
        ax.set_xlabel("t (s)")
    _save(fig, path, write, "Fig. 1 (aileron-step): aircraft vs simulator under both VRRD "
          "scales")
