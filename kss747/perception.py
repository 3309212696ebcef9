"""Perceived motion: the vestibular system's view of the aircraft's cues and of the cab's.

The semicircular canals sense angular velocity (per body axis p, q, r), the otoliths specific
force (per axis x, y, z); each is a linear transfer function whose parameters come from
``kss747/data/vestibular.json`` (two sets the literature uses: Telban and Cardullo,
NASA/CR-2005-213747, and the canal dynamics of Merfeld's observer model; the file says where
every value comes from and which could be checked). The continuous transfer functions are
taken to the 20 Hz frames by the bilinear transform (``scipy.signal``) and run from the steady
state of the first frame, so that 1 g at rest is perceived as 1 g from frame 0.

Per scenario (``assess``): the perceived angular velocity and specific force of the aircraft
(``kss747.cues.aircraft``: at the program's pilot station) and of the simulator
(``kss747.cues.flight_cab``: the cab motion the base achieves), their differences, the time each
spends above the perception threshold (Telban and Cardullo's, after Reid and Nahon), and the
false cues: intervals where the simulator's perceived cue is above threshold and of the
opposite sign to the aircraft's.
"""
from __future__ import annotations

import functools
import json
import math
from dataclasses import dataclass
from importlib import resources

import numpy as np
from scipy import signal

from kss747 import cues
from kss747.frame import FRAME_S
from kss747.variables import G

AXES = ("p", "q", "r", "fx", "fy", "fz")
"""The perceived channels: body angular velocity (rad/s), specific force (m/s^2)."""
UNITS = ("rad/s",) * 3 + ("m/s^2",) * 3
DEFAULT_SET = "telban-cardullo"
REST = np.array([0.0, 0.0, 0.0, 0.0, 0.0, -G])
"""The perceived cues at rest (1 g down): thresholds and false cues are judged on the
perceived change from rest."""


@functools.lru_cache(maxsize=1)
def vestibular_parameters() -> dict:
    """``kss747/data/vestibular.json``: the sets and the thresholds."""
    return json.loads(resources.files("kss747").joinpath("data/vestibular.json").read_text())


def sets() -> tuple[str, ...]:
    return tuple(vestibular_parameters()["sets"])


def thresholds() -> np.ndarray:
    """(6,) thresholds of ``AXES`` in SI (rad/s, m/s^2)."""
    t = vestibular_parameters()["thresholds"]
    return np.array([math.radians(x) for x in t["rate_deg_s"]] + t["specific_force_m_s2"])


def _poly(*factors) -> np.ndarray:
    out = np.array([1.0])
    for f in factors:
        out = np.polymul(out, f)
    return out


def transfer_functions(name: str) -> tuple[tuple, tuple]:
    """((num, den) canal, (num, den) otolith) in s of the set ``name``."""
    try:
        s = vestibular_parameters()["sets"][name]
    except KeyError:
        raise cues.CueError(f"no vestibular set {name!r} (sets: {', '.join(sets())})") from None
    c, o = s["canal"], s["otolith"]
    if "tau_N" in c:                                     # Telban and Cardullo
        canal = (_poly([c["tau_a"] * c["tau_L"], 0, 0], [c["tau_N"], 1]),
                 _poly([c["tau_a"], 1], [c["tau_L"], 1], [c["tau_S"], 1]))
    else:                                                # Merfeld's observer
        canal = (_poly([c["tau"], 0], [c["tau_a"], 0]), _poly([c["tau"], 1], [c["tau_a"], 1]))
    if "tau_A" in o:
        otolith = ([o["tau_A"], 1.0], _poly([o["tau_L"], 1], [o["tau_S"], 1]))
    else:
        otolith = ([1.0], [1.0])
    return canal, otolith


def _discrete(num, den) -> tuple[np.ndarray, np.ndarray]:
    """The bilinear transform of num/den at the frame rate (a static gain stays one)."""
    if len(num) == 1 and len(den) == 1:
        return np.asarray(num, float), np.asarray(den, float)
    b, a, _ = signal.cont2discrete((num, den), FRAME_S, method="bilinear")
    return np.ravel(b), np.ravel(a)


def perceive(c: cues.Cues, name: str = DEFAULT_SET) -> np.ndarray:
    """(F, 6) perceived p, q, r (rad/s), f_x, f_y, f_z (m/s^2) of ``c`` with the set ``name``,
    each filter started in the steady state of the first frame."""
    canal, otolith = (_discrete(*tf) for tf in transfer_functions(name))
    x = np.concatenate([c.rates, c.specific_force], axis=1)
    out = np.empty_like(x)
    for i in range(6 if len(x) else 0):
        b, a = canal if i < 3 else otolith
        if len(a) == 1:                                  # a static gain (a unit otolith)
            out[:, i] = x[:, i] * (b[0] / a[0])
            continue
        out[:, i] = signal.lfilter(b, a, x[:, i], zi=signal.lfilter_zi(b, a) * x[0, i])[0]
    return out


