"""The flown scenarios: our 747 variant from a trim point under a scripted pilot (``FLOWN``).

Each scenario is a loading (``loading``: gross weight, hence c.g. and inertia), a trim point
(``model.Trim``), optional atmosphere settings and a pilot: a script channel and the loops it
switches on (``pilots``; they run inside JSBSim); ``fly`` flies it (or takes it from the disk
cache) and samples it to 20 Hz by the rule of ``sampling``. Speeds are calibrated airspeed;
heights are the c.g. height above the (flat) runway.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Mapping

import jsbsim
import numpy as np

from kss747 import checks, scenario_params
from kss747.aircraft import cache, loading, pilots
from kss747.aircraft.loading import Loading
from kss747.aircraft.model import MODEL, Flight, Raw, Trim
from kss747.aircraft.progress import Progress, current
from kss747.aircraft.sampling import SPEED_ZERO, history, si
from kss747.errors import Kss747Error
from kss747.scenario_params import Parameter
from kss747.scenarios import History, Scenario, check_seconds, frame_times

SAMPLING = ("frame 0 = trimmed state; frame k = mean of the 6 model steps (t_k - 50 ms, t_k] of "
            "angles, rates, velocities, forces and accelerations, the rest at t_k; cos/sin, "
            "weight, wind axes and station cues from frame means; discretes at t_k")


def _throttles(x: float) -> dict[str, float]:
    return {f"fcs/throttle-cmd-norm[{i}]": x for i in range(4)}


def _brakes(x: float) -> dict[str, float]:
    return {"fcs/left-brake-cmd-norm": x, "fcs/right-brake-cmd-norm": x}


@dataclass(frozen=True)
class Plan:
    """What ``fly`` needs: loading, trim, pilot (script and loops), settings, seed."""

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


def _turbulence(severity: int = SEVERITY.default, seed: int = SEED.default,
                model: str = TURBULENCE_MODEL.default) -> Plan:
    severity, seed, model = scenario_params.check("turbulence", TURBULENCE_PARAMETERS,
                                                  severity=severity, seed=seed, model=model)
    settings = {"atmosphere/turb-type": TURBULENCE_MODELS[model],
                "atmosphere/turbulence/milspec/severity": severity}
    return Plan(loading.CRUISE, _level(4000.0, 250.0), None,
                ("bank", "coordinate", "altitude", "climb", "pitch"), settings, seed,
                {"severity": severity, "seed": seed, "model": model})


# -- flying and caching ------------------------------------------------------------------------
_PLANS: dict[str, Callable[..., Plan]] = {"takeoff": _takeoff, "roll": _roll, "turn": _turn,
                                          "touchdown": _touchdown, "turbulence": _turbulence}


def _plan(name: str, params: Mapping[str, object]) -> Plan:
    checks.text(name, "flown scenario")
    if name not in _PLANS:
        raise Kss747Error(f"no flown scenario {name!r}: use one of {sorted(_PLANS)}")
    try:
        return _PLANS[name](**params)
    except TypeError as exc:
        raise Kss747Error(f"flown scenario {name!r}: {exc}") from exc


def _frames(seconds: float) -> int:
    """The frames of a flight of ``seconds`` (``scenarios.check_seconds``)."""
    return len(frame_times(check_seconds(seconds)))


def _session(name: str, frames: int, plan: Plan) -> tuple[Flight, dict]:
    """A JSBSim session loaded, trimmed and engaged for ``plan``, and the history's meta."""
    flight = Flight(plan.seed)
    s0 = flight.start(plan.trim, plan.load, plan.settings)
    pilots.engage(flight.fdm, s0, plan.script, plan.loops)
    m = sampling_si(s0)
    mass = flight.mass()
    meta = {"scenario": name, "model": f"JSBSim {MODEL} (jsbsim {jsbsim.__version__})",
            "trim": plan.trim.describe(),
            "trimmed": {k: float(m[k]) for k in ("elevator", "aileron", "rudder", "throttle",
                                                  "pitch_trim", "alpha", "theta", "vcas",
                                                  "h_agl")},
            "loading": {"gross_weight_lb": mass["weight-lbs"], "why": plan.load.why,
                        "cg_in": [mass[f"cg-{a}-in"] for a in "xyz"],
                        "inertia_slug_ft2": {k: mass[f"{k}-slugs_ft2"]
                                             for k in ("ixx", "iyy", "izz", "ixz")}},
            "pilot": {"script": plan.script, "loops": list(plan.loops)},
            "params": dict(plan.params), "seed": plan.seed, "sampling": SAMPLING,
            "speed_zero_m_s": SPEED_ZERO, "bumps": "0 (runway bumps not modelled)",
            "cache_key": cache.cache_key(name, frames, plan.params)}
    return flight, meta


