"""The AS-WRITTEN model: the report's equations of sections 3-12 in SI units.

Independent of the program's scaling: every quantity is a float in SI (m, m/s, m/s^2, rad,
rad/s, rad/s^2; forces per weight in g), the parameters are the report's (time constants and
damping ratios of Appendix A / the listing comments, g = 9.81, R_x = 25.9 m, lead terms
B = 0.28 s and A = 0.044 s^2), and the operations are the equations as the paper states them:
(3.1) off ground, (4.3), (5) with R_y = R_z = 0, the high-pass filters (6.3), (6.7), (6.11) with
the specific-force errors -g theta_hp and +g phi_hp, (7.1)-(7.3) in full, (8.1), (9.3), (9.9),
(9.12), the sums (9.5), (9.6), (9.10), (9.11), (10.1), (11.1) and (12.1).

Rectangular integration at 20 Hz as the report writes it: per filter the acceleration from the
inputs of the frame and the states of the last frame, then the rate, then the position from
the new rate. All body filters use the last frame's states of the others; the Euler rates use the
new body rates and the last frame's platform angles; the inertial transformation uses those
same angles. The instructor functions are those the report names: freeze holds everything,
return to ground zeroes the Euler rates and angles (Appendix A), and at a ground/air transition
the longitudinal filters hold for 1 s = 20 frames (Appendix A, "stopped for 1 sec").

The linear filter chains are computed over the whole run at once (each filter's own state-space
form as ``scipy.signal.lfilter`` recursions); only the Euler-angle loop, which is nonlinear,
steps per frame.
Output names are the program's symbols of the same quantities (``kss747.variables``), in SI.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass
from importlib import resources
from typing import Mapping

import numpy as np
from scipy import signal

from kss747.frame import FRAME_S

G = 9.81
"""m/s^2: the report's g (Appendix A)."""


@dataclass(frozen=True)
class Choices:
    """The coefficients and rules where the 1975 program departs from the report's equations.
    The defaults are the report's; ``kss747.departures.program_choices`` gives the program's, so
    that each departure's effect can be measured alone (docs/DEVIATIONS.md)."""

    g_x: float = G                 # (6.3): - g theta_lp in x''_b1 (program: BXDD - BPITCHM)
    g_pitch_tilt: float = G        # (9.3): u'_bc / (tau^2 g) (program: KP13)
    g_roll_tilt: float = G         # (9.9): v'_bc / (tau^2 g) (program: KR13)
    g_y: float = G                 # (6.7): - g cos theta sin phi (program: KR28)
    phi_lp_gain: float = G         # (6.7): + g phi_lp (program: KR12)
    x_error_gain: float = -G       # x''_b2 = - g theta_hp (program: KX1)
    y_error_gain: float = G        # y''_b2 = + g phi_hp (program: KY1)
    roll_hp_share: float = 1.0     # (9.10), (9.11): p_hp in p_s (program: half)
    zb_in_xy: bool = True          # (7.1), (7.2): the z''_b terms (program: dropped)
    hold_frames: int = 20          # Appendix A: "stopped for 1 sec" (program: 1 + 20 frames)
    hold_at_start: bool = False    # a run that starts on the ground (program: holds at once)
    ground_speed_zero: bool = False  # on the ground at zero speed u', v', w' = 0 (program)


REPORT = Choices()
"""The report's equations as written."""


def filter_parameters() -> dict:
    """The filters' time constants, damping ratios, lead terms and R_x (kss747/data/table2.json)."""
    text = resources.files("kss747").joinpath("data/table2.json").read_text()
    return json.loads(text)["filters"]


