"""``kss747 compare``'s reports of a comparison: every scenario (``compare_all``), JSON
(``comparison_json``), text (``scenario_table``) and the worst cases drawn
(``plot_comparison``)."""
from __future__ import annotations

from typing import Mapping

from kss747 import catalog, perception, plots, scenario_params
from kss747 import reference as ref
from kss747.compare import Row, ScenarioComparison, compare_scenario
from kss747.cues import CUES

DEFAULT_SECONDS = 60.0
"""Default length of every scenario of ``kss747 compare`` (s)."""


def compare_all(names, seconds: float = DEFAULT_SECONDS) -> dict[str, ScenarioComparison]:
    """``compare_scenario`` for each named scenario (``kss747.catalog``), in order."""
    return {n: compare_scenario(catalog.get(n), seconds) for n in names}


def comparison_json(results: Mapping[str, ScenarioComparison]) -> dict:
    """``{"ok", "scenarios": {NAME: {"outputs": {SYMBOL: {...}}, "states": {...},
    "perceived_motion": {...} or None, "cue_errors": {...} or None}}, "params": {NAME:
    {PARAMETER: value}}}`` (``perception.Assessment.as_json``, ``cues.cue_errors``; ``params``:
    each scenario's, {} if it has none)."""
    scenarios = {}
    for name, c in results.items():
        groups = {"outputs": {}, "states": {}}
        for n, r in c.rows.items():
            groups["outputs" if r.role == "output" else "states"][n] = r.as_json()
        groups["perceived_motion"] = c.perceived.as_json() if c.perceived else None
        groups["cue_errors"] = dict(c.cue_errors) or None
        scenarios[name] = groups
    return {"ok": all(c.ok for c in results.values()), "scenarios": scenarios,
            "params": {name: dict(c.params) for name, c in results.items()}}


def _g(x: float | None) -> str:
    return "-" if x is None else f"{x:.3g}"


def scenario_table(c: ScenarioComparison) -> str:
    """One scenario as text: a line per variable, outputs first."""
    head = (f"{'symbol':<9} {'role':<6} {'max LSB':>8} {'rms LSB':>8} {'bound':>8} "
            f"{'max SI':>10} {'unit':<8} {'prog-writ SI':>12}  within")
    lines = [f"scenario {scenario_params.titled(c.name, c.params)}: {len(c.t)} frames, "
             f"{'all within their bounds' if c.ok else 'NOT all within their bounds'}", head]
    rows = sorted(c.rows.values(), key=lambda r: r.role != "output")
    for r in rows:
        mark = "yes" if r.within else ("WRAPPED" if r.wrapped else "NO")
        lines.append(f"{r.symbol:<9} {r.role:<6} {r.max_lsb:8.2f} {r.rms_lsb:8.2f} "
                     f"{r.bound_lsb:8.2f} {r.max_si:10.3g} {r.unit:<8} "
                     f"{_g(r.written_max_si):>12}  {mark}")
    if c.cue_errors:
        lines += ["", "cue errors, |cab - aircraft| RMS / peak (specific force m/s^2, rates "
                  "rad/s):"]
        for prefix, what in (("", "achieved "), ("cmd_", "commanded")):
            lines.append(f"  {what} " + "  ".join(
                f"{stem} {c.cue_errors[f'{prefix}{stem}_rms_{unit}']:.3g}/"
                f"{c.cue_errors[f'{prefix}{stem}_peak_{unit}']:.3g}"
                for stem, _, unit in CUES))
    if c.perceived is not None:
        lines += ["", perception.perceived_table(c.perceived, c.name)]
    return "\n".join(lines)


def worst(c: ScenarioComparison, count: int = 3) -> list[Row]:
    """The worst cases to plot: the output using the largest share of its bound, then the
    words with the largest differences in LSB (L/S rows are drawn as their M/S words)."""
    rows = [r for r in c.rows.values() if r.bound_lsb > 0 and r.symbol in ref.VARIABLES]
    out = [max((r for r in rows if r.role == "output"), key=lambda r: r.max_lsb / r.bound_lsb)]
    out += [r for r in sorted(rows, key=lambda r: r.max_lsb, reverse=True) if r not in out]
    return out[:count]


def plot_comparison(c: ScenarioComparison, path=None, count: int = 3, symbols=None, *, write=None,
         window=None):
    """The worst ``count`` variables of ``c`` (or the named ``symbols``): emulator,
    as-programmed, as-written in SI, and emulator - as-programmed in LSB against its bound,
    within ``window`` (t0, t1) s if given (``kss747.plots.plot_compare``: the Figure, written
    to ``path`` if given, by ``write`` if given)."""
    panels = []
    for r in (worst(c, count) if symbols is None else [c.rows[n] for n in symbols]):
        model = c.programmed.lsb(r.symbol)
        panels.append(plots.ComparePanel(
            r.symbol, r.unit, c.si(r.symbol, "emulator"), c.si(r.symbol, "programmed"),
            c.written.get(r.symbol), c.emulator[r.symbol] - model, r.bound_lsb))
    return plots.plot_compare(path, c.t, panels, f"kss747 compare: scenario "
                              f"{scenario_params.titled(c.name, c.params)}", write=write,
                              window=window)