def sampling_si(row: Mapping[str, float]) -> dict[str, float]:
    """One ``recorder.row`` in SI (``sampling.si`` of a one-frame record)."""
    return {k: float(v[0]) for k, v in si({k: np.array([v]) for k, v in row.items()}).items()}


def fly_raw(name: str, seconds: float, **params: object) -> tuple[Raw, dict]:
    """Fly scenario ``name`` for ``seconds`` with every step recorded: its 120 Hz record and
    the history's meta (slow: for the tests and the 120 Hz figures)."""
    frames = _frames(seconds)
    plan = _plan(name, params)
    flight, meta = _session(name, frames, plan)
    return Raw(flight.fly_raw(frames - 1), meta["trimmed"]), meta


def fly_fresh(name: str, seconds: float, progress: Progress | None = None,
              **params: object) -> History:
    """Fly scenario ``name`` for ``seconds`` (no cache): the 20 Hz history."""
    frames = _frames(seconds)
    plan = _plan(name, params)
    flight, meta = _session(name, frames, plan)
    return history(flight.fly(frames - 1, progress), meta)


def fly(name: str, seconds: float, use_cache: bool = True, **params: object) -> History:
    """The 20 Hz history of scenario ``name`` for ``seconds``, from the disk cache if it holds
    this exact flight (name, parameters, duration, jsbsim version, ``cache.CODE_VERSION``)."""
    checks.flag(use_cache, "use_cache")
    frames = _frames(seconds)
    key = cache.cache_key(name, frames, _plan(name, params).params)
    if use_cache:
        hit = cache.load(key, frames)
        if hit is not None:
            return hit
    progress = current(frames)
    h = fly_fresh(name, seconds, progress, **params)
    if use_cache:
        cache.save(key, h)
    return h


def described(doc: str, load: Loading) -> str:
    """A scenario's description with its loading (``kss747 fly --list``)."""
    i = loading.inertia(load.gross_lb)
    return (f"{doc} Loading: {load.gross_lb:,.0f} lb ({load.why}); c.g. x {loading.CG_IN[0]:g} "
            f"in; inertia Ixx {i['ixx']:.3g}, Iyy {i['iyy']:.3g}, Izz {i['izz']:.3g} slug ft^2.")


def _scenario(name: str, description: str, parameters: tuple = (), configure=None,
              **params: object) -> Scenario:
    text = described(description, _plan(name, params).load)
    return Scenario(name, text, lambda seconds: fly(name, seconds, **params), "flown",
                    parameters=parameters, values=tuple(params.items()), configure=configure)


def turbulence(severity: int = SEVERITY.default, seed: int = SEED.default,
               model: str = TURBULENCE_MODEL.default) -> Scenario:
    """Level flight in JSBSim's Milspec (type 3) or Tustin (type 4) turbulence
    (``TURBULENCE_PARAMETERS``)."""
    severity, seed, model = _turbulence(severity, seed, model).params.values()
    return _scenario("turbulence", turbulence_doc(severity, seed, model), TURBULENCE_PARAMETERS,
                     turbulence, severity=severity, seed=seed, model=model)


SECONDS: dict[str, float] = {"takeoff": 60.0, "roll": 20.0, "turn": 60.0, "touchdown": 60.0,
                             "turbulence": 60.0}
"""s: the duration each flown scenario's script is written for (lift-off to about 470 ft, the
roll and its stop, touchdown to standstill, the turn and the turbulence settled)."""

FLOWN: dict[str, Scenario] = {
    "takeoff": _scenario("takeoff", TAKEOFF_DOC),
    "roll": _scenario("roll", ROLL_DOC),
    "touchdown": _scenario("touchdown", TOUCHDOWN_DOC),
    "turn": _scenario("turn", TURN_DOC),
    "turbulence": turbulence(),
}
"""The flown scenarios by name; ``history(seconds)`` flies JSBSim's B747 (or reads the cache)."""
