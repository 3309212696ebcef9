"""The motion cues a pilot gets: the aircraft's at the pilot station, the simulator cab's.

Every cue measure (``kss747.omct``, ``kss747.perception``, the cue errors ``cue_errors`` of the
sweep and of ``compare``) reads the two sides through this module. The simulator side of a
flight (``flight_cab``, the one rule) is the cab's achieved motion (``achieved_cues``: the output
program and base model, ``Flight.achieved``: docs/motion-base.md#achieved); the commanded cab motion
(``cab``) is kept beside it (the ``cmd_`` cue errors, the OMCT's "emulated") and is what the
reference models have (the as-written and as-programmed models have no base).

``Cues`` holds, per 50 ms frame, the specific force (m/s^2, body or cab axes, x forward, y
right, z down; (0, 0, -g) at rest), the body angular rates p, q, r (rad/s) and the Euler
angles psi, theta, phi (rad), and says how its rates and its specific force were formed from
sampled values (``rate_kernel``, ``force_kernel``: the frequency response relative to the
value at the frame end), which a frequency-domain measure divides out.

The achieved side: the specific force R^T (a - g) and the body rates R^T omega of the pose the
base reaches (``kss747.achieved``; a is the centroid's mean acceleration over the frame, a
backward difference of the velocity: ``backward_difference``; the rates are exact at the frame
ends). The commanded side (``cab``): the specific force is
``harness.cab_specific_force`` (the
program's inertial accelerations MXMDD, MYMDD, MZMDD minus gravity, rotated into cab axes by
the simulator attitude MYAWSM, MPITCHSM, MROLLSM: ``Flight.cab_specific_force``); the rates are
the body rates of that attitude (``kinematics.body_rates``, the one statement of p, q, r), with
the Euler rates by central differences over the frames (one-sided at the ends). The aircraft
side (``aircraft``): its specific force at the program's pilot station (``History.aircraft``
fx_station..: the motion centroid, ``kinematics.CENTROID_X`` ahead of the c.g.) and body
rates.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Mapping

import numpy as np

from kss747.errors import Kss747Error
from kss747.flight import cab_specific_force
from kss747.frame import FRAME_S
from kss747.kinematics import body_rates

SOURCE_COMMANDED = "commanded"
"""``Cues.source`` of the simulator side built from the program's own words."""
SOURCE_ACHIEVED = "achieved"
"""``Cues.source`` of the simulator side the base achieves (``Flight.achieved``)."""


class CueError(Kss747Error):
    """Cues that cannot be formed: a history without the aircraft's cues, a missing word."""


def _exact(omega: np.ndarray) -> np.ndarray:
    return np.ones_like(np.asarray(omega, float))


def backward_difference(omega: np.ndarray) -> np.ndarray:
    """The frequency response of a backward difference over frames, (x[n] - x[n-1]) / T (the
    mean of the derivative over the frame), relative to the true derivative at frame n:
    (1 - exp(-jwT)) / (jwT) = exp(-jwT/2) sinc(wT/2) (0.97 and -22.7 deg at 15.85 rad/s)."""
    wt = np.asarray(omega, float) * FRAME_S
    return np.exp(-0.5j * wt) * np.sinc(wt / (2 * np.pi))


def central_difference(omega: np.ndarray) -> np.ndarray:
    """The frequency response of a central difference over frames, (x[n+1] - x[n-1]) / 2T,
    relative to the true derivative: sin(wT) / (wT) (0.90 at 15.85 rad/s)."""
    wt = np.asarray(omega, float) * FRAME_S
    return np.sinc(wt / np.pi)


@dataclass(frozen=True, eq=False)
class Cues:
    """One side's cues, one row per frame (see the module docstring)."""

    specific_force: np.ndarray          # (F, 3) m/s^2
    rates: np.ndarray                   # (F, 3) rad/s: p, q, r
    attitude: np.ndarray                # (F, 3) rad: psi, theta, phi
    source: str                         # "aircraft", "commanded" or "achieved"
    rate_kernel: Callable[[np.ndarray], np.ndarray] = _exact
    force_kernel: Callable[[np.ndarray], np.ndarray] = _exact

    @property
    def frames(self) -> int:
        return len(self.rates)


def _sampled_body_rates(psi: np.ndarray, theta: np.ndarray, phi: np.ndarray) -> np.ndarray:
    """(F, 3) rad/s: ``kinematics.body_rates`` of a yaw-pitch-roll attitude history (rad)
    sampled every frame, the Euler rates by ``np.gradient`` (central differences, one-sided at
    the ends; zero for a single frame)."""
    if len(psi) < 2:
        return np.zeros((len(psi), 3))
    euler = np.stack([phi, theta, psi])
    return body_rates(euler, np.gradient(euler, FRAME_S, axis=1)).T


