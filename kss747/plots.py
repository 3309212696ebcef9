"""Every figure of kss747, drawn with matplotlib (imported only when a figure is drawn).

Callers hand over plain data (arrays in SI, titles); nothing here computes kinematics or runs
the machine. Every plot function builds a ``matplotlib.figure.Figure`` (no pyplot: no backend
is chosen, nothing is left open; a notebook shows the returned Figure) with a grid on every
panel, and returns it; it writes a file only when given a path. The format comes from the
file name's suffix (PNG if none) and is checked by ``figure_format`` before any run, so a bad
name never costs a run. ``span`` cuts a time window (``kss747 fly --window``) out of a flight.
"""
from __future__ import annotations

import io
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np

from kss747 import channels, checks
from kss747.errors import Kss747ArgumentError, OutputError, PlotError
from kss747.outputs import check_writable, write_file
from sigma2.text import printable


def new_figure(rows: int, cols: int, figsize: tuple[float, float], **kwargs: Any):
    """(Figure, axes (rows, cols)): a figure of its own, outside pyplot."""
    from matplotlib.figure import Figure  # deferred: matplotlib only to draw
    fig = Figure(figsize=figsize)
    return fig, fig.subplots(rows, cols, squeeze=False, **kwargs)


def span(t: np.ndarray, window: tuple[float, float] | None) -> slice:
    """The frames of ``t`` (s) within ``window`` (t0, t1) s, both ends included; all of them
    if None. A window that is no two finite numbers with t0 < t1 is a
    ``Kss747ArgumentError`` (``kss747.checks``)."""
    if window is None:
        return slice(None)
    ends = checks.reals(window, "window", 1)
    if ends.shape != (2,) or not np.isfinite(ends).all() or not ends[0] < ends[1]:
        raise Kss747ArgumentError(f"window must be (t0, t1) s with t0 < t1, not {window!r:.60}")
    t0, t1 = ends
    return slice(int(np.searchsorted(t, t0 - 1e-9, "left")),
                 int(np.searchsorted(t, t1 + 1e-9, "right")))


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
        check_writable(path)
    except OutputError as exc:
        raise PlotError(str(exc)) from None
    return fmt


Write = Callable[[str, bytes], None]
"""Where a figure goes: ``write(path, data)``, e.g. a command's ``OutputSet.write``."""


def _writer(path: str | Path | None, write: Write | None) -> Write | None:
    """None without a path; ``write`` (whose owner checked ``path``), else ``write_file`` with
    ``path`` checked now; either way the format is, before anything is drawn."""
    if path is None:
        return None
    if write is None:
        check_plot(path)
        return write_file
    figure_format(path)
    return write


def _save(fig: Any, path: str | Path | None, write: Write | None, title: str,
          dpi: float = 100, title_size: float | None = None, rect: tuple | None = None):
    """Title ``fig``, grid every panel, show every text in it printable
    (``sigma2.text.printable``: a file name that is not UTF-8; matplotlib cannot lay such text
    out), lay it out (within ``rect``); with a ``path``, render it in memory and hand it to
    ``write``. Returns ``fig``."""
    from matplotlib.text import Text
    fig.suptitle(title, **({} if title_size is None else {"fontsize": title_size}))
    for ax in fig.axes:
        ax.grid(True, alpha=0.35)
    for item in fig.findobj(Text):
        item.set_text(printable(item.get_text()))
    fig.tight_layout(rect=rect)
    if path is None:
        return fig
    buffer = io.BytesIO()
    fig.savefig(buffer, format=figure_format(path), dpi=dpi)
    try:
        write(str(path), buffer.getvalue())
    except OutputError as exc:
        raise PlotError(str(exc)) from None
    return fig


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


