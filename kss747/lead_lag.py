"""Section 12 checked (docs/motion-base.md#section-12): does the achieved motion follow the
uncompensated one?

The lead terms x_c = x_m + B x_m' + A x_m'' (12.1) were meant to cancel the base's lag
1 / (1 + B s + A s^2) (``kss747.base``), so that the motion the base makes is x_m, the motion
MAINMN2 forms before the compensation: MXM, MYM, MZM, MYAWSM, MPITCHSM, MROLLSM (each with its
L/S word). Through a 20 Hz zero-order hold it can at best be x_m half a frame late, so the
reference is x_ref[k] = (x_m[k] + x_m[k-1]) / 2.

The derived tolerance. In discrete time, with the hold and the lag as the frame-to-frame
transfer G(z) (``base``'s convention: frame k's state has seen the words to k-1) and the
program's derivatives the backward differences of x_m (its integrators are rectangular), the
achieved motion is G(z) x_c and

    e = achieved - x_ref = F(z) x_m'' + G(z) delta,
    F(z) = (G(z) L(z) - (1 + 1/z) / 2) / ((1 - 1/z) / T)^2,  L(z) = 1 + B D + A D^2,
    D = (1 - 1/z) / T,  x_m'' = D^2 x_m,  delta = x_c - L(z) x_m

(delta: what the command holds beyond the exact discrete lead of x_m, the products' truncation
and, for the rotations, the body-axis accelerations the program uses for x_m''). By Parseval
RMS(e) <= sup|F| RMS(x_m'') + sup|G| RMS(delta) (sup over the unit circle: 0.0101 s^2 at 0.63
Hz, 1.0057), plus MOTOUT's error carried into the pose: its per-frame bound through |J^-1|.
Frames count as linear when no limit (MOTOUT's or the base's) acted and no freeze held the
program in the 2 s before.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import signal

from kss747 import base, checks, motout
from kss747 import motout_accuracy as MA
from kss747 import platform as pf
from kss747 import variables as V
from kss747.cues import backward_difference
from kss747.flight import Flight
from kss747.frame import FRAME_S

UNCOMPENSATED = (("MXM", "MXL"), ("MYM", "MYL"), ("MZM", "MZL"), ("MYAWSM", "MYAWSL"),
                 ("MPITCHSM", "MPITCHSL"), ("MROLLSM", "MROLLSL"))
"""x_m per pose axis [x, y, z, psi, theta, phi]: the M/S word and its L/S word."""
SETTLE_FRAMES = 40
"""Frames after a limit acted that do not count as linear (2 s: the lag's memory)."""
DELAYS = np.arange(-20, 161) * FRAME_S / 20
"""s: the delays the best fit tries (-50 .. 400 ms, 2.5 ms apart)."""


def hold_and_lag(act: base.Actuator | None = None) -> tuple[np.ndarray, np.ndarray]:
    """G(z): the lag held at 20 Hz, frame to frame (num, den of ``scipy.signal.lfilter``)."""
    act = act or base.actuator()
    num, den, _ = signal.cont2discrete(([1.0], [act.a, act.b, 1.0]), FRAME_S, method="zoh")
    return np.ravel(num), np.asarray(den)


def cab_response(omega, kind: str, act: base.Actuator | None = None) -> np.ndarray:
    """The achieved cab motion over the commanded one at ``omega`` (rad/s) in linear operation,
    as the OMCT measures them (``kss747.omct``'s "achieved" over "emulated"): the lead L(z) on
    x_m (backward differences, as the program forms them), the lag held at 20 Hz and its rate at
    the frame ends, V(z) (``hold_and_lag``'s state-space form). ``kind`` "rate": V L / (jw), the
    commanded rate being x_m's (its central difference divided out); "force": V L / (jw b^2),
    b = ``cues.backward_difference`` (the achieved specific force is a frame's mean acceleration,
    b divided out; the commanded one the program's acceleration word, D^2 x_m; a tilt's gravity
    term, which the position carries, is left out)."""
    if kind not in ("rate", "force"):
        raise ValueError(f"kind must be 'rate' or 'force', got {kind!r}")
    act = act or base.actuator()
    lead_a, lead_b = base.lead_constants()
    lag = (np.array([[0.0, 1.0], [-1 / act.a, -act.b / act.a]]), np.array([[0.0], [1 / act.a]]),
           np.eye(2), np.zeros((2, 1)))
    phi, gamma, *_ = signal.cont2discrete(lag, FRAME_S, method="zoh")
    w = np.atleast_1d(np.asarray(omega, float))
    z = np.exp(1j * w * FRAME_S)
    rate = np.array([np.linalg.solve(zk * np.eye(2) - phi, gamma)[1, 0] for zk in z])
    d = (1 - 1 / z) / FRAME_S
    h = rate * (1 + lead_b * d + lead_a * d * d) / (1j * w)
    return h if kind == "rate" else h / backward_difference(w) ** 2


def sup_gains(act: base.Actuator | None = None, points: int = 20_000) -> tuple[float, float]:
    """(sup|F| s^2, sup|G|) over the unit circle (the module docstring): G of the base ``act``
    (default ``base.actuator()``), L of the program's lead constants (``base.lead_constants``)."""
    num, den = hold_and_lag(act)
    a, b = base.lead_constants()
    z = np.exp(1j * np.linspace(1e-3, np.pi, points))
    g = np.polyval(num, z) / np.polyval(den, z)
    d = (1 - 1 / z) / FRAME_S
    f = (g * (1 + b * d + a * d * d) - (1 + 1 / z) / 2) / d**2
    return float(np.abs(f).max()), float(np.abs(g).max())


@dataclass(frozen=True)
class Axis:
    """One axis of one flight over its linear frames (SI: m or rad, s).

    signal: RMS of x_m about its mean; error: RMS(achieved - x_ref); tolerance: its derived
    bound; lag_error: RMS(G x_m - x_ref), the error of the same base without the lead terms;
    command_error: RMS(x_c - x_ref); gain, delay: the least-squares fit achieved ~ gain * x_m
    (t - delay); lag_gain, lag_delay: the same for G x_m."""

    signal: float
    error: float
    tolerance: float
    lag_error: float
    command_error: float
    gain: float
    delay: float
    lag_gain: float
    lag_delay: float


def linear_frames(limits, held=None) -> np.ndarray:
    """bool (F,): frames where no limit of ``limits`` ({name: bool (F, 6)}) acted, and that are
    not ``held`` (bool (F,): the freeze, which holds x_m and its derivatives, so that the base
    goes to x_c), in the ``SETTLE_FRAMES`` frames before or at them."""
    acted = np.zeros(len(next(iter(limits.values()))), bool)
    if held is not None:
        acted |= np.asarray(held, bool)
    for m in limits.values():
        acted |= m.any(axis=1)
    counts = np.cumsum(acted)
    before = np.concatenate([np.zeros(SETTLE_FRAMES, int), counts])[:len(counts)]
    return counts - before == 0


def fit_gain_delay(x: np.ndarray, y: np.ndarray, mask: np.ndarray) -> tuple[float, float]:
    """(gain, delay s): y ~ gain * x(t - delay) on ``mask``, the delay from ``DELAYS`` (x
    linearly interpolated between the frames), the gain by least squares about the means."""
    t = np.arange(len(x)) * FRAME_S
    best = (np.inf, 1.0, 0.0)
    for delay in DELAYS:
        shifted = np.interp(t - delay, t, x)[mask]
        xs, ys = shifted - shifted.mean(), y[mask] - y[mask].mean()
        gain = float(xs @ ys / (xs @ xs)) if xs @ xs > 0 else 1.0
        best = min(best, (float(np.sum((ys - gain * xs)**2)), gain, float(delay)))
    return best[1], best[2]


def check_against_theory(flight, looky_lsb: float) -> dict[str, Axis]:
    """{axis: ``Axis``} for the pose axes of ``flight`` (a ``harness.Flight``) over its linear
    frames, against the theory of the base derived from the lead constants (``base.actuator``);
    ``looky_lsb``: LOOKY's error for MOTOUT's bound (``compare.looky_error_lsb``)."""
    checks.instance(flight, Flight, "flight")
    checks.real(looky_lsb, "looky_lsb")
    act = base.actuator(flight.geometry)
    lead_a, lead_b = base.lead_constants()
    c_f, c_g = sup_gains(act)
    a = flight.achieved
    mask = linear_frames(a.limits, flight.discretes.get("freeze"))
    xm = np.stack([flight.si[h] + flight.si[low] for h, low in UNCOMPENSATED], axis=1)
    xc = flight.poses
    ref = np.vstack([xm[:1], (xm[1:] + xm[:-1]) / 2])
    d1 = np.diff(xm, axis=0, prepend=xm[:1]) / FRAME_S
    d2 = np.diff(d1, axis=0, prepend=d1[:1]) / FRAME_S
    delta = xc - (xm + lead_b * d1 + lead_a * d2)
    num, den = hold_and_lag(act)
    lagged = signal.lfilter(num, den, xm - xm[0], axis=0) + xm[0]
    block = np.stack([flight.words[s] for s in V.MOTION_BLOCK], axis=1)
    k = motout.constants(flight.geometry)
    legs = MA.limited_bound(MA.transform_bound(block, k, looky_lsb, flight.geometry)) * MA.LSB
    carried = np.einsum("nai,ni->na", np.abs(np.linalg.inv(pf.jacobian(a.poses))), legs)

    def rms(v):
        return np.sqrt(np.mean(v[mask]**2, axis=0))
    tolerance = c_f * rms(d2) + c_g * rms(delta) + rms(carried)
    out = {}
    for i, axis in enumerate(pf.AXES):
        gain, delay = fit_gain_delay(xm[:, i], a.poses[:, i], mask)
        lag_gain, lag_delay = fit_gain_delay(xm[:, i], lagged[:, i], mask)
        out[axis] = Axis(float(np.std(xm[mask, i])), float(rms(a.poses - ref)[i]),
                         float(tolerance[i]), float(rms(lagged - ref)[i]),
                         float(rms(xc - ref)[i]), gain, delay, lag_gain, lag_delay)
    return out
