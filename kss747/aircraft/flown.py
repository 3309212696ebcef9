"""The flown scenarios: JSBSim's 747 from a trim point under a scripted pilot (``FLOWN``).

Each scenario is a trim point (``model.Trim``), optional atmosphere settings and a pilot script
built on ``pilots.Autopilot``; ``fly`` flies it (or takes it from the disk cache) and samples it
to 20 Hz by the rule of ``sampling``. Speeds are calibrated airspeed; heights are the c.g.
height above the (flat) runway.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, Mapping

import jsbsim

from kss747 import checks
from kss747.aircraft import cache
from kss747.aircraft.model import KT, MODEL, Flight, Pilot, Raw, Trim
from kss747.aircraft.pilots import Autopilot, clip
from kss747.aircraft.sampling import SPEED_ZERO, history
from kss747.errors import Kss747Error
from kss747.scenarios import History, Scenario, check_seconds, frame_times

SAMPLING = ("frame 0 = trimmed state; frame k = mean of the 6 model steps (t_k - 50 ms, t_k]; "
            "cos/sin and wind axes from frame means; discretes at t_k")
GEAR_TOUCH_M = 5.6
"""m: the flare's zero height, about the c.g. height at which the main bogeys touch in the flare
attitude (measured: first weight on wheels at 5.47 m, pitch 6.8 deg)."""
_DEG = math.pi / 180


def _throttles(x: float) -> dict[str, float]:
    return {f"fcs/throttle-cmd-norm[{i}]": x for i in range(4)}


def _brakes(x: float) -> dict[str, float]:
    return {"fcs/left-brake-cmd-norm": x, "fcs/right-brake-cmd-norm": x}


@dataclass(frozen=True)
class Plan:
    """What ``fly`` needs: the trim, atmosphere settings, the seed and the pilot factory."""

    trim: Trim
    pilot: Callable[[Mapping[str, float]], Pilot]   # trimmed state -> pilot
    settings: Mapping[str, float] = field(default_factory=dict)
    seed: int = 0
    params: Mapping[str, object] = field(default_factory=dict)   # all of them, for the cache


# -- takeoff -----------------------------------------------------------------------------------
TAKEOFF_DOC = (
    "Takeoff: B747 at rest on the runway, flaps 20, gear down, brakes on, idle, settled 5 s "
    "(untrimmed, JSBSim ground equilibrium). Script: throttles idle->full over 1-4 s, brakes "
    "released at 3 s, rudder/nose-wheel hold runway heading, elevator neutral; at 150 kt "
    "rotate at 2.5 deg/s to 12 deg pitch and hold it; wings level and beta->0 in the air; gear "
    "up above 15 m. Lift-off near 30 s; 148 m (c.g., about 470 ft) at 40 s, still climbing "
    "at about 27 m/s.")


def _takeoff() -> Plan:
    trim = Trim({"ic/h-agl-ft": 12.0, "ic/vc-kts": 0.0, "ic/psi-true-deg": 0.0,
                 "ic/theta-deg": 0.0},
                {"gear/gear-cmd-norm": 1.0, "fcs/flap-cmd-norm": 0.667, **_brakes(1.0),
                 **_throttles(0.0)}, None, settle_s=5.0)

    def factory(s0: Mapping[str, float]) -> Pilot:
        ap, rotate = Autopilot(s0), [None]

        def pilot(t: float, s: Mapping[str, float]) -> dict[str, float]:
            c = {**_throttles(clip((t - 1.0) / 3.0, 0.0, 1.0)), **_brakes(float(t < 3.0))}
            c.update(ap.heading(s, 0.0) if s["wow"] else ap.coordinate(s))
            c.update(ap.bank(s, 0.0))
            if rotate[0] is None and s["vcas"] > 150 * KT:
                rotate[0] = t
            if rotate[0] is None:
                c["fcs/elevator-cmd-norm"] = 0.0
            else:
                c.update(ap.pitch(s, min(12.0, 2.5 * (t - rotate[0])) * _DEG))
            if s["h_agl"] > 15.0:
                c["gear/gear-cmd-norm"] = 0.0
            return c
        return pilot
    return Plan(trim, factory)


# -- roll --------------------------------------------------------------------------------------
ROLL_DOC = (
    "Roll (Fig. 1 flown): trimmed level, 2000 ft, 250 kt, clean, do_trim(1). Script: aileron "
    "step +0.3 at 2 s held for 4 s (steady roll rate 4.6-4.8 deg/s, 90 % of it in 1.25 s), then "
    "neutral; elevator, rudder and throttle stay at trim (JSBSim's yaw damper acts).")


def _level(h_ft: float, v_kt: float) -> Trim:
    return Trim({"ic/h-sl-ft": h_ft, "ic/vc-kts": v_kt, "ic/gamma-deg": 0.0,
                 "ic/psi-true-deg": 0.0}, {"gear/gear-cmd-norm": 0.0, "fcs/flap-cmd-norm": 0.0}, 1)


def _roll() -> Plan:
    def factory(s0: Mapping[str, float]) -> Pilot:
        return lambda t, s: {"fcs/aileron-cmd-norm": 0.3 if 2.0 <= t < 6.0 else 0.0}
    return Plan(_level(2000.0, 250.0), factory)


# -- turn --------------------------------------------------------------------------------------
TURN_DOC = (
    "Turn: trimmed level, 2000 ft, 250 kt, clean, do_trim(1). Script: bank command ramps 0->30 "
    "deg at 3 deg/s from 2 s and is held (aileron PI on bank with roll-rate damping), rudder "
    "drives sideslip to 0, elevator holds the trim altitude, throttle the trim airspeed.")


def _turn() -> Plan:
    def factory(s0: Mapping[str, float]) -> Pilot:
        ap = Autopilot(s0)

        def pilot(t: float, s: Mapping[str, float]) -> dict[str, float]:
            phi_c = clip(3.0 * (t - 2.0), 0.0, 30.0) * _DEG
            return {**ap.bank(s, phi_c), **ap.coordinate(s), **ap.altitude(s, s0["h_agl"]),
                    **ap.speed(s, s0["vcas"])}
        return pilot
    return Plan(_level(2000.0, 250.0), factory)


# -- touchdown ---------------------------------------------------------------------------------
TOUCHDOWN_DOC = (
    "Touchdown: trimmed approach, 300 ft, 145 kt, flight path -3 deg, flaps 15, gear down, "
    "do_trim(1) (flaps 30 trims nose-down in this model). Script: hold the trim sink rate and "
    "speed; below 25 m above gear contact flare (pitch to reach a sink rate of 0.16 /s x height, "
    "at least 0.3 m/s); at weight on wheels: idle, spoilers, pitch command from the touchdown "
    "attitude down at 1 deg/s, brakes 0.6 from 2-4 s after touchdown, rudder holds heading. "
    "Touchdown near 26 s at about 0.7 m/s, at rest near 52 s.")


def _touchdown() -> Plan:
    trim = Trim({"ic/h-agl-ft": 300.0, "ic/vc-kts": 145.0, "ic/gamma-deg": -3.0,
                 "ic/psi-true-deg": 0.0}, {"gear/gear-cmd-norm": 1.0, "fcs/flap-cmd-norm": 0.5}, 1)

    def factory(s0: Mapping[str, float]) -> Pilot:
        ap, touch = Autopilot(s0), [None, 0.0]        # time and pitch at touchdown

        def pilot(t: float, s: Mapping[str, float]) -> dict[str, float]:
            h = s["h_agl"] - GEAR_TOUCH_M
            if touch[0] is None and s["wow"]:
                touch[0], touch[1] = t, s["theta"]
            if touch[0] is None:
                c = {**ap.bank(s, 0.0), **ap.coordinate(s)}
                if h > 25.0:
                    c.update({**ap.climb(s, s0["hdot"]), **ap.speed(s, s0["vcas"])})
                else:
                    hdot_c = -max(0.3, 0.16 * h)
                    c.update(ap.pitch(s, s0["theta"] + clip(0.08 * (hdot_c - s["hdot"]),
                                                            0.0, 8.0 * _DEG)))
                return c
            dt = t - touch[0]
            c = {**_throttles(0.0), **_brakes(0.6 * clip((dt - 2.0) / 2.0, 0.0, 1.0)),
                 "fcs/speedbrake-cmd-norm": 1.0, **ap.heading(s, 0.0), **ap.bank(s, 0.0)}
            if dt < 6.0:
                c.update(ap.pitch(s, max(-2.0 * _DEG, touch[1] - dt * _DEG)))
            else:
                c["fcs/elevator-cmd-norm"] = 0.0
            return c
        return pilot
    return Plan(trim, factory)


# -- turbulence --------------------------------------------------------------------------------
TURBULENCE_MODELS = {"milspec": 3, "tustin": 4}
"""JSBSim ``atmosphere/turb-type`` of each model (type 1 gives no turbulence in 1.3)."""


def turbulence_doc(severity: int, seed: int, model: str) -> str:
    return (f"Turbulence: {model} (turb-type {TURBULENCE_MODELS[model]}), severity {severity} "
            f"(MIL-F-8785C Fig. 7 exceedance curve 1-7: 3 light, 4 moderate, 6 severe), "
            f"random seed {seed}; trimmed "
            "level 4000 ft, 250 kt, clean, do_trim(1). Script: wings level, sideslip to 0, "
            "altitude and airspeed held at trim by the loops of the turn.")


MAX_SEED = 2**31 - 1
"""The largest random seed of a turbulent flight (JSBSim's seed is a 32-bit int)."""


def _turbulence(severity: int = 4, seed: int = 1, model: str = "milspec") -> Plan:
    checks.text(model, "turbulence model")
    if model not in TURBULENCE_MODELS:
        raise Kss747Error(f"turbulence model {model!r}: use one of {sorted(TURBULENCE_MODELS)}")
    severity = checks.integer(severity, "turbulence severity", 1, 7)
    seed = checks.integer(seed, "turbulence seed", 0, MAX_SEED)

    def factory(s0: Mapping[str, float]) -> Pilot:
        ap = Autopilot(s0)
        return lambda t, s: {**ap.bank(s, 0.0), **ap.coordinate(s),
                             **ap.altitude(s, s0["h_agl"]), **ap.speed(s, s0["vcas"])}
    settings = {"atmosphere/turb-type": TURBULENCE_MODELS[model],
                "atmosphere/turbulence/milspec/severity": severity}
    return Plan(_level(4000.0, 250.0), factory, settings, seed,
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


def fly_raw(name: str, seconds: float, **params: object) -> tuple[Raw, dict]:
    """Fly scenario ``name`` for ``seconds``: its 120 Hz record and the history's meta."""
    frames = _frames(seconds)
    plan = _plan(name, params)
    flight = Flight(plan.seed)
    s0 = flight.start(plan.trim, plan.settings)
    raw = flight.fly(frames - 1, plan.pilot(s0))
    meta = {"scenario": name, "model": f"JSBSim {MODEL} (jsbsim {jsbsim.__version__})",
            "trim": plan.trim.describe(), "trimmed": raw.trim, "params": dict(plan.params),
            "seed": plan.seed, "sampling": SAMPLING, "speed_zero_m_s": SPEED_ZERO,
            "bumps": "0 (runway bumps not modelled)",
            "cache_key": cache.cache_key(name, frames, plan.params)}
    return raw, meta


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
    h = history(*fly_raw(name, seconds, **params))
    if use_cache:
        cache.save(key, h)
    return h


def _scenario(name: str, description: str, **params: object) -> Scenario:
    return Scenario(name, description, lambda seconds: fly(name, seconds, **params), "flown")


def turbulence(severity: int = 4, seed: int = 1, model: str = "milspec") -> Scenario:
    """Level flight in JSBSim's Milspec (type 3) or Tustin (type 4) turbulence."""
    _turbulence(severity, seed, model)                       # refuse bad parameters now
    return _scenario("turbulence", turbulence_doc(severity, seed, model),
                     severity=severity, seed=seed, model=model)


SECONDS: dict[str, float] = {"takeoff": 40.0, "roll": 20.0, "turn": 60.0, "touchdown": 60.0,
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
