"""The aircraft: our variant of JSBSim's Boeing 747 flies the scenarios that drive the 1975
motion program.

``FLOWN`` (name -> ``Scenario``), ``SECONDS`` (name -> the duration its script is written
for) and ``turbulence(severity, seed, model)`` are the interface;
``fly(name, seconds, **params)`` returns a ``kss747.scenarios.History``. Modules: ``loading``
(cited weights, c.g., inertia), ``variant`` (our aircraft file, generated), ``model`` (the JSBSim
session), ``pilots`` (the control loops, JSBSim channels), ``recorder`` (what is recorded, the
frame sums), ``station`` (the cues at the program's pilot station), ``sampling`` (120 -> 20 Hz,
the program's input terms), ``flown`` (the scenarios), ``cache`` (flown histories on disk).
"""
from kss747.aircraft.flown import FLOWN, SECONDS, fly, turbulence
from kss747.aircraft.model import AircraftError

__all__ = ["FLOWN", "SECONDS", "AircraftError", "fly", "turbulence"]
