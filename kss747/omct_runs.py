"""The runs behind the Objective Motion Cueing Test (``kss747.omct``): the test motions and the
three models flown on them.

A test motion is an aircraft motion at the pilot reference point, the motion centroid
``kinematics.CENTROID_X`` ahead of the c.g. (where ``History.aircraft`` holds the aircraft's
cues): level flight at ``SPEED`` with zero pitch (so rest is every input zero but the cosines),
plus a sinusoid in one axis, ``A w(t) sin(wt)``, whose envelope w rises from 0 to 1 as a raised
cosine over ``fade_s`` (a switched-on sine would start the 200 s rotational washout with the
whole response amplitude). A rotation turns the aircraft about the reference point (the c.g.
moves so that the point does not); a translation moves point and c.g. together. The motion
becomes the program's inputs by ``kinematics.derive_frames`` exactly as every kinematic
scenario does, and ``harness.fly`` / ``encode`` turn it into the input words.

The models: the emulator (``harness.fly`` of each motion: its commanded cab motion, and the
achieved one, what MOTOUT and the base make of it), the as-programmed model
(``kss747.reference``, every motion at once as numpy lanes of one frame loop, on the same
input words) and the as-written model (``kss747.washout``, on the motion's exact SI inputs: the
report's equations, free of the program's scaling). Each gives the cab's cues through
``kss747.cues``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping

import numpy as np

from kss747 import cues, dec_constants, harness, washout
from kss747 import kinematics as KM
from kss747 import reference as ref
from kss747 import scenarios as S
from kss747 import variables as V
from kss747.frame import FRAME_S
from kss747.platform import rotation_matrices

SPEED = 130.0
"""m/s: the flight condition of every test (level, wings level, zero pitch, in the air)."""
SETTLE_S = 60.0
"""s between the end of the fade-in and the fit: seven times the slowest decay of the program's
filters but the rotational washouts (8.6 s: the 6 s high-passes at zeta 0.7), whose excitation
the smooth fade-in already keeps small; what remains of the 20 s and 200 s washouts is taken
out by the fit's quadratic trend (``kss747.omct.fit``)."""
FIT_MIN_S = 20.0
"""s: the fit window holds whole periods, at least this long (at least one period)."""
AXES = {"roll": 0, "pitch": 1, "yaw": 2, "surge": 0, "sway": 1, "heave": 2}
"""Motion -> index: of (phi, theta, psi) for a rotation, of earth (x, y, z) for a translation."""
ROTATIONS = ("pitch", "roll", "yaw")


@dataclass(frozen=True)
class OmctRun:
    """One run: motion, frequency (rad/s), amplitude (rad of attitude or m/s^2 of
    acceleration), fade-in (s), length (frames) and the fit window (first and end frame; one
    frame more is flown, so that a central difference at the window's end is not one-sided)."""

    motion: str
    omega: float
    amplitude: float
    fade_s: float
    frames: int
    window_start: int
    window_stop: int

    @property
    def seconds(self) -> float:
        return self.frames * FRAME_S

    @property
    def name(self) -> str:
        return f"omct-{self.motion}-{self.omega:.3f}"


def plan(motion: str, omega: float, amplitude: float) -> OmctRun:
    """The timing of one run: fade-in over max(10 s, one period), ``SETTLE_S``, then the fit
    window of N whole periods, N = max(1, ceil(FIT_MIN_S / period))."""
    period = 2 * math.pi / omega
    fade = max(10.0, period)
    periods = max(1, math.ceil(FIT_MIN_S / period))
    window = int(round(periods * period / FRAME_S))
    start = int(math.ceil((fade + SETTLE_S) / FRAME_S))
    return OmctRun(motion, float(omega), float(amplitude), fade, start + window + 1, start,
                start + window)


