"""What a notebook shows of the application's results: a short text repr (at most
``MAX_LINES`` lines of at most ``WIDTH`` characters) and an HTML table of the same facts, for
``harness.Flight``, ``scenarios.History``, ``compare.ScenarioComparison``,
``timing_report.TimingReport`` and ``omct.OmctResult`` (the ``summarised`` class decorator with
each one's ``*_summary``); and a flight as a pandas DataFrame (``dataframe``; pandas is the
optional extra ``pandas``).

A summary is (title, rows): each row a (name, value) pair of plain text. Nothing here imports
the classes it summarises; it reads their attributes.
"""
from __future__ import annotations

import html
import math
from typing import Any, Callable, Mapping

import numpy as np

from kss747.errors import MissingExtraError

MAX_LINES = 20
WIDTH = 100
Summary = tuple[str, list[tuple[str, str]]]


def _cut(line: str) -> str:
    return line if len(line) <= WIDTH else line[:WIDTH - 3] + "..."


def summary_text(summary: Summary) -> str:
    """The title, then one ``name: value`` line per row; at most ``MAX_LINES`` lines."""
    title, rows = summary
    lines = [f"<{title}>"] + [f"  {name:16s}: {value}" for name, value in rows]
    if len(lines) > MAX_LINES:
        lines = lines[:MAX_LINES - 1] + [f"  ... {len(lines) - MAX_LINES + 1} more"]
    return "\n".join(map(_cut, lines))


def html_table(summary: Summary) -> str:
    """The same facts as an HTML table (escaped)."""
    title, rows = summary
    body = "".join(f"<tr><th style='text-align:left'>{html.escape(n)}</th>"
                   f"<td style='text-align:left'>{html.escape(v)}</td></tr>" for n, v in rows)
    return f"<div><strong>{html.escape(title)}</strong><table>{body}</table></div>"


def summarised(summary: Callable[[Any], Summary]):
    """Class decorator: ``__repr__`` (``text``) and ``_repr_html_`` (``html_table``) of
    ``summary(obj)``; put it above ``@dataclass``, whose own repr it replaces."""
    def decorate(cls):
        cls.__repr__ = lambda self: summary_text(summary(self))
        cls._repr_html_ = lambda self: html_table(summary(self))
        return cls
    return decorate


def _names(keys, most: int = 8) -> str:
    keys = list(keys)
    shown = ", ".join(keys[:most])
    return shown + (f" ... ({len(keys)} in all)" if len(keys) > most else "") if keys else "none"


def _peaks(f, symbols, unit: str, scale: float) -> str:
    """Each symbol's largest magnitude with its sign, in ``unit``."""
    out = []
    for s in symbols:
        x = f.si[s]
        out.append(f"{s} {x[int(np.argmax(np.abs(x)))] * scale:+.3g}" if len(x) else s)
    return ", ".join(out) + f" {unit}"


def history_summary(h) -> Summary:
    """A ``scenarios.History``."""
    on = {name: int(np.sum(x)) for name, x in h.discretes.items() if np.any(x)}
    return (f"History: {h.frames} frames x 50 ms = {h.frames * 0.05:g} s", [
        ("inputs (SI)", _names(h.si)),
        ("discretes", ", ".join(f"{n} {k} frame(s)" for n, k in on.items()) or "all off"),
        ("aircraft", _names(h.aircraft)),
        ("meta", _names(f"{k}={v}" for k, v in h.meta.items() if isinstance(v, (str, int,
                                                                                float)))),
    ])