@dataclass(frozen=True)
class SecondOrder:
    """``acc = u - (2 zeta / tau) vel - pos / tau^2`` integrated rectangularly at ``dt``:
    ``vel += dt acc``, then ``pos += dt vel`` (the report's sections 6, 8, 9)."""

    tau: float
    zeta: float
    dt: float = FRAME_S

    def system(self) -> tuple:
        """(A, B, C, D) with the last frame's (vel, pos) as state and (acc, vel, pos) as output:
        x[n+1] = A x[n] + B u[n], y[n] = C x[n] + D u[n]."""
        a1, a2, dt = 2 * self.zeta / self.tau, 1 / self.tau**2, self.dt
        c = np.array([[-a1, -a2], [1 - dt * a1, -dt * a2], [dt * (1 - dt * a1), 1 - dt**2 * a2]])
        d = np.array([[1.0], [dt], [dt**2]])
        return c[1:], d[1:], c, d

    def run(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(acc, vel, pos) for the input history ``u`` from rest."""
        u = np.asarray(u, dtype=float)
        if len(u) == 0:
            return u, u, u
        num, den = signal.ss2tf(*self.system())         # the same recursion, as three IIRs
        acc, vel, pos = (signal.lfilter(b, den, u) for b in num)
        return acc, vel, pos

    def highpass(self) -> signal.TransferFunction:
        """The continuous high-pass the report writes (6.3, 6.7, 6.11, 9.12):
        acc / u = tau^2 s^2 / (1 + 2 tau zeta s + tau^2 s^2)."""
        t, z = self.tau, self.zeta
        return signal.TransferFunction([t * t, 0, 0], [t * t, 2 * t * z, 1])

    def lowpass(self) -> signal.TransferFunction:
        """The continuous low-pass tilt (9.3, 9.9) with u = theta* / tau^2:
        pos / (tau^2 u) = 1 / (1 + 2 tau zeta s + tau^2 s^2)."""
        t, z = self.tau, self.zeta
        return signal.TransferFunction([1.0], [t * t, 2 * t * z, 1])


def _fill(values: np.ndarray, where: np.ndarray) -> np.ndarray:
    """Frames outside ``where`` hold the last value computed inside it (0 before the first)."""
    idx = np.where(where, np.arange(len(where)), -1)
    np.maximum.accumulate(idx, out=idx)
    out = np.where(idx >= 0, values[np.maximum(idx, 0)], 0.0)
    return out


def run_where(f: SecondOrder, u: np.ndarray, running: np.ndarray):
    """``f`` on ``u`` over the frames where ``running`` (time stops elsewhere: every output and
    state holds, as in a freeze or the ground/air hold)."""
    out = np.zeros((3, len(u)))
    if running.any():
        out[:, running] = f.run(u[running])
    return tuple(_fill(o, running) for o in out)


def _previous(x: np.ndarray) -> np.ndarray:
    """The value of the last frame (0 before the first)."""
    return np.concatenate(([0.0], x[:-1]))


def _hold(on_ground: np.ndarray, frames: int, at_start: bool) -> np.ndarray:
    """True where the longitudinal filters hold: ``frames`` frames from each frame whose
    on/off-ground condition differs from the frame before (Appendix A: 1 s); with
    ``at_start`` the condition before frame 0 counts as off the ground."""
    before = [False] if at_start else on_ground[:1]
    change = np.flatnonzero(np.diff(np.concatenate((before, on_ground)).astype(int)))
    hold = np.zeros(len(on_ground), dtype=bool)
    for c in change:
        hold[c:c + frames] = True
    return hold


def run_as_written(si: Mapping[str, np.ndarray], discretes: Mapping[str, np.ndarray],
        choices: Choices = REPORT, params: Mapping | None = None) -> dict[str, np.ndarray]:
    """The as-written model on SI inputs (``kss747.scenarios.INPUT_SYMBOLS`` units: F/W in g,
    cos/sin, rad/s, rad/s^2, BUMPS in m) and the discrete inputs (``on_ground``, ``freeze``,
    ``return_to_ground``, and ``ground_speed_zero``, which only ``choices`` may use).
    Returns SI histories keyed by the program's symbols of the same quantities."""
    p = filter_parameters() if params is None else params
    live = ~np.asarray(discretes["freeze"], dtype=bool)
    x = {k: np.asarray(v, dtype=float)[live] for k, v in si.items()}
    flags = {k: np.asarray(discretes[k], dtype=bool)[live]
             for k in ("on_ground", "return_to_ground", "ground_speed_zero") if k in discretes}
    out = _live(x, flags, p, choices)
    return {k: _fill(_expand(v, live), live) for k, v in out.items()}


def _expand(v: np.ndarray, live: np.ndarray) -> np.ndarray:
    full = np.zeros(len(live))
    full[live] = v
    return full


def _live(x, flags, p, c: Choices) -> dict[str, np.ndarray]:
    """The equations over the frames that run (freeze frames removed)."""
    o: dict[str, np.ndarray] = {}
    on, rtg = flags["on_ground"], flags["return_to_ground"]
    fx, fy, fz = x["MFXWB"], x["MFYWB"], x["MFZWB"]
    ca, sa, cb, sb = x["VCSAB"], x["VSNAB"], x["VCSB"], x["VSNB"]
    fxb = np.where(on, fx, ca * cb * fx - ca * sb * fy - sa * fz)          # (3.1)
    fyb = np.where(on, fy, sb * fx + cb * fy)
    fzb = np.where(on, fz, sa * cb * fx - sa * sb * fy + ca * fz)
    if c.ground_speed_zero:
        still = on & flags.get("ground_speed_zero", np.zeros_like(on))
        fxb, fyb, fzb = (np.where(still, 0.0, f) for f in (fxb, fyb, fzb))
    o.update(UWD=G * fx, VWD=G * fy, WWD=G * fz, UBD=G * fxb, VBDM=G * fyb, WBD=G * fzb)  # (4.3)
    q, r, pr = x["VPR"], x["VHR"], x["VRR"]
    rx = p["centroid"]["R_x"]
    o["UBCD"] = o["UBD"] - (q * q + r * r) * rx                             # (5)
    o["VBCD"] = o["VBDM"] + (pr * q + x["VHRD"]) * rx
    o["WBCD"] = o["WBD"] + (pr * r - x["VPRD"]) * rx
    cth, sth, sph = x["VCSPB"], x["VSNPB"], x["VSNRB"]
    run = ~_hold(on, c.hold_frames, c.hold_at_start)
    f = {k: SecondOrder(v["tau"], v["zeta"]) for k, v in p.items() if "zeta" in v}
    tlp = f["theta_lp"].tau ** 2
    o["BPITCHDD"], o["BPITCHDM"], o["BPITCHM"] = run_where(          # (9.3)
        f["theta_lp"], (o["UBCD"] / c.g_pitch_tilt + sth) / tlp, run)
    o["BXDD"], o["BXDM"], o["BXM"] = run_where(                      # (6.3)
        f["x_hp"], o["UBCD"] - c.g_x * _previous(o["BPITCHM"]), run)
    o["MPITCHDD"], o["MPITCHDM"], o["MPITCHM"] = f["theta_hp"].run(x["VPRD"])   # 9.1
    o["MXDD"] = c.x_error_gain * o["MPITCHM"]
    o["SXDD"] = o["BXDD"] + o["MXDD"]                                         # (6.4)
    plp = f["phi_lp"].tau ** 2
    o["BROLLDD"], o["BROLLDM"], o["BROLLM"] = f["phi_lp"].run(           # (9.9)
        (-o["VBCD"] / c.g_roll_tilt + cth * sph) / plp)
    o["BYDD"], o["BYDM"], o["BYM"] = f["y_hp"].run(                      # (6.7)
        o["VBCD"] - c.g_y * cth * sph + c.phi_lp_gain * _previous(o["BROLLM"]))
    o["MROLLDD"], o["MROLLDM"], o["MROLLM"] = f["phi_hp"].run(x["VRRD"])      # 9.2
    o["MYDD"] = c.y_error_gain * o["MROLLM"]
    o["SYDD"] = o["BYDD"] + o["MYDD"]                                         # (6.8)
    o["MYAWDD"], o["MYAWDM"], o["MYAWM"] = f["psi_hp"].run(x["VHRD"])         # (9.12)
    o["BZDD"], o["BZDM"], o["BZM"] = f["z_hp"].run(o["WBCD"])                 # (6.11)
    o["SPITCHDD"] = o["MPITCHDD"] + o["BPITCHDD"]                             # (9.5)
    o["SPITCHDM"] = o["MPITCHDM"] + o["BPITCHDM"]                             # (9.6)
    o["SROLLDD"] = c.roll_hp_share * o["MROLLDD"] + o["BROLLDD"]             # (9.10)
    o["SROLLDM"] = c.roll_hp_share * o["MROLLDM"] + o["BROLLDM"]             # (9.11)
    o.update(_euler(o["SPITCHDM"], o["SROLLDM"], o["MYAWDM"], rtg, p))
    th, ph, ps = (_previous(o[n]) for n in ("MPITCHSM", "MROLLSM", "MYAWSM"))
    ct, st, cp, sp, cs, ss = np.cos(th), np.sin(th), np.cos(ph), np.sin(ph), np.cos(ps), np.sin(ps)
    o.update(SPITCHSM=st, CPITCHSM=ct, SMROLLSM=sp, CMROLLSM=cp, SMYAWSM=ss, CMYAWSM=cs)
    xs, ys, zb = o["SXDD"], o["SYDD"], o["BZDD"]
    zxy = zb if c.zb_in_xy else 0.0 * zb
    o["MXSDD"] = ct * cs * xs + (sp * st * cs - cp * ss) * ys + (cp * st * cs + sp * ss) * zxy
    o["MYSDD"] = ct * ss * xs + (sp * st * ss + cp * cs) * ys + (cp * st * ss - sp * cs) * zxy
    o["MZSDD"] = -st * xs + sp * ct * ys + cp * ct * zb                       # (7.1)-(7.3)
    lead = p["lead"]
    for ax, w in (("X", "x_wash"), ("Y", "y_wash"), ("Z", "z_wash")):        # (8.1), (12.1)
        acc, vel, pos = f[w].run(o[f"M{ax}SDD"])
        o[f"M{ax}MDD"], o[f"M{ax}DM"], o[f"M{ax}M"] = acc, vel, pos
        o[f"M{ax}C"] = pos + lead["B"] * vel + lead["A"] * acc
    for ax, dd in (("PITCH", "SPITCHDD"), ("ROLL", "SROLLDD"), ("YAW", "MYAWDD")):
        o[f"M{ax}C"] = o[f"M{ax}SM"] + lead["B"] * o[f"M{ax}MD"] + lead["A"] * o[dd]
    o["MZ"] = o["MZC"] + x["BUMPS"]
    return o


def _euler(qs, ps, rhp, rtg, p) -> dict[str, np.ndarray]:
    """(10.1) and (11.1) frame by frame: Euler rates from the body rates and the last frame's
    platform angles, washed out and integrated; return to ground zeroes rates and angles."""
    taus = (p["theta_rot"]["tau"], p["phi_rot"]["tau"], p["psi_rot"]["tau"])
    names = ("MPITCHSD", "MROLLSD", "MYAWSD", "MPITCHMD", "MROLLMD", "MYAWMD",
             "MPITCHSM", "MROLLSM", "MYAWSM")
    rows = []
    th = ph = psi = 0.0
    for q, pr, r, back in zip(*(np.asarray(x).tolist() for x in (qs, ps, rhp, rtg))):
        c, s, ct, tt = math.cos(ph), math.sin(ph), math.cos(th), math.tan(th)
        rates = (c * q - s * r,                                               # theta_i dot
                 pr + s * tt * q + c * tt * r,                                # phi_i dot
                 (s * q + c * r) / ct)                                        # psi_i dot
        if back:
            rates, th, ph, psi = (0.0, 0.0, 0.0), 0.0, 0.0, 0.0
        md = (rates[0] - th / taus[0], rates[1] - ph / taus[1], rates[2] - psi / taus[2])
        th, ph, psi = th + FRAME_S * md[0], ph + FRAME_S * md[1], psi + FRAME_S * md[2]
        rows.append(rates + md + (th, ph, psi))
    table = np.array(rows, dtype=float).reshape(len(rows), len(names))
    return {k: table[:, j].copy() for j, k in enumerate(names)}
