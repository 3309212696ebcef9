"""The scenario interface: input histories in SI at 20 Hz, as the 1975 programs read them.

A ``Scenario`` is a name, a description and a function of the duration (s) that returns a
``History``: the program's input variables in SI (keys are the program's own symbols, units as
in ``kss747.variables``), the discrete inputs (bool per frame), and the aircraft's own histories
for the figures and the cue comparison; ``check_history`` checks one whole. Kinematic scenarios
(exact tests) live in ``kss747.kinematic_scenarios`` (a body motion's inputs:
``kss747.kinematics``); flown ones (JSBSim's Boeing 747) in ``kss747.aircraft``, a user's
files in ``kss747.scenario_files``; ``kss747.catalog`` names them all.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, Mapping

import numpy as np

from kss747 import checks, notebook
from kss747.errors import Kss747ArgumentError, Kss747Error
from kss747.frame import FRAME_S

INPUT_SYMBOLS = (
    "MFXWB", "MFYWB", "MFZWB",            # F/W: wind axes in the air, body axes on ground; g
    "UWD", "VWD", "WWD",                  # c.g. accelerations, wind axes; m/s^2
    "UBD", "VBDM", "WBD",                 # c.g. accelerations, body axes; m/s^2
    #                                       (u'-rv, v'+ru-pw, w'-qu+pv, Appendix A)
    "VCSAB", "VSNAB", "VCSB", "VSNB",     # cos/sin alpha_b, cos/sin beta; 1
    "VCSPB", "VSNPB", "VSNRB",            # cos/sin theta, sin phi; 1
    "VPR", "VHR", "VRR",                  # q, r, p; rad/s
    "VPRD", "VHRD", "VRRD",               # q', r', p'; rad/s^2
    "BUMPS",                              # runway-bumps heave increment; m (scale of MZC)
)
"""The analogue inputs of a scenario, by symbol (``History.si`` keys). MAINMN1 reads all but
UWD..WBD from memory; it computes UWD..WBD itself from the F/W words (LOOP1 and the wind-to-body
transformation, Part 1 lines 41-136), so the harness writes only ``kss747.variables.INPUTS`` and a
History carries UWD..WBD as the values the program should reproduce."""

DISCRETES = ("on_ground", "ground_speed_zero", "freeze", "return_to_ground")
"""The discrete inputs (``History.discretes`` keys, bool per frame): on-ground flag (VBOG < 0),
ground speed zero (VVXBP = 0), flight/total freeze (ACTFLG04 & 0880), return to ground
(DISOP075 bit 12 = 0)."""

AIRCRAFT_KEYS = (
    "phi", "theta", "psi",                # Euler angles, rad
    "p", "q", "r",                        # body rates, rad/s
    "pdot", "qdot", "rdot",               # body angular accelerations, rad/s^2
    "fx_pilot", "fy_pilot", "fz_pilot",   # specific force at the pilot's eye, body axes, m/s^2
    "fx_station", "fy_station", "fz_station",   # ... at the program's station (CENTROID_X)
)
"""The aircraft's own histories every scenario provides (``History.aircraft``), SI units.
fx_station..: the rigid-body specific force ``CENTROID_X`` ahead of the c.g. on the body x axis,
the point the program simulates (``kss747.aircraft.station``); everything that compares the
aircraft with the simulator uses it. fx_pilot..: at the pilot's eye, JSBSim's eyepoint in a
flown scenario; the station itself in a kinematic one."""


@notebook.summarised(notebook.history_summary)
@dataclass(frozen=True)
class History:
    """One scenario's inputs, one row per 50 ms frame (``t[k] = k * FRAME_S``)."""

    t: np.ndarray                                   # s
    si: Mapping[str, np.ndarray]                    # INPUT_SYMBOLS -> float64 per frame, SI
    discretes: Mapping[str, np.ndarray]             # DISCRETES -> bool per frame
    aircraft: Mapping[str, np.ndarray] = field(default_factory=dict)  # AIRCRAFT_KEYS (+ more)
    meta: Mapping[str, object] = field(default_factory=dict)          # model, trim, seed, ...
    rows: tuple[int, ...] = ()                      # a CSV file's line of each frame's row

    @property
    def frames(self) -> int:
        return len(self.t)

    def source(self, frame: int) -> str | None:
        """Where ``frame`` was read from: ``file:line`` (a CSV row), the file (NPZ), or None
        (a history not read from a file)."""
        path = self.meta.get("file")
        if path is None:
            return None
        return f"{path}:{self.rows[frame]}" if self.rows else str(path)


