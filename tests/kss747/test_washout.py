"""The as-written model (kss747.washout): the report's filters against their continuous transfer
functions, step responses against the analytic ones, and the instructor functions."""
from __future__ import annotations

import numpy as np
import pytest
from scipy import signal

from kss747 import washout as W
from kss747.frame import FRAME_S

FILTERS = {k: v for k, v in W.filter_parameters().items() if "zeta" in v}
FREQ_HZ = np.logspace(-3, np.log10(2.0), 60)          # up to 2 Hz, a tenth of the frame rate


def _discrete(f: W.SecondOrder) -> signal.StateSpace:
    a, b, c, d = f.system()
    return signal.StateSpace(a, b, c[:1], d[:1], dt=f.dt)


@pytest.mark.parametrize("name", sorted(FILTERS))
def test_filter_is_the_reports_rectangular_integration(name):
    """Sections 6.1, 8, 9: vel_n = vel_n-1 + 0.05 acc_n, pos_n = pos_n-1 + 0.05 vel_n with
    acc_n from the last frame's states is acc/u = 1 / (1 + a1 z^-1 / D + a2 z^-1 / D^2),
    D = (1 - z^-1) / T: the state-space form must have exactly that frequency response."""
    p = FILTERS[name]
    f = W.SecondOrder(p["tau"], p["zeta"])
    w = 2 * np.pi * FREQ_HZ * f.dt
    _, h = signal.dfreqresp(_discrete(f), w)
    zi = np.exp(-1j * w)
    dd = (1 - zi) / f.dt
    a1, a2 = 2 * p["zeta"] / p["tau"], 1 / p["tau"] ** 2
    expected = 1 / (1 + a1 * zi / dd + a2 * zi / dd**2)
    assert np.max(np.abs(h - expected)) < 1e-9


@pytest.mark.parametrize("name", sorted(FILTERS))
def test_filter_against_its_continuous_transfer_function(name):
    """(6.3), (6.7), (6.11), (8.1), (9.3), (9.12): the high-pass tau^2 s^2 / (1 + 2 tau zeta s
    + tau^2 s^2), discretised by scipy.signal at 20 Hz (Tustin) and taken exactly, against the
    20 Hz rectangular integration: a first-order method, relative error <= (wT/2)(1 + wT)."""
    p = FILTERS[name]
    f = W.SecondOrder(p["tau"], p["zeta"])
    w = 2 * np.pi * FREQ_HZ
    wt = w * f.dt
    _, h = signal.dfreqresp(_discrete(f), wt)
    hc = signal.freqresp(f.highpass(), w)[1]
    num, den, _ = signal.cont2discrete((f.highpass().num, f.highpass().den), f.dt, "bilinear")
    _, ht = signal.dfreqresp(signal.TransferFunction(num.ravel(), den, dt=f.dt), wt)
    allowed = wt / 2 * (1 + wt)
    assert np.all(np.abs(h - hc) <= allowed * np.abs(hc))
    assert np.all(np.abs(h - ht) <= allowed * np.abs(ht))
    assert np.all(np.abs(ht - hc) <= wt**2 * np.abs(hc))        # Tustin is second order


def test_lowpass_tilt_step_response():
    """Section 9.1: the tilt low-pass (tau 2 s, zeta 0.7) driven by theta* = 1 (u = 1 / tau^2)
    follows 1 - exp(-zeta t / tau) (cos wd t + zeta / sqrt(1 - zeta^2) sin wd t), wd =
    sqrt(1 - zeta^2) / tau, frame n at t = (n + 1) T, to within T / tau (first-order method)."""
    tau, zeta = FILTERS["theta_lp"]["tau"], FILTERS["theta_lp"]["zeta"]
    f = W.SecondOrder(tau, zeta)
    n = int(40 / FRAME_S)
    t = (np.arange(n) + 1) * FRAME_S
    _, _, pos = f.run(np.full(n, 1 / tau**2))
    wd, r = np.sqrt(1 - zeta**2) / tau, zeta / np.sqrt(1 - zeta**2)
    exact = 1 - np.exp(-zeta * t / tau) * (np.cos(wd * t) + r * np.sin(wd * t))
    assert np.max(np.abs(pos - exact)) <= FRAME_S / tau
    assert abs(pos[-1] - 1) < 1e-4                              # unit DC gain


