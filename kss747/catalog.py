"""Every named scenario: the kinematic ones (``kss747.scenarios``) and the flown ones
(``kss747.aircraft.FLOWN``, JSBSim's Boeing 747), plus a user's CSV / NPZ file by path."""
from __future__ import annotations

import os

from kss747 import checks
from kss747.aircraft import FLOWN
from kss747.kinematic_scenarios import KINEMATIC
from kss747.scenario_files import file_scenario
from kss747.scenarios import Scenario, ScenarioError

DEFAULT = "takeoff"
"""The main job's scenario (``kss747 fly`` without --scenario)."""


def scenarios() -> dict[str, Scenario]:
    """Every named scenario, flown first, by name."""
    return {**FLOWN, **KINEMATIC}


def scenario_names() -> list[str]:
    """The scenario names ``get`` accepts."""
    return list(scenarios())


def get(name_or_path: str) -> Scenario:
    """A scenario by name (a str), or from a file (``.csv`` / ``.npz``) by path (a str or
    ``os.PathLike``)."""
    if isinstance(name_or_path, os.PathLike):
        return file_scenario(name_or_path)
    checks.text(name_or_path, "scenario")
    found = scenarios().get(name_or_path)
    if found is not None:
        return found
    if name_or_path.lower().endswith((".csv", ".npz")) or (
            "\0" not in name_or_path and os.path.exists(name_or_path)):
        return file_scenario(name_or_path)
    raise ScenarioError(f"unknown scenario {name_or_path!r}; known: {', '.join(scenario_names())} "
                        "(or a .csv / .npz file)")


def scenario_files(names) -> list[str]:
    """The files among scenario ``names`` (each a name ``get`` takes): those that are no
    catalog name. A run reads them, so no output may be one."""
    known = scenarios()
    return [str(n) for n in names if isinstance(n, os.PathLike) or n not in known]