@dataclass(frozen=True)
class Scenario:
    """A named input history generator: ``history(seconds)`` -> ``History`` at 20 Hz. One
    with ``parameters`` (``kss747.scenario_params.Parameter``) holds their ``values`` (name,
    value pairs) and is made with others by ``configure(**values)``."""

    name: str
    description: str
    history: Callable[[float], History]
    kind: str = "kinematic"                         # "kinematic" | "flown" | "file"
    seconds: float | None = None                    # a file's whole length (its default run)
    parameters: tuple = ()
    values: tuple[tuple[str, object], ...] = ()
    configure: Callable[..., Scenario] | None = None


def frame_times(seconds: float) -> np.ndarray:
    """``t`` of a run of ``seconds``: ``round(seconds / FRAME_S)`` frames from 0 s."""
    return np.arange(int(round(seconds / FRAME_S))) * FRAME_S


TIME_TOLERANCE_S = 1e-6
"""s: how far a history's (or a scenario file's) ``t`` may lie from the frame times."""


def _vector(values, what: str, discrete: bool) -> np.ndarray:
    """``values`` as bool[n] (``checks.flags``) or float64[n] (``checks.reals``); an array
    that is one already is taken as it is (a flight-hour's history is not copied)."""
    kind = bool if discrete else np.float64
    if isinstance(values, np.ndarray) and values.dtype == kind and values.ndim == 1:
        return values
    return checks.flags(values, what) if discrete else checks.reals(values, what, 1)


def _per_frame(table, what: str, names, frames: int, discrete: bool, exact: bool) -> dict:
    """``table`` (a mapping of str) with every one of ``names`` (and, if ``exact``, nothing
    else), each one value per frame: bools (``checks.flags``) or numbers (float64)."""
    table = checks.mapping(table, what, "of name -> one value per frame")
    missing = [name for name in names if name not in table]
    if missing:
        raise Kss747ArgumentError(f"{what} has no {missing[0]}")
    out = {}
    for name, values in table.items():
        checks.text(name, f"{what}: a key")
        if exact and name not in names:
            raise Kss747ArgumentError(f"{what} has an unknown key {name!r} (keys: "
                                      f"{', '.join(names)})")
        out[name] = _vector(values, f"{what}[{name!r}]", discrete)
        if len(out[name]) != frames:
            raise Kss747ArgumentError(f"{what}[{name!r}] holds {len(out[name])} values, not "
                                      f"{frames} (one per frame of t)")
    return {name: out[name] for name in (names if exact else out)}


