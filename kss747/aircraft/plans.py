"""The flown scenarios as plans, without JSBSim: each one a loading (``loading``: gross weight,
hence c.g. and inertia), a trim point (``Trim``), optional atmosphere settings and a pilot: a
script channel and the loops it switches on (``pilots``; they run inside JSBSim).
``kss747.aircraft.named`` makes them scenarios (``FLOWN``); ``kss747.aircraft.flown`` flies
one. Speeds are calibrated airspeed; heights are the c.g. height
above the (flat) runway.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Mapping

from kss747 import checks, scenario_params
from kss747.aircraft import loading
from kss747.aircraft.loading import Loading
from kss747.errors import Kss747Error
from kss747.scenario_params import Parameter


@dataclass(frozen=True)
class Trim:
    """An initial condition: ``ic/...`` properties, controls set before trimming, trim mode.

    ``mode`` is JSBSim's trim type (1 = full longitudinal, 2 = ground, 5 = turn) or None for no
    trim (the state of the ICs as given).
    """

    ic: Mapping[str, float]
    controls: Mapping[str, float]
    mode: int | None
    settle_s: float = 0.0                   # s flown with the trim controls before t = 0

    def describe(self) -> str:
        ic = ", ".join(f"{k.removeprefix('ic/')}={v:g}" for k, v in self.ic.items())
        ctl = ", ".join(f"{k.removeprefix('fcs/')}={v:g}" for k, v in self.controls.items())
        how = "untrimmed" if self.mode is None else f"do_trim({self.mode})"
        return f"{ic}; {ctl}; {how}"



def _throttles(x: float) -> dict[str, float]:
    return {f"fcs/throttle-cmd-norm[{i}]": x for i in range(4)}


def _brakes(x: float) -> dict[str, float]:
    return {"fcs/left-brake-cmd-norm": x, "fcs/right-brake-cmd-norm": x}


@dataclass(frozen=True)
class Plan:
    """What ``flown.flown_history`` needs: loading, trim, pilot (script and loops), settings,
    seed."""

    load: Loading
    trim: Trim
    script: str | None = None
    loops: tuple[str, ...] = ()
    settings: Mapping[str, float] = field(default_factory=dict)
    seed: int = 0
    params: Mapping[str, object] = field(default_factory=dict)   # all of them, for the cache


# -- takeoff -----------------------------------------------------------------------------------
TAKEOFF_DOC = (
    "Takeoff: at rest on the runway, flaps 20, gear down, brakes on, idle, settled 5 s "
    "(untrimmed, JSBSim ground equilibrium). Script: throttles idle->full over 1-4 s, brakes "
    "released at 3 s, rudder/nose-wheel hold runway heading, elevator neutral; at 150 kt "
    "rotate at 2.5 deg/s towards 12 deg pitch; wings level and beta->0 in the air; gear "
    "up above 15 m. Ground roll at 0.26-0.29 g, lift-off near 43 s at about 176 kt; 218 m "
    "(c.g.) at 60 s, climbing at 18 m/s.")


def _takeoff() -> Plan:
    trim = Trim({"ic/h-agl-ft": 12.0, "ic/vc-kts": 0.0, "ic/psi-true-deg": 0.0,
                 "ic/theta-deg": 0.0},
                {"gear/gear-cmd-norm": 1.0, "fcs/flap-cmd-norm": 0.667, **_brakes(1.0),
                 **_throttles(0.0)}, None, settle_s=5.0)
    return Plan(loading.TAKEOFF, trim, "takeoff", ("bank",))


# -- roll --------------------------------------------------------------------------------------
ROLL_DOC = (
    "Roll (Fig. 1 flown): trimmed level, 2000 ft, 250 kt, clean, do_trim(1). Script: aileron "
    "step +0.3 at 2 s held for 4 s (steady roll rate 4.5-4.7 deg/s, 90 % of it in 1.2 s), then "
    "neutral; elevator, rudder and throttle stay at trim (JSBSim's yaw damper acts).")


def _level(h_ft: float, v_kt: float) -> Trim:
    return Trim({"ic/h-sl-ft": h_ft, "ic/vc-kts": v_kt, "ic/gamma-deg": 0.0,
                 "ic/psi-true-deg": 0.0}, {"gear/gear-cmd-norm": 0.0, "fcs/flap-cmd-norm": 0.0}, 1)


def _roll() -> Plan:
    return Plan(loading.CRUISE, _level(2000.0, 250.0), "roll")


# -- turn --------------------------------------------------------------------------------------
TURN_DOC = (
    "Turn: trimmed level, 2000 ft, 250 kt, clean, do_trim(1). Script: bank command ramps 0->30 "
    "deg at 3 deg/s from 2 s and is held (aileron PI on bank with roll-rate damping), rudder "
    "drives sideslip to 0, elevator holds the trim altitude, the autothrottle the trim "
    "airspeed.")


def _turn() -> Plan:
    return Plan(loading.CRUISE, _level(2000.0, 250.0), None,
                ("turn", "bank", "coordinate", "altitude", "climb", "pitch", "speed"))


# -- touchdown ---------------------------------------------------------------------------------
TOUCHDOWN_DOC = (
    "Touchdown: trimmed approach, 300 ft, 145 kt, flight path -3 deg, flaps 15, gear down, "
    "do_trim(1) (flaps 30 trims nose-down in this model). Script: hold the trim sink rate and "
    "speed; below 25 m above gear contact flare (pitch to reach a sink rate of 0.16 /s x height, "
    "at least 0.3 m/s); at weight on wheels: idle, spoilers, pitch command from the touchdown "
    "attitude down at 1 deg/s, brakes 0.6 from 2-4 s after touchdown, rudder holds heading. "
    "Touchdown near 26 s at about 0.8 m/s, at rest near 51 s.")


def _touchdown() -> Plan:
    trim = Trim({"ic/h-agl-ft": 300.0, "ic/vc-kts": 145.0, "ic/gamma-deg": -3.0,
                 "ic/psi-true-deg": 0.0}, {"gear/gear-cmd-norm": 1.0, "fcs/flap-cmd-norm": 0.5}, 1)
    return Plan(loading.LANDING, trim, "touchdown", ("bank",))


# -- turbulence --------------------------------------------------------------------------------
TURBULENCE_MODELS = {"milspec": 3, "tustin": 4}
"""JSBSim ``atmosphere/turb-type`` of each model (type 1 gives no turbulence in 1.3)."""


def turbulence_doc(severity: int, seed: int, model: str) -> str:
    return (f"Turbulence: {model} (turb-type {TURBULENCE_MODELS[model]}), severity {severity} "
            f"(MIL-F-8785C Fig. 7 exceedance curve 1-7: 3 light, 4 moderate, 6 severe), "
            f"random seed {seed}; trimmed "
            "level 4000 ft, 250 kt, clean, do_trim(1). Script: thrust set (throttles at trim), "
            "wings level, sideslip to 0, altitude held by the pitch loops of the turn.")


MAX_SEED = 2**31 - 1
"""The largest random seed of a turbulent flight (JSBSim's seed is a 32-bit int)."""
SEVERITY = Parameter("severity", 4, "the MIL-F-8785C Fig. 7 exceedance curve of the gust "
                     "intensity: 3 light, 4 moderate, 6 severe", 1, 7)
SEED = Parameter("seed", 1, "JSBSim's random seed (another seed: another gust history of the "
                 "same statistics)", 0, MAX_SEED)
TURBULENCE_MODEL = Parameter("model", "milspec", "JSBSim's Dryden-spectrum turbulence "
                             "(MIL-F-8785C scale lengths and intensities): milspec (turb-type "
                             "3) or tustin (turb-type 4)", choices=tuple(TURBULENCE_MODELS))
TURBULENCE_PARAMETERS = (SEVERITY, SEED, TURBULENCE_MODEL)
"""What ``turbulence`` takes (``kss747 fly --param``, ``fly --list``, the sweep's
``[turbulence]``)."""


def turbulence_plan(severity: int = SEVERITY.default, seed: int = SEED.default,
                model: str = TURBULENCE_MODEL.default) -> Plan:
    severity, seed, model = scenario_params.checked_values("turbulence", TURBULENCE_PARAMETERS,
                                                  severity=severity, seed=seed, model=model)
    settings = {"atmosphere/turb-type": TURBULENCE_MODELS[model],
                "atmosphere/turbulence/milspec/severity": severity}
    return Plan(loading.CRUISE, _level(4000.0, 250.0), None,
                ("bank", "coordinate", "altitude", "climb", "pitch"), settings, seed,
                {"severity": severity, "seed": seed, "model": model})


# -- by name ------------------------------------------------------------------------------------
_PLANS: dict[str, Callable[..., Plan]] = {"takeoff": _takeoff, "roll": _roll, "turn": _turn,
                                          "touchdown": _touchdown, "turbulence": turbulence_plan}


def plan_of(name: str, params: Mapping[str, object]) -> Plan:
    """The plan of flown scenario ``name`` with ``params`` (a ``Kss747Error`` for an unknown
    name or parameter)."""
    checks.text(name, "flown scenario")
    if name not in _PLANS:
        raise Kss747Error(f"no flown scenario {name!r}: use one of {sorted(_PLANS)}")
    try:
        return _PLANS[name](**params)
    except TypeError as exc:
        raise Kss747Error(f"flown scenario {name!r}: {exc}") from exc


def described(doc: str, load: Loading) -> str:
    """A scenario's description with its loading (``kss747 fly --list``)."""
    i = loading.inertia(load.gross_lb)
    return (f"{doc} Loading: {load.gross_lb:,.0f} lb ({load.why}); c.g. x {loading.CG_IN[0]:g} "
            f"in; inertia Ixx {i['ixx']:.3g}, Iyy {i['iyy']:.3g}, Izz {i['izz']:.3g} slug ft^2.")


SECONDS: dict[str, float] = {"takeoff": 60.0, "roll": 20.0, "turn": 60.0, "touchdown": 60.0,
                             "turbulence": 60.0}
"""s: the duration each flown scenario's script is written for (lift-off to about 470 ft, the
roll and its stop, touchdown to standstill, the turn and the turbulence settled)."""