@dataclass(frozen=True)
class FalseCue:
    """An interval [start, end] s where the simulator's perceived ``axis`` is above its
    threshold with the opposite sign to the aircraft's; ``peak`` the simulator's largest
    perceived value there (SI), ``aircraft`` the aircraft's at that frame."""

    axis: str
    start_s: float
    end_s: float
    peak: float
    aircraft: float

    def as_json(self) -> dict:
        return {"axis": self.axis, "start_s": self.start_s, "end_s": self.end_s,
                "peak": self.peak, "aircraft": self.aircraft}


def false_cues(aircraft: np.ndarray, simulator: np.ndarray) -> list[FalseCue]:
    """The false cues of two perceived histories (F, 6), per axis in time order."""
    th = thresholds()
    out = []
    for i, axis in enumerate(AXES):
        bad = (np.abs(simulator[:, i]) > th[i]) & (simulator[:, i] * aircraft[:, i] < 0)
        edges = np.flatnonzero(np.diff(np.concatenate(([0], bad.astype(int), [0]))))
        for start, stop in zip(edges[::2], edges[1::2]):
            k = start + int(np.argmax(np.abs(simulator[start:stop, i])))
            out.append(FalseCue(axis, start * FRAME_S, (stop - 1) * FRAME_S,
                                float(simulator[k, i]), float(aircraft[k, i])))
    return out


@dataclass(frozen=True, eq=False)
class Assessment:
    """One flight's perceived motion with one vestibular set."""

    name: str
    aircraft: np.ndarray            # (F, 6) perceived, change from REST
    simulator: np.ndarray           # (F, 6) perceived, change from REST
    false: list[FalseCue]
    source: str                     # the simulator side's ``Cues.source``

    def as_json(self) -> dict:
        th = thresholds()
        d = self.simulator - self.aircraft
        axes = {}
        for i, axis in enumerate(AXES):
            axes[axis] = {
                "unit": UNITS[i], "threshold": float(th[i]),
                "difference_rms": float(np.sqrt(np.mean(d[:, i] ** 2))) if len(d) else 0.0,
                "difference_peak": float(np.max(np.abs(d[:, i]))) if len(d) else 0.0,
                "aircraft_above_s": float(np.sum(np.abs(self.aircraft[:, i]) > th[i]) * FRAME_S),
                "simulator_above_s": float(np.sum(np.abs(self.simulator[:, i]) > th[i])
                                           * FRAME_S),
                "difference_above_s": float(np.sum(np.abs(d[:, i]) > th[i]) * FRAME_S),
                "false_cue_s": float(sum(f.end_s - f.start_s + FRAME_S
                                         for f in self.false if f.axis == axis))}
        return {"vestibular_set": self.name, "simulator_cues": self.source,
                "axes": axes, "false_cues": [f.as_json() for f in self.false]}


def assess(flight, name: str = DEFAULT_SET) -> Assessment:
    """The perceived motion of a ``harness.Flight``: the aircraft's cues (its history) and the
    cab's (``cues.flight_cab``) through the set ``name``."""
    air = perceive(cues.aircraft(flight.history), name) - REST
    cab = cues.flight_cab(flight)
    sim = perceive(cab, name) - REST
    return Assessment(name, air, sim, false_cues(air, sim), cab.source)


def perceived_table(a: Assessment, scenario: str) -> str:
    """One flight's perceived-motion section of ``kss747 compare``."""
    j = a.as_json()
    lines = [f"perceived motion, scenario {scenario} ({a.name} vestibular models, simulator: "
             f"{j['simulator_cues']} cab motion)",
             f"{'axis':<5} {'unit':<6} {'thresh':>7} {'diff rms':>9} {'diff peak':>9} "
             f"{'air >th s':>9} {'sim >th s':>9} {'diff>th s':>9} {'false s':>8}"]
    for axis, v in j["axes"].items():
        lines.append(f"{axis:<5} {v['unit']:<6} {v['threshold']:7.4f} {v['difference_rms']:9.4f} "
                     f"{v['difference_peak']:9.4f} {v['aircraft_above_s']:9.2f} "
                     f"{v['simulator_above_s']:9.2f} {v['difference_above_s']:9.2f} "
                     f"{v['false_cue_s']:8.2f}")
    for f in a.false:
        lines.append(f"false cue {f.axis}: {f.start_s:.2f}-{f.end_s:.2f} s, simulator "
                     f"{f.peak:+.4f}, aircraft {f.aircraft:+.4f}")
    if not a.false:
        lines.append("false cues: none")
    return "\n".join(lines)
