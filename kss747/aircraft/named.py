"""The flown scenarios by name (``FLOWN``), as ``kss747.scenarios.Scenario`` records: a plan
(``kss747.aircraft.plans``) that JSBSim flies (``kss747.aircraft.flown``, imported with JSBSim
only when a flown scenario's history is asked for)."""
from __future__ import annotations

from typing import Mapping

from kss747.aircraft.plans import (
    ROLL_DOC,
    SEED,
    SEVERITY,
    TAKEOFF_DOC,
    TOUCHDOWN_DOC,
    TURBULENCE_MODEL,
    TURBULENCE_PARAMETERS,
    TURN_DOC,
    described,
    plan_of,
    turbulence_doc,
    turbulence_plan,
)
from kss747.scenarios import History, Scenario


def _flown(name: str, seconds: float, params: Mapping[str, object]) -> History:
    """The history of flown scenario ``name`` (``kss747.aircraft.flown.flown_history``)."""
    from kss747.aircraft import flown  # deferred: JSBSim is loaded only to fly
    return flown.flown_history(name, seconds, **params)


def _scenario(name: str, description: str, parameters: tuple = (), configure=None,
              **params: object) -> Scenario:
    text = described(description, plan_of(name, params).load)
    return Scenario(name, text, lambda seconds: _flown(name, seconds, params), "flown",
                    parameters=parameters, values=tuple(params.items()), configure=configure)


def turbulence(severity: int = SEVERITY.default, seed: int = SEED.default,
               model: str = TURBULENCE_MODEL.default) -> Scenario:
    """Level flight in JSBSim's Milspec (type 3) or Tustin (type 4) turbulence
    (``TURBULENCE_PARAMETERS``)."""
    severity, seed, model = turbulence_plan(severity, seed, model).params.values()
    return _scenario("turbulence", turbulence_doc(severity, seed, model), TURBULENCE_PARAMETERS,
                     turbulence, severity=severity, seed=seed, model=model)


FLOWN: dict[str, Scenario] = {
    "takeoff": _scenario("takeoff", TAKEOFF_DOC),
    "roll": _scenario("roll", ROLL_DOC),
    "touchdown": _scenario("touchdown", TOUCHDOWN_DOC),
    "turn": _scenario("turn", TURN_DOC),
    "turbulence": turbulence(),
}
"""The flown scenarios by name; ``history(seconds)`` flies JSBSim's B747 (or reads the cache)."""
