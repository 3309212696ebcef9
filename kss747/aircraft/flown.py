"""Flying a flown scenario: our 747 variant from the trim point of its plan
(``kss747.aircraft.plans``) under its scripted pilot in JSBSim; ``flown_history`` flies it (or
takes it from the disk cache) and samples it to 20 Hz by the rule of ``sampling``.
"""
from __future__ import annotations

from typing import Mapping

import jsbsim
import numpy as np

from kss747 import checks
from kss747.aircraft import cache, pilots
from kss747.aircraft.model import MODEL, Raw, Session
from kss747.aircraft.plans import Plan, plan_of
from kss747.aircraft.progress import Progress, current
from kss747.aircraft.sampling import SPEED_ZERO, history, si
from kss747.scenarios import History, check_seconds, frame_times

SAMPLING = ("frame 0 = trimmed state; frame k = mean of the 6 model steps (t_k - 50 ms, t_k] of "
            "angles, rates, velocities, forces and accelerations, the rest at t_k; cos/sin, "
            "weight, wind axes and station cues from frame means; discretes at t_k")


def _frames(seconds: float) -> int:
    """The frames of a flight of ``seconds`` (``scenarios.check_seconds``)."""
    return len(frame_times(check_seconds(seconds)))


def _session(name: str, frames: int, plan: Plan) -> tuple[Session, dict]:
    """A JSBSim session loaded, trimmed and engaged for ``plan``, and the history's meta."""
    flight = Session(plan.seed)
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
    plan = plan_of(name, params)
    flight, meta = _session(name, frames, plan)
    return Raw(flight.fly_raw(frames - 1), meta["trimmed"]), meta


def fly_fresh(name: str, seconds: float, progress: Progress | None = None,
              **params: object) -> History:
    """Fly scenario ``name`` for ``seconds`` (no cache): the 20 Hz history."""
    frames = _frames(seconds)
    plan = plan_of(name, params)
    flight, meta = _session(name, frames, plan)
    return history(flight.fly(frames - 1, progress), meta)


def flown_history(name: str, seconds: float, use_cache: bool = True, **params: object) -> History:
    """The 20 Hz history of scenario ``name`` for ``seconds``, from the disk cache if it holds
    this exact flight (name, parameters, duration, jsbsim version, ``cache.CODE_VERSION``)."""
    checks.flag(use_cache, "use_cache")
    frames = _frames(seconds)
    key = cache.cache_key(name, frames, plan_of(name, params).params)
    if use_cache:
        hit = cache.load(key, frames)
        if hit is not None:
            return hit
    progress = current(frames)
    h = fly_fresh(name, seconds, progress, **params)
    if use_cache:
        cache.save(key, h)
    return h


