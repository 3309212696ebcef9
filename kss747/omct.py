"""The Objective Motion Cueing Test (OMCT) of the 1975 program: emulated (the commanded cab
motion and the one the base achieves) and in both float models.

The test (ICAO 9625 ed. 3, Amendment 3, Attachment F "Frequency-Domain Motion Cueing System
Performance Test", kept in ed. 4; Hosman and Advani, "Design and evaluation of the objective
motion cueing test and criterion", The Aeronautical Journal 120 (2016)): ten frequency
responses from an aircraft motion at the pilot reference point to the simulator's cab motion,
each at twelve frequencies 0.1 * 10^(k/5) rad/s, k = 0..11 (0.100 to 15.85 rad/s, five per
decade). Tests 1-6 are the direct responses of pitch, roll, yaw rate and surge, sway, heave
specific force; 7-10 the cross responses pitch -> surge, roll -> sway (the specific force a
rotation of the cab leaves uncompensated), surge -> pitch, sway -> roll (the tilt coordination).

The standard's input amplitudes could not be read here (its table is in the ICAO manual and the
paper, neither of which was available); the amplitudes are ours and stated in ``AMPLITUDES``:
an attitude of 5 deg, lowered at high frequency so that the angular acceleration stays within a
limit per axis (the program's acceleration words, and for yaw the lateral acceleration of the
c.g. 25.9 m behind the reference point, F_y/W <= 0.8154 g), and 1 m/s^2 of specific force. The
program is fixed point, so the response depends on the amplitude: ``quantisation`` compares the
emulator with the as-programmed model on the same input words, and
``measure_responses(scale=...)`` repeats the test at other amplitudes.

Gain and phase come from a least-squares fit over the whole periods of the window after the
transient (``fit``), of the aircraft's input cue and of the cab's output cue on the same frame
times. Rates formed by central differences are divided by that difference's response
(``cues.central_difference``: 0.90 at 15.85 rad/s), so the rate response is the attitude's;
the achieved specific force, a frame's mean, by a backward difference's
(``cues.backward_difference``), so it is the specific force at the frame end.
At 15.85 rad/s a period is 7.9 frames of the 20 Hz program (Nyquist 62.8 rad/s): the response
is that of the sampled program, at the frame ends.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping

import numpy as np

from kss747 import notebook, omct_runs
from kss747.errors import Kss747Error
from kss747.frame import FRAME_S

FREQUENCIES = tuple(float(0.1 * 10 ** (k / 5)) for k in range(12))
"""rad/s: the standard's twelve test frequencies, 0.100 .. 15.849."""
MODELS = ("emulated", "achieved", "as_programmed", "as_written")
"""The emulator's commanded cab motion, the motion the base achieves of it (``cues.flight_cab``),
the two float models (commanded: they have no base)."""
DEG = math.pi / 180


@dataclass(frozen=True)
class Test:
    """One OMCT test: the motion flown, the aircraft's input cue and the cab's output cue, each
    (kind, index): "force" (specific force x, y, z) or "rate" (body rate p, q, r)."""

    number: int
    name: str
    motion: str
    input: tuple[str, int]
    output: tuple[str, int]

    def describe(self, which: str) -> str:
        kind, i = self.input if which == "input" else self.output
        side = "aircraft" if which == "input" else "cab"
        if kind == "rate":
            return f"{side} {'pqr'[i]} (rad/s)"
        return f"{side} specific force f_{'xyz'[i]} (m/s^2)"


TESTS = {t.number: t for t in (
    Test(1, "pitch", "pitch", ("rate", 1), ("rate", 1)),
    Test(2, "roll", "roll", ("rate", 0), ("rate", 0)),
    Test(3, "yaw", "yaw", ("rate", 2), ("rate", 2)),
    Test(4, "surge", "surge", ("force", 0), ("force", 0)),
    Test(5, "sway", "sway", ("force", 1), ("force", 1)),
    Test(6, "heave", "heave", ("force", 2), ("force", 2)),
    Test(7, "pitch -> surge", "pitch", ("rate", 1), ("force", 0)),
    Test(8, "roll -> sway", "roll", ("rate", 0), ("force", 1)),
    Test(9, "surge -> pitch", "surge", ("force", 0), ("rate", 1)),
    Test(10, "sway -> roll", "sway", ("force", 1), ("rate", 0)),
)}
"""The ten tests by number (ICAO 9625 Attachment F order)."""

AMPLITUDES = {"pitch": (5 * DEG, 0.5), "roll": (5 * DEG, 0.5), "yaw": (5 * DEG, 0.15),
              "surge": (1.0, None), "sway": (1.0, None), "heave": (1.0, None)}
"""Per motion (ours, see the module docstring): a rotation's (attitude rad, angular
acceleration limit rad/s^2): A = min(attitude, limit / omega^2); a translation's acceleration
amplitude (m/s^2) at every frequency."""


class OmctError(Kss747Error):
    """A test number or amplitude scale the OMCT does not have."""


def amplitude(motion: str, omega: float, scale: float = 1.0) -> float:
    """The motion's amplitude at ``omega`` (``AMPLITUDES``) times ``scale``."""
    size, limit = AMPLITUDES[motion]
    return scale * (size if limit is None else min(size, limit / omega**2))


HARMONICS = 3
"""The fit also takes out the 2nd and 3rd harmonics (below the 62.8 rad/s Nyquist frequency up
to 20.9 rad/s): even the as-written model's response to a pitch sine has a 2nd harmonic (the
centroid's u' - rv term of (4.1) at 130 m/s), which a quadratic trend would otherwise fold into
the fundamental."""