def test_highpass_step_response():
    """Section 6.1: the x high-pass (tau 0.7 s, zeta 0.7), a unit step of specific force:
    acc = exp(-zeta t / tau) (cos wd t - zeta / sqrt(1 - zeta^2) sin wd t), frame n at t = n T,
    to within T / tau; the velocity returns to 0 and the position settles at tau^2 * step."""
    tau, zeta = FILTERS["x_hp"]["tau"], FILTERS["x_hp"]["zeta"]
    n = int(20 / FRAME_S)
    t = np.arange(n) * FRAME_S
    acc, vel, pos = W.SecondOrder(tau, zeta).run(np.ones(n))
    wd, r = np.sqrt(1 - zeta**2) / tau, zeta / np.sqrt(1 - zeta**2)
    exact = np.exp(-zeta * t / tau) * (np.cos(wd * t) - r * np.sin(wd * t))
    assert np.max(np.abs(acc - exact)) <= FRAME_S / tau
    assert abs(vel[-1]) < 1e-6 and abs(pos[-1] - tau**2) < 1e-6


def _inputs(frames: int, **si) -> tuple[dict, dict]:
    names = ("MFXWB", "MFYWB", "MFZWB", "VCSAB", "VSNAB", "VCSB", "VSNB", "VCSPB", "VSNPB",
             "VSNRB", "VPR", "VHR", "VRR", "VPRD", "VHRD", "VRRD", "BUMPS")
    x = {n: np.zeros(frames) for n in names}
    for n in ("VCSAB", "VCSB", "VCSPB"):
        x[n][:] = 1.0
    x.update({k: np.broadcast_to(v, (frames,)).astype(float) for k, v in si.items()})
    d = {n: np.zeros(frames, dtype=bool) for n in ("on_ground", "freeze", "return_to_ground")}
    return x, d


def test_sustained_force_becomes_tilt():
    """Sections 6.1 and 9.1: a sustained 0.1 g longitudinal force in the air is taken over by
    the pitch tilt theta_lp -> A_x / g = 0.1 rad, and the translational cue washes out."""
    n = int(60 / FRAME_S)
    x, d = _inputs(n, MFXWB=0.1)
    o = W.run_as_written(x, d)
    assert abs(o["BPITCHM"][-1] - 0.1) < 1e-3
    assert abs(o["BXDD"][-1]) < 1e-3 and abs(o["BXM"][-1]) < 1e-3
    assert np.max(np.abs(np.diff(o["BPITCHM"]))) / FRAME_S < np.radians(3)   # under 3 deg/s


def test_freeze_holds_every_output():
    """Freeze (Appendix B Part 1 line 27): every command keeps its value while frozen."""
    n = 200
    x, d = _inputs(n, MFXWB=0.1, VRRD=np.where(np.arange(n) < 40, 0.2, 0.0))
    d["freeze"][100:150] = True
    o = W.run_as_written(x, d)
    for name in ("MXC", "MYC", "MZC", "MYAWC", "MPITCHC", "MROLLC"):
        assert np.all(o[name][100:150] == o[name][99])
    x2, d2 = _inputs(n - 50, MFXWB=0.1, VRRD=np.where(np.arange(n - 50) < 40, 0.2, 0.0))
    o2 = W.run_as_written(x2, d2)                       # the same run without the frozen 50 frames
    assert np.allclose(o["MROLLC"][150:], o2["MROLLC"][100:])


def test_return_to_ground_zeroes_euler_angles():
    """Appendix A (Part 2 lines 142-157): return to ground sets the Euler rates and angles 0."""
    n = 200
    x, d = _inputs(n, VRRD=np.where(np.arange(n) < 20, 0.5, 0.0))
    d["return_to_ground"][100] = True
    o = W.run_as_written(x, d)
    assert abs(o["MROLLSM"][99]) > 1e-3
    for name in ("MPITCHSM", "MROLLSM", "MYAWSM", "MPITCHSD", "MROLLSD", "MYAWSD"):
        assert o[name][100] == 0.0


def test_ground_transition_holds_longitudinal_filters_one_second():
    """Appendix A: at a change of the on/off-ground condition BXDD and BPITCHDD hold their
    values for 1 s (20 frames), then the filters run on."""
    n = 200
    x, d = _inputs(n, MFXWB=0.1)
    d["on_ground"][100:] = True
    o = W.run_as_written(x, d)
    assert np.all(o["BXDD"][100:120] == o["BXDD"][99])
    assert np.all(o["BPITCHDD"][100:120] == o["BPITCHDD"][99])
    assert o["BPITCHDD"][120] != o["BPITCHDD"][99]
