"""One run of a sweep flown, and its metrics as one table row.

``fly_run`` flies a ``Run`` (``kss747.harness.fly`` on an image whose Table 2 constants are
patched by symbol, ``dec_constants.patched_image``, with the per-address profile for the
audit's columns, ``kss747.audit.columns``) and returns its row, or the row of its error: a failing
run never stops the others.

The simulator's cues (``kss747.cues.cue_errors``): RMS and peak |simulator - aircraft| of the
cab's achieved motion (``cues.flight_cab``: the base driven by MOTOUT's words) and, prefixed
``cmd_``, of the commanded one (``cues.cab``: the program's MXMDD.. and the body rates of its
attitude), against the aircraft's at the program's pilot station (``fx_station``.., ``p q r``);
``kss747.cues`` says how each is formed. The spec's ``[cues]`` columns are
``kss747.cue_columns``. A scenario file need not hold those aircraft channels
(docs/scenarios.md#files): a cue whose channel the history lacks has no error columns
(None, an empty cell).
"""
from __future__ import annotations

import dataclasses
import functools
from typing import Any, Mapping

import numpy as np

from kss747 import catalog, cue_columns
from kss747 import platform as pf
from kss747.aircraft import turbulence
from kss747.audit import columns as audit_columns
from kss747.cues import cue_errors
from kss747.dec_constants import patched_image
from kss747.harness import fly
from kss747.scenarios import Scenario
from kss747.sweep.spec import INPUT_GROUPS, Run

COMMANDS = (("MXC", "m"), ("MYC", "m"), ("MZC", "m"),
            ("MYAWC", "rad"), ("MPITCHC", "rad"), ("MROLLC", "rad"))
"""The six motion commands (Appendix A) and their SI units."""


def scaled_history(history, scales: Mapping[str, float]):
    """A History whose input signals are multiplied by their factor (group or symbol)."""
    factor = {s: f for target, f in scales.items() for s in INPUT_GROUPS.get(target, (target,))}
    si = {s: np.asarray(x) * factor.get(s, 1.0) for s, x in history.si.items()}
    return dataclasses.replace(history, si=si)


@functools.lru_cache(maxsize=4)
def _history(scenario: str, params: tuple, seconds: float):
    """A scenario's History, kept for the next variant of the same flight in this process."""
    return (turbulence(**dict(params)) if params else catalog.get(scenario)).history(seconds)


def scenario_of(run: Run):
    """The run's Scenario: the catalog's (turbulence with the run's parameters), its inputs
    scaled by the run's factors."""
    base = catalog.get(run.scenario)
    scales = dict(run.scales)
    return Scenario(base.name, base.description, lambda seconds: scaled_history(
        _history(run.scenario, run.params, seconds), scales), base.kind)


def stroke_used(legs: np.ndarray, geometry) -> float:
    """Percent: the largest leg excursion from its neutral length toward the stroke end it
    approaches, over the distance from neutral to that end (100 = an end reached)."""
    neutral = pf.leg_lengths(np.zeros(6), geometry)
    up = (legs - neutral) / (geometry.leg_max - neutral)
    down = (neutral - legs) / (neutral - geometry.leg_min)
    return float(100.0 * np.max(np.maximum(up, down)))


def metrics(flight) -> dict[str, Any]:
    """The numbers of one flight's row (SI; see ``table.METRIC_COLUMNS``)."""
    row: dict[str, Any] = {"frames": int(flight.frames)}
    for symbol, unit in COMMANDS:
        row[f"peak_{symbol}_{unit}"] = float(np.max(np.abs(flight.si[symbol])))
    row["stroke_used_pct"] = stroke_used(flight.legs, flight.geometry)
    row["leg_min_m"] = float(flight.legs.min())
    row["leg_max_m"] = float(flight.legs.max())
    violations = flight.limits.violations
    row["limit_violations"] = len(violations)
    row["frames_over_limit"] = int(np.sum(flight.limits.status == "over"))
    row["first_violation"] = " ".join(violations[0].display().split()) if violations else ""
    row["achieved_stroke_used_pct"] = stroke_used(flight.achieved.legs, flight.geometry)
    row["frames_limited"] = int(sum(flight.achieved.limits.values()).any(axis=1).sum())
    row.update(cue_errors(flight))
    us = flight.frame_us()
    row["cpu_mean_us"] = float(np.mean(us))
    row["cpu_max_us"] = float(np.max(us))
    return row


def error_row(exc: BaseException) -> dict[str, Any]:
    """The row of a run that failed with ``exc``."""
    return {"status": "error", "error": f"{type(exc).__name__}: {exc}"}


def fly_run(run: Run) -> dict[str, Any]:
    """Fly one run and return its row; any error is caught and recorded in the row."""
    try:
        image = patched_image(run.constants)
        flight = fly(scenario_of(run), run.seconds, image=image, profile=True)
        return {"status": "ok", "error": "", **metrics(flight),
                **audit_columns.flight_values(flight, image),
                **cue_columns.values(flight, run.cues, image)}
    except Exception as exc:         # a failing run is a row of the table, never the end
        return error_row(exc)