def plot_base_panels(path: str | Path | None, panels: list[BasePanel], title: str, *,
                     write: Write | None = None):
    """Up to 15 motion-base panels (3 x 5), one scale per view; the Figure, written to exactly
    ``path`` if given (by ``write`` if given, see ``_writer``)."""
    from matplotlib.transforms import Bbox
    write = _writer(path, write)
    fig, axes = new_figure(3, 5, (20, 11.5))
    for ax, panel in zip(axes.flat, panels):
        if panel.neutral is not None:
            _draw_base(ax, panel.neutral, panel.view, "0.75", True)
        _draw_base(ax, panel.pose, panel.view, "tab:blue", False)
        ax.set_aspect("equal")
        ax.set_title(panel.title, fontsize=9)
        ax.set_xlabel(VIEW_LABELS[panel.view][0], fontsize=7)
        ax.set_ylabel(VIEW_LABELS[panel.view][1], fontsize=7)
        ax.tick_params(labelsize=7)
    for view in VIEWS:  # one scale per view, so the panels of a view compare at a glance
        same = [ax for ax, panel in zip(axes.flat, panels) if panel.view == view]
        box = Bbox.union([ax.dataLim for ax in same])
        for ax in same:
            ax.set_xlim(box.x0 - 0.2, box.x1 + 0.2)
            ax.set_ylim(box.y0 - 0.2, box.y1 + 0.2)
    return _save(fig, path, write, title, dpi=80, title_size=10)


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


def plot_compare(path: str | Path | None, t: np.ndarray, panels: list[ComparePanel],
                 title: str, *, write: Write | None = None,
                 window: tuple[float, float] | None = None):
    """A column per variable (titled ``channels.label``): the time histories of the three
    models above, the difference emulator - as-programmed (LSB) with the derived bound below,
    within ``window`` (t0, t1) s if given (``span``). The Figure, written to ``path`` if given
    (by ``write`` if given: ``_writer``)."""
    write = _writer(path, write)
    fig, axes = new_figure(2, len(panels), (4.5 * len(panels), 6), sharex=True,
                           gridspec_kw={"height_ratios": [2, 1]})
    s = span(t, window)
    t = t[s]
    for col, p in enumerate(panels):
        top, bottom = axes[0, col], axes[1, col]
        if p.written is not None:
            top.plot(t, p.written[s], color="0.6", lw=2.5, label="as written (report, SI)")
        top.plot(t, p.programmed[s], color="C0", lw=1.2, label="as programmed (float)")
        top.plot(t, p.emulator[s], color="C3", lw=0.8, ls="--", label="emulated Sigma 2")
        top.set_title(channels.label(p.symbol), fontsize=10)
        top.set_ylabel(p.unit)
        bottom.plot(t, p.diff_lsb[s], color="C3", lw=0.8)
        for sign in (1, -1):
            bottom.axhline(sign * p.bound_lsb, color="k", ls=":", lw=0.8)
        bottom.set_ylabel("emulator - programmed (LSB)")
        bottom.set_xlabel("t (s)")
    axes[0, 0].legend(fontsize=8)
    return _save(fig, path, write, title + "   (dotted: derived bound)", title_size=10)


# ------------------------------------------------------------------ the OMCT

BODE_STYLES = {"emulated": ("tab:red", "-", "o", "emulated (1975 program on sigma2)"),
               "achieved": ("tab:orange", "-", "D", "achieved (MOTOUT and the base)"),
               "as_programmed": ("tab:blue", "--", "s", "as-programmed (float)"),
               "as_written": ("0.45", "-", "^", "as-written (report)"),
               "prediction": ("k", ":", None, "as-written, analytic (20 Hz)"),
               "continuous": ("tab:green", ":", None, "report's transfer functions (s)")}
"""Line colour, style, marker and legend of each curve of an OMCT Bode plot."""


def plot_bode(path: str | Path | None, omega: np.ndarray, curves: dict[str, np.ndarray],
              title: str, gain_unit: str, dense: np.ndarray | None = None, *,
              write: Write | None = None):
    """One OMCT test in the standard's layout: gain (log) over the phase (deg), both against
    log frequency (rad/s). ``curves``: name (``BODE_STYLES``) -> complex response at ``omega``,
    or at ``dense`` (rad/s) for the analytic curves. The Figure, written to ``path`` if given
    (by ``write`` if given)."""
    write = _writer(path, write)
    fig, axes = new_figure(2, 1, (7.5, 7), sharex=True)
    ax_g, ax_p = axes[:, 0]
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
    return _save(fig, path, write, title, title_size=10)
