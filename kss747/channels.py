"""THE names of every channel a figure draws or a flight file saves: a plain name for the
reader, the symbol or column key in brackets ("simulator bank (MROLLC)").

A program word's unit comes from ``kss747.variables`` (its one source); the channels that are
no word - the aircraft's (``scenarios.AIRCRAFT_KEYS``), the cab's specific force, the legs,
what the base achieves - have their unit here. ``label(key)`` is what every legend, panel and
table shows; a word without a plain name here is named by its ``variables`` description.
"""
from __future__ import annotations

from kss747 import variables as V

AXES = ("x", "y", "z", "psi", "theta", "phi")
"""The pose axes (``kss747.platform.AXES``)."""
_POSE = {"x": "surge", "y": "sway", "z": "heave", "psi": "heading", "theta": "pitch",
         "phi": "bank"}
_RATE = {"p": "roll rate", "q": "pitch rate", "r": "yaw rate"}
_ACC = {"pdot": "roll acceleration", "qdot": "pitch acceleration", "rdot": "yaw acceleration"}

NAMES: dict[str, tuple[str, str]] = {
    # the aircraft (History.aircraft), SI
    "phi": ("aircraft bank", "rad"), "theta": ("aircraft pitch", "rad"),
    "psi": ("aircraft heading", "rad"),
    **{k: (f"aircraft {v}", "rad/s") for k, v in _RATE.items()},
    **{k: (f"aircraft {v}", "rad/s^2") for k, v in _ACC.items()},
    **{f"f{a}_pilot": (f"aircraft specific force {a} at the pilot's eye", "m/s^2")
       for a in "xyz"},
    **{f"f{a}_station": (f"aircraft specific force {a} at the program's pilot station",
                         "m/s^2") for a in "xyz"},
    # the simulator: the program's words (units from kss747.variables)
    "MROLLC": ("simulator bank", ""), "MPITCHC": ("simulator pitch", ""),
    "MYAWC": ("simulator heading", ""),
    "MXC": ("simulator surge", ""), "MYC": ("simulator sway", ""),
    "MZC": ("simulator heave", ""), "MZ": ("simulator heave with bumps", ""),
    "MROLLMD": ("simulator roll rate, washed out", ""),
    "MPITCHMD": ("simulator pitch rate, washed out", ""),
    "MYAWMD": ("simulator yaw rate, washed out", ""),
    "SROLLDD": ("simulator roll acceleration, filtered sum", ""),
    "SPITCHDD": ("simulator pitch acceleration, filtered sum", ""),
    "MYAWDD": ("simulator yaw acceleration, high-passed", ""),
    # what the program commands the cab, and the legs (kss747.harness)
    **{f"cab_f{a}": (f"commanded cab specific force {a}", "m/s^2") for a in "xyz"},
    **{f"leg{i}": (f"commanded leg {i}", "m") for i in range(1, 7)},
    # what the base achieves (kss747.achieved.Achieved.columns)
    **{f"achieved_leg{i}": (f"achieved leg {i}", "m") for i in range(1, 7)},
    **{f"achieved_{a}": (f"achieved {_POSE[a]}", "rad" if a in AXES[3:] else "m")
       for a in AXES},
    **{f"achieved_f{a}": (f"achieved cab specific force {a}", "m/s^2") for a in "xyz"},
    **{f"achieved_{k}": (f"achieved cab {v}", "rad/s") for k, v in _RATE.items()},
}
"""key -> (plain name, unit; "" for a program word, whose unit is ``variables``')."""


def name(key: str) -> str:
    """The plain name of ``key``: this table's, else the word's ``variables`` description up
    to its first comma (``UnknownVariableError`` for a key that is neither)."""
    if key in NAMES:
        return NAMES[key][0]
    return V.variable(key).description.split(",")[0]


def label(key: str) -> str:
    """"plain name (KEY)": what a legend, a panel title or a table shows."""
    return f"{name(key)} ({key})"


def unit(key: str) -> str:
    """The SI unit of ``key`` (this table's, else ``variables``')."""
    if key in NAMES and NAMES[key][1]:
        return NAMES[key][1]
    return V.variable(key).unit