def _envelope(t: np.ndarray, fade: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(w, w', w''): 0 to 1 as (1 - cos(pi t / fade)) / 2 over [0, fade], then 1."""
    rising = t < fade
    x = np.pi * np.minimum(t, fade) / fade
    k = np.pi / fade
    return (np.where(rising, 0.5 * (1 - np.cos(x)), 1.0), np.where(rising, 0.5 * k * np.sin(x), 0),
            np.where(rising, 0.5 * k * k * np.cos(x), 0.0))


def sine(t: np.ndarray, p: OmctRun) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(s, s', s''): s = A w(t) sin(omega t) on ``t`` (s)."""
    w, wd, wdd = _envelope(t, p.fade_s)
    om = p.omega
    sn, cs = np.sin(om * t), np.cos(om * t)
    a = p.amplitude
    return (a * w * sn, a * (wd * sn + w * om * cs),
            a * (wdd * sn + 2 * wd * om * cs - w * om * om * sn))


def motion(p: OmctRun) -> KM.Motion:
    """The test's rigid-body motion of the c.g. at the frames (``kinematics.Motion``)."""
    t = KM.fine_times(p.seconds)
    tf = KM.at_frames(t)
    n = len(tf)
    euler, euler_d, euler_dd = (np.zeros((3, n)) for _ in range(3))
    acc = np.zeros((3, n))
    vel = np.zeros((3, n))
    vel[0] = SPEED
    axis = AXES[p.motion]
    if p.motion in ROTATIONS:
        euler[axis], euler_d[axis], euler_dd[axis] = sine(tf, p)
        rates = KM.body_rates(euler, euler_d)
        rates_d = KM.body_accelerations(euler, euler_d, euler_dd)
        rot = rotation_matrices(euler[2], euler[1], euler[0])          # body -> earth
        arm = np.array([KM.CENTROID_X, 0.0, 0.0])
        spin = np.cross(rates.T, arm)                                   # omega x r
        centripetal = np.cross(rates.T, spin) + np.cross(rates_d.T, arm)
        vel -= np.einsum("nij,nj->in", rot, spin)
        acc = -np.einsum("nij,nj->in", rot, centripetal)
    else:
        fine = sine(t, p)[0]
        acc[axis] = KM.at_frames(fine)
        vel[axis] += KM.at_frames(KM.integral(fine, t))
    return KM.Motion(tf, euler, euler_d, euler_dd, vel, acc, np.zeros(n, bool))


def scenario(p: OmctRun) -> S.Scenario:
    """The run as a kinematic scenario of ``p.seconds``."""
    history = KM.derive_frames(motion(p), meta={"scenario": p.name, "omega": p.omega,
                                                "amplitude": p.amplitude})
    return S.Scenario(p.name, f"OMCT {p.motion} at {p.omega:.3f} rad/s",
                      lambda seconds: S.first_frames(history, seconds))


# ------------------------------------------------------------------------------- the models
def emulated(sc: S.Scenario, p: OmctRun, image=None) -> tuple[cues.Cues, cues.Cues, cues.Cues,
                                                          np.ndarray]:
    """(aircraft cues, commanded cab cues, achieved cab cues, input words uint16[F, n]) of the
    emulator's flight on ``image`` (default ``harness.build_image()``): the commanded cab
    motion (``cues.cab``, as the as-written and as-programmed models give it: they have no
    base) and the motion the base makes of MOTOUT's words (``cues.flight_cab``)."""
    flight = harness.fly(sc, p.seconds, image=image)
    return (cues.aircraft(flight.history), cues.cab(flight.si), cues.flight_cab(flight),
            flight.input_words[1])


def written(sc: S.Scenario, p: OmctRun) -> cues.Cues:
    """The cab cues of the as-written model on the motion's exact SI inputs."""
    history = sc.history(p.seconds)
    return cues.cab(washout.run_as_written(history.si, history.discretes))


def programmed(word_sets: list[np.ndarray], image=None) -> list[cues.Cues]:
    """The cab cues of the as-programmed model (the image's DEC constants) on each of
    ``word_sets`` (uint16[F_i, n] as ``harness.encode`` writes them, ``variables.INPUTS``
    order): one frame loop whose every value is an array over the runs (lanes). The runs must
    share their discrete inputs frame by frame (shorter ones are padded with their last row)."""
    image = image or harness.build_image()
    k = dec_constants.program_constants(image.memory, image.symbols)
    frames = [len(w) for w in word_sets]
    n = max(frames)
    padded = np.stack([np.concatenate([w, np.repeat(w[-1:], n - len(w), axis=0)])
                       for w in word_sets], axis=2)                    # (n, inputs, lanes)
    by_symbol = {s: padded[:, i, :] for i, s in enumerate(V.INPUTS)}
    cols = {s: ref.signed_words(by_symbol[s]).astype(float) * ref.LSB for s in ref.ANALOG_INPUTS}
    discrete = {}
    for s in ref.DISCRETE_INPUTS:
        w = by_symbol[s].astype(np.int64)
        if np.any(w != w[:, :1]):
            raise cues.CueError(f"the runs differ in the discrete input {s}")
        discrete[s] = w[:, 0]
    q = ref.Quant(k, record=False)
    state = ref.new_state(q)
    out = {w: np.zeros((n, len(word_sets))) for w in cues.CAB_WORDS}
    for i in range(n):
        u: dict[str, object] = {s: c[i] for s, c in cols.items()}
        u.update((s, int(d[i])) for s, d in discrete.items())
        ref.frame(q, state, u)
        for w in cues.CAB_WORDS:
            out[w][i] = q.v[w]
    return [cues.cab({w: out[w][:f, j] * V.VARIABLES[w].scale for w in cues.CAB_WORDS})
            for j, f in enumerate(frames)]


@dataclass(frozen=True)
class Runs:
    """Every run's plan and cues: aircraft, and the cab of each model."""

    plans: tuple[OmctRun, ...]
    aircraft: tuple[cues.Cues, ...]
    models: Mapping[str, tuple[cues.Cues, ...]]     # "emulated", "achieved", "as_programmed",
    #                                                 "as_written"


def fly_all(plans: list[OmctRun], models=("emulated", "achieved", "as_programmed",
                                       "as_written")) -> Runs:
    """The ``models`` on every plan (the aircraft's cues come from the motion itself)."""
    scs = [scenario(p) for p in plans]
    out: dict[str, tuple[cues.Cues, ...]] = {}
    if {"emulated", "achieved", "as_programmed"} & set(models):
        em = [emulated(sc, p) for sc, p in zip(scs, plans)]
        for i, model in ((1, "emulated"), (2, "achieved")):
            if model in models:
                out[model] = tuple(e[i] for e in em)
        if "as_programmed" in models:
            out["as_programmed"] = tuple(programmed([e[3] for e in em]))
    if "as_written" in models:
        out["as_written"] = tuple(written(sc, p) for sc, p in zip(scs, plans))
    air = tuple(cues.aircraft(sc.history(p.seconds)) for sc, p in zip(scs, plans))
    return Runs(tuple(plans), air, out)
