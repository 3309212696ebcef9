"""Fig. 1 of the report (bank, roll rate, roll acceleration: aircraft vs simulator) under both
readings of VRRD's interface scale (``variables.VRRD_SCALE``: 4 rad/s^2, the listing; 2, the
summation section and Fig. 1c).

``flight(scale)`` flies ``aileron-step`` (the report's Fig. 1 case) with p dot delivered at
``scale``: the scenario's VRRD multiplied by VRRD_SCALE / scale before it is quantised to its
word (``sweep.scaled_history``, as the sweep variant ``scale = { VRRD = 2 }`` does; the
aircraft's own histories are not scaled). ``agreement`` is the least-squares slope (through
zero) and the correlation of the simulator's roll-acceleration sum SROLLDD against the
aircraft's p dot; ``plot`` draws the three panels for both scales (``docs/fig1-vrrd-scale.png``:
``python tools/fig1_vrrd.py``).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from kss747 import catalog, flight_plots, harness
from kss747 import variables as V
from kss747.scenarios import Scenario
from kss747.sweep import scaled_history

SCALES = (V.VRRD_SCALE, V.VRRD_SCALE_ALTERNATIVE)
"""rad/s^2: the two readings, the default first."""
SECONDS = 12.0
"""s: Fig. 1's span (the roll from 1 s, aileron neutral at 6 s, the turn after)."""


def scaled_flight(scale: float, scenario: str = "aileron-step", seconds: float = SECONDS):
    """``harness.fly`` of ``scenario`` with VRRD delivered at ``scale`` rad/s^2."""
    base = catalog.get(scenario)
    factor = {"VRRD": V.VRRD_SCALE / scale}
    sc = Scenario(base.name, base.description,
                  lambda s: scaled_history(base.history(s), factor), base.kind)
    return harness.fly(sc, seconds)


def agreement(f) -> dict[str, float]:
    """Slope (least squares through zero) and correlation of SROLLDD against p dot."""
    sim, craft = f.si["SROLLDD"], np.asarray(f.history.aircraft["pdot"], float)
    slope = float(np.dot(sim, craft) / np.dot(craft, craft))
    return {"slope": slope, "correlation": float(np.corrcoef(sim, craft)[0, 1])}


def plot(path: str | Path, seconds: float = SECONDS) -> dict[float, dict[str, float]]:
    """Draw Fig. 1's three panels for each of ``SCALES`` to ``path``
    (``flight_plots.plot_fig1_scales``); the agreement of each."""
    flights = {scale: scaled_flight(scale, seconds=seconds) for scale in SCALES}
    out = {scale: agreement(f) for scale, f in flights.items()}
    flight_plots.plot_fig1_scales(path, flights, out)
    return out
