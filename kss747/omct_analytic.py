"""The OMCT of the as-written model predicted analytically, as an independent check of the
measured one (``kss747.omct``).

Between its limits the as-written model is linear: each OMCT motion is a single-axis sinusoid
about level flight, and to first order in its amplitude only the linear terms of the report's
equations carry it. This module builds those terms as transfer functions with python-control
from the report's filters and Table 2's time constants and damping ratios
(``kss747/data/table2.json``) and evaluates them at each frequency, in two domains:

- ``"discrete"``: the report's 20 Hz rectangular integration written as blocks: I = T z / (z - 1)
  (a rate integrated with the frame's new value), D = 1 / z (the last frame's value in a
  filter's feedback, in the tilt coupling -g theta_lp and +g phi_lp of (6.3) and (6.7), and in
  the rotational washout's -theta_m / tau). A second-order filter is acc = u - D (a1 vel + a2
  pos), vel = I acc, pos = I vel; the rotational washout theta_m = I_w theta_i' with I_w = T z /
  (z - 1 + T / tau). This is what the measured as-written OMCT must equal;
- ``"continuous"``: the same transfer functions in s (I = 1 / s, D = 1): what the report's
  design intended, from which the 20 Hz program departs at high frequency.

The chains (sections 6, 8, 9, 10, 11 to first order, at the pilot reference point so that the
centroid accelerations (5) are the reference point's): per unit attitude (a rotation: rate
j omega, acceleration -omega^2, sin -> the angle) or per unit acceleration (a translation), the
tilt low-pass, the high-passes, the specific-force errors -g theta_hp and +g phi_hp, the sums
(9.5)-(9.11), the Euler rates (10.1) and washout (11.1), the inertial accelerations (7.1)-(7.3)
and their washout (8.1); the cab's specific force is R^T (a - g) to first order: f_x = x'' +
g theta_m, f_y = y'' - g phi_m, f_z + g = z''; the cab's rates are j omega times its angles.
"""
from __future__ import annotations

import functools

import control
import numpy as np

from kss747 import washout
from kss747.frame import FRAME_S

G = washout.G
"""m/s^2: the report's g."""
DOMAINS = ("discrete", "continuous")


class _Blocks:
    """The integration blocks of one domain and a way to evaluate a transfer function."""

    def __init__(self, domain: str):
        if domain not in DOMAINS:
            raise ValueError(f"domain must be one of {DOMAINS}, got {domain!r}")
        self.discrete = domain == "discrete"
        if self.discrete:
            z = control.tf([1, 0], [1], FRAME_S)
            self.integrator = FRAME_S * z / (z - 1)
            self.last = 1 / z
        else:
            s = control.tf("s")
            self.integrator = 1 / s
            self.last = control.tf(1, 1)

    def washout(self, tau: float) -> control.TransferFunction:
        """The rotational washout (11.1): angle / Euler rate, theta' = theta_i' - theta / tau."""
        if self.discrete:
            z = control.tf([1, 0], [1], FRAME_S)
            return FRAME_S * z / (z - 1 + FRAME_S / tau)
        return control.tf([1.0], [1.0, 1.0 / tau])

    def second_order(self, tau: float, zeta: float):
        """(acc, vel, pos) / u of the report's second-order filter acc = u - (2 zeta / tau) vel
        - pos / tau^2 (continuous: the high-pass tau^2 s^2 / (1 + 2 tau zeta s + tau^2 s^2))."""
        a1, a2 = 2 * zeta / tau, 1 / tau**2
        i = self.integrator
        acc = control.feedback(control.tf(1, 1, FRAME_S if self.discrete else None),
                               self.last * (a1 * i + a2 * i * i))
        return acc, acc * i, acc * i * i

    def at(self, tf: control.TransferFunction, omega: np.ndarray) -> np.ndarray:
        """``tf`` at z = exp(j omega T) or s = j omega."""
        x = np.exp(1j * omega * FRAME_S) if self.discrete else 1j * omega
        return np.asarray(tf(x), dtype=complex).reshape(np.shape(omega))


@functools.lru_cache(maxsize=2)
def _systems(domain: str) -> tuple[_Blocks, dict, dict]:
    """The domain's blocks, every second-order filter of Table 2 as (acc, vel, pos) / u and the
    rotational washouts, as transfer functions (built once per process)."""
    blocks = _Blocks(domain)
    p = washout.filter_parameters()
    filters = {name: blocks.second_order(v["tau"], v["zeta"]) for name, v in p.items()
               if "zeta" in v}
    washouts = {k: blocks.washout(p[k]["tau"]) for k in ("theta_rot", "phi_rot", "psi_rot")}
    return blocks, filters, washouts


def _filters(blocks: _Blocks, filters: dict, omega: np.ndarray) -> dict:
    return {name: tuple(blocks.at(f, omega) for f in fs) for name, fs in filters.items()}


