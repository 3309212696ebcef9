"""The aircraft: our variant of JSBSim's Boeing 747 flies the scenarios that drive the 1975
motion program.

``FLOWN`` (name -> ``Scenario``), ``SECONDS`` (name -> the duration its script is written
for) and ``turbulence(severity, seed, model)`` are the interface;
``fly(name, seconds, **params)`` returns a ``kss747.scenarios.History``. Modules: ``loading``
(cited weights, c.g., inertia), ``plans`` (the scenarios: loading, trim, pilot; no JSBSim),
``named`` (``FLOWN``, the plans as scenarios),
``variant`` (our aircraft file, generated), ``model`` (the JSBSim session), ``pilots`` (the
control loops, JSBSim channels), ``recorder`` (what is recorded, the frame sums), ``station``
(the cues at the program's pilot station), ``sampling`` (120 -> 20 Hz, the program's input
terms), ``flown`` (flying a plan), ``cache`` (flown histories on disk), ``progress`` (a long
flight's progress callback). Importing this package does not import JSBSim: flying does.
"""
from kss747.aircraft.named import FLOWN, turbulence
from kss747.aircraft.plans import SECONDS
from kss747.errors import AircraftError

__all__ = ["FLOWN", "SECONDS", "AircraftError", "fly", "turbulence"]


def __getattr__(name: str):
    """``fly``: ``kss747.aircraft.flown.flown_history``, imported (with JSBSim) on first use."""
    if name == "fly":
        from kss747.aircraft.flown import flown_history  # deferred: JSBSim only when flying
        return flown_history
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