CAB_WORDS = ("MXMDD", "MYMDD", "MZMDD", "MYAWSM", "MPITCHSM", "MROLLSM")
"""The words (SI) the commanded cab motion is formed from."""


def cab(si: Mapping[str, np.ndarray]) -> Cues:
    """The simulator cab's cues from recorded SI words (``Flight.si``, or a reference model's
    outputs by the same symbols): the commanded motion (module docstring)."""
    missing = [w for w in CAB_WORDS if w not in si]
    if missing:
        raise CueError(f"the cab's cues need {', '.join(missing)}")
    angles = [np.asarray(si[w], float) for w in ("MYAWSM", "MPITCHSM", "MROLLSM")]
    return Cues(cab_specific_force(si), _sampled_body_rates(*angles), np.stack(angles, axis=1),
                SOURCE_COMMANDED, central_difference)


def achieved_cues(flight) -> Cues:
    """The cab's cues of the motion the base achieves (``Flight.achieved``): its specific force
    (the frame's mean: ``backward_difference``) and body rates (exact at the frame ends), its
    attitude."""
    a = flight.achieved
    return Cues(a.specific_force, a.rates, a.poses[:, 3:6], SOURCE_ACHIEVED,
                force_kernel=backward_difference)


def flight_cab(flight) -> Cues:
    """The cab's cues of a ``harness.Flight``: the one place that chooses the simulator side,
    the achieved motion (docs/motion-base.md#achieved; ``cab(flight.si)`` is the commanded one)."""
    return achieved_cues(flight)


AIRCRAFT_CUE_KEYS = ("fx_station", "fy_station", "fz_station", "p", "q", "r",
                     "psi", "theta", "phi")
"""The ``History.aircraft`` columns the aircraft's cues are formed from."""


def aircraft(history) -> Cues:
    """The aircraft's cues of a ``scenarios.History``: specific force at the program's pilot
    station (fx_station..), body rates, Euler angles. ``CueError`` for a history without them
    (a scenario file without the aircraft columns)."""
    a = history.aircraft
    missing = [k for k in AIRCRAFT_CUE_KEYS if k not in a]
    if missing:
        raise CueError(f"{history.meta.get('scenario', 'the history')}: no aircraft cues "
                       f"({', '.join(missing)} missing)")
    return Cues(_columns(a, "fx_station", "fy_station", "fz_station"),
                _columns(a, "p", "q", "r"),
                _columns(a, "psi", "theta", "phi"), "aircraft")


CUES = (("fx", "fx_station", "m_s2"), ("fy", "fy_station", "m_s2"),
        ("fz", "fz_station", "m_s2"),
        ("p", "p", "rad_s"), ("q", "q", "rad_s"), ("r", "r", "rad_s"))
"""(column stem, aircraft history key, unit) of each cue ``cue_errors`` compares, in the order
of the cab's specific force x, y, z and rates p, q, r (the sweep's and ``compare``'s columns
``<stem>_rms_<unit>``, ``<stem>_peak_<unit>``)."""


def cue_errors(flight) -> dict[str, float | None]:
    """RMS and peak |simulator - aircraft| of each cue of ``CUES`` over a flight: of the cab's
    achieved motion (``flight_cab``) and, prefixed ``cmd_``, of the commanded one (``cab``),
    against the aircraft's channel; None for a cue whose channel the flight's history does not
    hold (a scenario file need not: docs/scenarios.md#files)."""
    aircraft = flight.history.aircraft
    out: dict[str, float | None] = {}
    for prefix, c in (("", flight_cab(flight)), ("cmd_", cab(flight.si))):
        sim = np.concatenate([c.specific_force, c.rates], axis=1)
        for i, (stem, key, unit) in enumerate(CUES):
            rms, peak = f"{prefix}{stem}_rms_{unit}", f"{prefix}{stem}_peak_{unit}"
            if key not in aircraft:
                out[rms] = out[peak] = None
                continue
            d = sim[:, i] - np.asarray(aircraft[key], float)
            out[rms] = float(np.sqrt(np.mean(d * d)))
            out[peak] = float(np.max(np.abs(d)))
    return out


def _columns(table: Mapping[str, np.ndarray], *keys: str) -> np.ndarray:
    return np.stack([np.asarray(table[k], float) for k in keys], axis=1)