def cab_responses(motion: str, omega, domain: str = "discrete") -> dict[str, np.ndarray]:
    """The cab's cues per unit of the motion (an attitude of 1 rad, or an acceleration of
    1 m/s^2) at ``omega`` (rad/s): {"fx", "fy", "fz", "p", "q", "r"} complex phasors; under
    "size_" keys the sum of the magnitudes of the terms that make each (the translational
    washout's x'' and the tilt g theta_m of f_x nearly cancel in pitch -> surge); the aircraft's
    cues of the same motion under "aircraft_" keys."""
    w = np.atleast_1d(np.asarray(omega, float))
    if domain not in DOMAINS:
        raise ValueError(f"domain must be one of {DOMAINS}, got {domain!r}")
    b, filters, washouts = _systems(domain)
    f = _filters(b, filters, w)
    rot = {k: b.at(tf, w) for k, tf in washouts.items()}
    d = b.at(b.last, w)
    jw = 1j * w
    zero = np.zeros_like(jw)
    tlp, plp = (washout.filter_parameters()[k]["tau"] ** 2 for k in ("theta_lp", "phi_lp"))
    theta_m = phi_m = psi_m = x_dd = y_dd = z_dd = zero
    air = {k: zero for k in ("fx", "fy", "fz", "p", "q", "r")}
    if motion == "pitch":                                 # theta = 1: q = j w, q' = -w^2
        air["q"], air["fx"] = jw, np.ones_like(jw) * G    # f_x = g sin(theta)
        _, lp_vel, lp_pos = (x / tlp for x in f["theta_lp"])          # (9.3), UBCD = 0
        _, hp_vel, hp_pos = (x * -w**2 for x in f["theta_hp"])             # 9.1
        x_dd = f["x_hp"][0] * (-G * d * lp_pos) - G * hp_pos               # (6.3), (6.4)
        theta_m = rot["theta_rot"] * (hp_vel + lp_vel)                     # (9.6), (10.1)
    elif motion == "roll":                                # phi = 1
        air["p"], air["fy"] = jw, -np.ones_like(jw) * G   # f_y = -g sin(phi)
        _, lp_vel, lp_pos = (x / plp for x in f["phi_lp"])            # (9.9)
        _, hp_vel, hp_pos = (x * -w**2 for x in f["phi_hp"])               # 9.2
        y_dd = f["y_hp"][0] * (-G + G * d * lp_pos) + G * hp_pos           # (6.7), (6.8)
        phi_m = rot["phi_rot"] * (hp_vel + lp_vel)                         # (9.11), (10.1)
    elif motion == "yaw":                                 # psi = 1
        air["r"] = jw
        psi_m = rot["psi_rot"] * f["psi_hp"][1] * -w**2                    # (9.12), (10.1)
    elif motion == "surge":                               # a_x = 1 m/s^2
        air["fx"] = np.ones_like(jw)
        lp_vel, lp_pos = (x / (G * tlp) for x in f["theta_lp"][1:])
        x_dd = f["x_hp"][0] * (1 - G * d * lp_pos)
        theta_m = rot["theta_rot"] * lp_vel
    elif motion == "sway":                                # a_y = 1 m/s^2
        air["fy"] = np.ones_like(jw)
        lp_vel, lp_pos = (x / (-G * plp) for x in f["phi_lp"][1:])
        y_dd = f["y_hp"][0] * (1 + G * d * lp_pos)
        phi_m = rot["phi_rot"] * lp_vel
    elif motion == "heave":                               # a_z = 1 m/s^2
        air["fz"] = np.ones_like(jw)
        z_dd = f["z_hp"][0]                                                # (6.11)
    else:
        raise ValueError(f"unknown OMCT motion {motion!r}")
    parts = {"fx": (f["x_wash"][0] * x_dd, G * theta_m),                  # (7.1), (8.1)
             "fy": (f["y_wash"][0] * y_dd, -G * phi_m), "fz": (f["z_wash"][0] * z_dd,),
             "p": (jw * phi_m,), "q": (jw * theta_m,), "r": (jw * psi_m,)}
    cab = {k: sum(v) for k, v in parts.items()}
    size = {f"size_{k}": sum(np.abs(x) for x in v) for k, v in parts.items()}
    return cab | size | {f"aircraft_{k}": v for k, v in air.items()}


def _key(kind: str, index: int) -> str:
    return ("fx", "fy", "fz")[index] if kind == "force" else "pqr"[index]


def response(test, omega, domain: str = "discrete", size: bool = False) -> np.ndarray:
    """The predicted frequency response of an OMCT test (``kss747.omct.Test``): the cab's
    output cue over the aircraft's input cue at ``omega``; with ``size`` the magnitude of the
    terms that make it, over the input's (``cab_responses``)."""
    r = cab_responses(test.motion, omega, domain)
    out = ("size_" if size else "") + _key(*test.output)
    return r[out] / r["aircraft_" + _key(*test.input)]