def check_history(history, frames: int | None = None, what: str = "the history") -> History:
    """``history`` checked whole before anything reads it (``kss747.checks``: a
    ``Kss747ArgumentTypeError`` for a wrong type, a ``Kss747ArgumentError`` for a wrong value,
    naming the part): a ``History`` with ``t`` the times of its frames (``t[k] = k * FRAME_S``
    to ``TIME_TOLERANCE_S``, at least one frame; ``frames`` of them if given); ``si`` every
    ``INPUT_SYMBOLS`` and ``discretes`` every ``DISCRETES``, nothing else; ``aircraft`` any
    names; each one number (a discrete: a bool or 0/1) per frame; ``meta`` a dict with str
    keys; ``rows`` empty or one line number per frame. Returns it with float64 and bool
    arrays, ``si`` and ``discretes`` in the order of their symbols."""
    checks.instance(history, History, what)
    t = _vector(history.t, f"{what}: t", False)
    if frames is not None and len(t) != frames:
        raise Kss747ArgumentError(f"{what} has {len(t)} frame{'s' * (len(t) != 1)}, "
                                  f"{frames} asked for")
    off = ~(np.abs(t - np.arange(len(t)) * FRAME_S) <= TIME_TOLERANCE_S)     # (NaN is off)
    if not len(t) or off.any():
        k = int(np.argmax(off)) if len(t) else 0
        raise Kss747ArgumentError(f"{what}: t must be the frame times 0, {FRAME_S}, "
                                  f"{2 * FRAME_S} ... s: " + (f"t[{k}] is {float(t[k])!r}"
                                                               if len(t) else "it is empty"))
    n = len(t)
    meta = checks.mapping(history.meta, f"{what}: meta", "of str -> value")
    for key in meta:
        checks.text(key, f"{what}: a key of meta")
    rows = checks.integers(history.rows, f"{what}: rows", 1)
    if len(rows) not in (0, n):
        raise Kss747ArgumentError(f"{what}: rows hold {len(rows)} line numbers, not {n}")
    return History(t, _per_frame(history.si, f"{what}: si", INPUT_SYMBOLS, n, False, True),
                   _per_frame(history.discretes, f"{what}: discretes", DISCRETES, n, True, True),
                   _per_frame(history.aircraft, f"{what}: aircraft", (), n, False, False),
                   meta, tuple(rows.tolist()))


# ------------------------------------------------------------------------------------------------
# errors
# ------------------------------------------------------------------------------------------------

class ScenarioError(Kss747Error):
    """An unknown scenario, a bad scenario file, or a duration a scenario cannot give."""


MAX_SECONDS = 3600.0
"""The longest run (s): 72,000 frames, at most about 0.25 GB while a kinematic history is
derived."""


FRAME_TOLERANCE_S = 1e-9
"""s: how far a duration may lie from a whole number of frames (binary rounding of decimals
such as 0.15 = 3 frames); 0.07 s (1.4 frames) is refused, not flown as one frame."""


def check_seconds(seconds: float) -> float:
    """A run's duration in s: a number (``Kss747ArgumentTypeError`` else: not a bool or a
    str), finite, at least one frame, at most ``MAX_SECONDS``, a whole number of ``FRAME_S``
    frames (to ``FRAME_TOLERANCE_S``); else ``ScenarioError`` (naming the nearest durations)."""
    s = checks.real(seconds, "seconds", "a number of seconds")
    if not (math.isfinite(s) and FRAME_S - FRAME_TOLERANCE_S <= s <= MAX_SECONDS):
        raise ScenarioError(f"seconds: must be finite, at least one frame ({FRAME_S} s) and at "
                            f"most {MAX_SECONDS:g} s, got {s!r}")
    frames = s / FRAME_S
    if abs(round(frames) * FRAME_S - s) > FRAME_TOLERANCE_S:
        near = sorted({max(1, math.floor(frames)), math.ceil(frames)})
        raise ScenarioError(f"seconds: {s!r} is not a whole number of {FRAME_S * 1000:g} ms "
                            f"frames ({frames:.6g} frames); nearest: "
                            + " or ".join(f"{n * FRAME_S:g} s" for n in near))
    return s


def first_frames(history: History, seconds: float) -> History:
    """The first ``seconds`` (``check_seconds``) of a history; ``ScenarioError`` if it is
    shorter."""
    n = len(frame_times(check_seconds(seconds)))
    if n > history.frames:
        raise ScenarioError(f"{history.meta.get('scenario', 'scenario')}: has {history.frames} "
                            f"frames ({history.frames * FRAME_S:g} s), {n} asked for")
    cut = {key: {k: v[:n] for k, v in getattr(history, key).items()}
           for key in ("si", "discretes", "aircraft")}
    return History(t=history.t[:n], meta=history.meta, rows=history.rows[:n], **cut)