def flight_summary(f) -> Summary:
    """A ``harness.Flight``: what it flew, its peaks, its limits, its time, what it holds."""
    v = f.limits.violations
    acted = f.achieved.limited_frames()
    rows = [("peak position", _peaks(f, ("MXC", "MYC", "MZC"), "m", 1.0)),
            ("peak attitude", _peaks(f, ("MYAWC", "MPITCHC", "MROLLC"), "deg", 180 / math.pi)),
            ("command limits", f"{len(v)} violation(s)" + (
                f"; first {v[0].kind} {v[0].item} at {v[0].time:.2f} s" if v else "")),
            ("limiting acted", ", ".join(f"{n} {len(k)} frame(s)" for n, k in acted.items())
             or "none"),
            ("legs achieved", f"{f.achieved.legs.min():.3f} .. {f.achieved.legs.max():.3f} m")]
    if f.frames:
        us = f.frame_us()
        rows.append(("CPU time/frame", f"mean {us.mean() / 1000:.2f} ms, max "
                                       f"{us.max() / 1000:.2f} ms (modelled)"))
    rows += [("words", f"{len(f.words)} recorded symbols (.words uint16, .si SI)"),
             ("aircraft", _names(f.history.aircraft)),
             ("use", ".to_dataframe(), .plot(path=None, window=(t0, t1), layout='full'|"
                     "'fig1')")]
    return (f"Flight {f.scenario!r}: {f.frames} frames x 50 ms = {f.frames * 0.05:g} s, "
            f"{f.interpreter} engine", rows)


def comparison_summary(c) -> Summary:
    """A ``compare.ScenarioComparison``: the verdict and its worst rows."""
    rows = sorted(c.rows.values(), key=lambda r: -(r.max_lsb / r.bound_lsb if r.bound_lsb
                                                    else math.inf * (r.max_lsb > 0)))
    out = [(r.symbol, f"max {r.max_lsb:g} LSB, bound {r.bound_lsb:g} LSB"
            f"{'' if r.within else ' - OVER'}") for r in rows[:5]]
    bad = sum(not r.within for r in c.rows.values())
    verdict = "every variable within its bound" if not bad else f"{bad} variable(s) OVER"
    return (f"ScenarioComparison {c.name!r}: {len(c.t)} frames, {len(c.rows)} variables, "
            f"{verdict}", [("worst", "emulator - as-programmed / derived bound")] + out)


def timing_summary(r) -> Summary:
    """A ``timing_report.TimingReport``: the frame time and each program's share."""
    us = r.frame_us
    rows = [("frame time", f"mean {us.mean():.0f} us, max {us.max():.0f} us (modelled)")]
    rows += [(name, f"mean {r.microseconds[:, i].mean():.0f} us")
             for i, name in enumerate(r.programs) if r.microseconds[:, i].any()]
    rows.append(("model", r.model.describe()))
    return f"TimingReport {r.scenario!r}: {r.frames} frames", rows


def omct_summary(r) -> Summary:
    """An ``omct.OmctResult``: per test the emulated gain and phase range."""
    rows = []
    for n, models in r.responses.items():
        h = models.get("emulated") or next(iter(models.values()))
        rows.append((f"test {n}", f"gain {h.gain.min():.3g} .. {h.gain.max():.3g}, phase "
                                  f"{h.phase_deg.min():.0f} .. {h.phase_deg.max():.0f} deg "
                                  f"({', '.join(models)})"))
    w = r.frequencies
    return (f"OMCT result: {len(r.responses)} test(s), {len(w)} frequencies "
            f"{w[0]:g} .. {w[-1]:g} rad/s, amplitude x {r.scale:g}", rows)


def dataframe(columns: Mapping[str, tuple[str, np.ndarray]], meta: Mapping[str, object]):
    """A pandas DataFrame of ``columns`` (name -> (unit, values), ``harness.columns``) indexed
    by ``t`` (s); ``attrs["units"]``: name -> unit, ``attrs["meta"]``: ``meta``.
    ``MissingExtraError`` without pandas."""
    try:
        import pandas as pd  # deferred: optional extra [pandas]
    except ImportError:
        raise MissingExtraError("Flight.to_dataframe needs pandas: pip install "
                                "'sigma2-kss747[pandas]' (or pip install pandas)") from None
    df = pd.DataFrame({name: x for name, (_, x) in columns.items() if name != "t"},
                      index=pd.Index(columns["t"][1], name="t"))
    df.attrs["units"] = {name: unit for name, (unit, _) in columns.items()}
    df.attrs["meta"] = dict(meta)
    return df