def fit(y: np.ndarray, t: np.ndarray, omega: float) -> tuple[complex, float]:
    """The phasor Y of ``y`` = Re(Y exp(j omega t)) + harmonics 2..HARMONICS + c0 + c1 t +
    c2 t^2 over the window (least squares; the quadratic takes out what remains of the slow
    washouts), and the RMS of the residual over |Y| (noise, quantisation, a dead band)."""
    span = max(float(t[-1] - t[0]), FRAME_S)
    x = 2 * (t - t[0]) / span - 1
    waves = [f(k * omega * t) for k in range(1, HARMONICS + 1)
             if k * omega * FRAME_S < math.pi for f in (np.cos, np.sin)]
    basis = np.stack(waves + [np.ones_like(t), x, x * x], 1)
    coef = np.linalg.solve(basis.T @ basis, basis.T @ y)         # normal equations (k <= 11)
    y_hat = complex(coef[0], -coef[1])
    resid = float(np.sqrt(np.mean((y - basis @ coef) ** 2)))
    return y_hat, resid / abs(y_hat) if abs(y_hat) > 0 else math.inf


def _cue(c, kind: str, i: int) -> tuple[np.ndarray, object]:
    """A cue column and the frequency response of how it was formed (``rate_kernel``,
    ``force_kernel``)."""
    if kind == "rate":
        return c.rates[:, i], c.rate_kernel
    return c.specific_force[:, i], c.force_kernel


def phasor(c, kind: str, i: int, p: omct_runs.OmctRun) -> tuple[complex, float]:
    """The fitted phasor of one cue of one run over its window (its kernel divided out)."""
    y, kernel = _cue(c, kind, i)
    t = np.arange(len(y)) * FRAME_S
    w = slice(p.window_start, p.window_stop)
    y_hat, resid = fit(y[w], t[w], p.omega)
    return y_hat / complex(kernel(np.array([p.omega]))[0]), resid


@dataclass(frozen=True)
class FrequencyResponse:
    """One test of one model over the frequencies: complex H, gain, phase (deg), fit residual."""

    h: np.ndarray
    residual: np.ndarray

    @property
    def gain(self) -> np.ndarray:
        return np.abs(self.h)

    @property
    def phase_deg(self) -> np.ndarray:
        return np.degrees(np.angle(self.h))


@notebook.summarised(notebook.omct_summary)
@dataclass(frozen=True)
class OmctResult:
    """The OMCT: per test number, per model, the response; the plans and the amplitude scale."""

    frequencies: tuple[float, ...]
    responses: Mapping[int, Mapping[str, FrequencyResponse]]
    scale: float
    plans: Mapping[tuple[str, float], omct_runs.OmctRun]


def check_tests(tests) -> list[int]:
    """Test numbers 1..10 (``OmctError`` otherwise), in order, once each."""
    out = []
    for n in tests:
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or int(n) not in TESTS:
            raise OmctError(f"no OMCT test {n!r} (tests 1 to 10)")
        if int(n) not in out:
            out.append(int(n))
    return out


def measure_responses(tests=tuple(TESTS), scale: float = 1.0, frequencies=FREQUENCIES,
        models=MODELS) -> OmctResult:
    """Fly the motions the ``tests`` need at every frequency on the ``models`` (default all
    four) and measure each test's response. ``scale`` multiplies every amplitude (> 0, at most
    2: the 5 deg and 1 m/s^2 amplitudes stay inside the program's ranges up to there)."""
    numbers = check_tests(tests)
    unknown = [m for m in models if m not in MODELS]
    if unknown:
        raise OmctError(f"unknown model {unknown[0]!r} (models: {', '.join(MODELS)})")
    if not (isinstance(scale, (int, float)) and not isinstance(scale, bool)
            and 0 < scale <= 2 and math.isfinite(scale)):
        raise OmctError(f"amplitude scale must be a number in (0, 2], got {scale!r}")
    motions = sorted({TESTS[n].motion for n in numbers})
    plans = {(m, w): omct_runs.plan(m, w, amplitude(m, w, scale))
             for m in motions for w in frequencies}
    runs = omct_runs.fly_all(list(plans.values()), models)
    index = {(p.motion, p.omega): i for i, p in enumerate(runs.plans)}
    responses = {}
    for n in numbers:
        test = TESTS[n]
        per_model = {}
        for model in (m for m in MODELS if m in models):
            h, res = [], []
            for w in frequencies:
                i = index[(test.motion, float(w))]
                p = runs.plans[i]
                x, _ = phasor(runs.aircraft[i], *test.input, p)
                y, r = phasor(runs.models[model][i], *test.output, p)
                h.append(y / x)
                res.append(r)
            per_model[model] = FrequencyResponse(np.array(h), np.array(res))
        responses[n] = per_model
    return OmctResult(tuple(frequencies), responses, float(scale), plans)


def phase_deg(h: complex) -> float:
    """The phase of a response in degrees, (-180, 180]."""
    return math.degrees(np.angle(h))


def emulated_response(number: int, omega: float, image=None, scale: float = 1.0) -> complex:
    """One test's response at one frequency (rad/s) of the emulated program on ``image``
    (default the program as assembled; a sweep's patched image shows its constants in the
    criterion), of the cab motion the pilot gets (``cues.flight_cab``: the achieved one)."""
    (n,) = check_tests([number])
    test = TESTS[n]
    p = omct_runs.plan(test.motion, float(omega), amplitude(test.motion, omega, scale))
    air, _, cab, _ = omct_runs.emulated(omct_runs.scenario(p), p, image)
    return phasor(cab, *test.output, p)[0] / phasor(air, *test.input, p)[0]
