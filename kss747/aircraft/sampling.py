"""From the 120 Hz model to the program's 20 Hz inputs (the sampling rule and Appendix A terms).

The sampling rule (the 1975 flight program itself ran at 20 Hz, once per 50 ms frame):
- frame 0 (t = 0) is the trimmed initial state, row 0 of the record;
- every other frame k holds the **mean of the 6 model steps of the frame that ends at t_k**
  (rows 6k-5 .. 6k, i.e. model times in (t_k - 50 ms, t_k]) of every averaged channel
  (``recorder.STATE`` and ``recorder.DERIVED``: angles, rates, body velocities, the aero and
  gear force over the weight, accelerations). A box average over the frame is what a 20 Hz
  program integrating the 120 Hz model would see; a point sample would alias the single-step
  touchdown spikes of the gear model into a frame at full height or miss them. JSBSim sums
  them itself (``recorder``); the frame means equal the means of the 120 Hz record bit for bit;
- heading, heights, speeds, gravity, controls and the weight (``recorder.POINT``) and the
  discretes are point samples at the frame's last step: on ground = weight on wheels
  (``gear/wow``), ground speed zero = on ground and ground speed < ``SPEED_ZERO`` m/s;
- the derived inputs are computed from those frame means: cos/sin of the mean angles (so
  cos^2 + sin^2 = 1 to rounding); the total force adds the weight's body components of the
  mean theta and phi to the mean force over the weight (eq. 4.2); the wind-axis force is the
  body force rotated with the mean alpha and beta; the pilot-station cues (``station``) are
  the rigid-body transform of the frame-mean c.g. specific force, rates and accelerations.

The program's input terms (Appendix A, section 4; docs/kss-system.md#variable-table):
- MFXWB, MFYWB, MFZWB: total force / gross weight (g), in wind axes off ground (eq. 3.1
  inverted: F_w = R(alpha, beta)^T F_b) and body axes on ground. The total force includes the
  weight (eqs. 4.1-4.3: F_z g/W = w' - qu + pv, zero at rest): JSBSim's ``forces/fb?-total``
  excludes gravity, so ``history`` adds the weight's body components (eq. 4.2). The program
  itself adds gravity back where it forms specific force (g sin theta via VSNPB, ...).
- UWD, VWD, WWD = MF?WB x G0 (m/s^2), the values LOOP 1 (Part 1 lines 41-47) stores: wind axes
  in the air, body axes on the ground (the program's KXU1, KYV1, KZW1 take g = 9.81 m/s^2, so
  its own UWD is 0.035 % above ours: the program's rounding, not the aircraft's).
- UBD, VBDM, WBD = F_b / m (m/s^2): Appendix A names them u'-rv, v'+ru-pw, w'-qu+pv
  (eq. 4.1/4.3). The lateral and vertical ones are exact; the longitudinal one is exactly
  u' + qw - rv: the report drops +qw "because its magnitude is small" (footnote to eq. 4.1,
  after Ref. 6), the force does not. We deliver the force, which is what the program reads.
- VCSAB..VSNRB: cos/sin of alpha (gated to 0 below 5 m/s ground speed), beta, theta; sin phi.
- VPR, VHR, VRR = q, r, p; VPRD, VHRD, VRRD = q', r', p'.
- BUMPS = 0 m: the runway-bumps routine is not modelled (JSBSim's runway is flat).
"""
from __future__ import annotations

from typing import Mapping

import numpy as np

from kss747.aircraft.model import G0, KT, weight_direction
from kss747.aircraft.recorder import FT
from kss747.aircraft.station import specific_force
from kss747.frame import FRAME_S
from kss747.scenarios import AIRCRAFT_KEYS, History

SPEED_ZERO = 0.1
"""m/s: on the ground, a ground speed below this counts as zero (VVXBP = 0); the braked model
creeps at mm/s, never exactly 0."""

_TO_SI = {"u": FT, "v": FT, "w": FT, "udot": FT, "vdot": FT, "wdot": FT, "fx_eye": FT,
          "fy_eye": FT, "fz_eye": FT, "h_agl": FT, "vt": FT, "vg": FT, "hdot": FT,
          "gravity": FT, "vcas": KT}
"""Channel -> factor from JSBSim's units to SI (the others are rad, rad/s, rad/s^2, 1, g, lb)."""
_RENAME = {"fx_eye": "fx_pilot", "fy_eye": "fy_pilot", "fz_eye": "fz_pilot",
           "weight": "weight_lb"}
"""Record channel -> History.aircraft key (fx_pilot..: JSBSim's eyepoint, not the station)."""


def wind_from_body(alpha, beta, fx, fy, fz):
    """F_w = R^T F_b with R the wind-to-body matrix of eq. 3.1 (same units in and out)."""
    ca, sa, cb, sb = np.cos(alpha), np.sin(alpha), np.cos(beta), np.sin(beta)
    return (ca * cb * fx + sb * fy + sa * cb * fz,
            -ca * sb * fx + cb * fy - sa * sb * fz,
            -sa * fx + ca * fz)


def body_from_wind(alpha, beta, fx, fy, fz):
    """F_b = R F_w, eq. 3.1 as Part 1 lines 64-136 program it."""
    ca, sa, cb, sb = np.cos(alpha), np.sin(alpha), np.cos(beta), np.sin(beta)
    return (ca * cb * fx - ca * sb * fy - sa * fz,
            sb * fx + cb * fy,
            sa * cb * fx - sa * sb * fy + ca * fz)


def si(frames: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
    """A frame record (JSBSim units) in SI, with the total force over the weight fx fy fz
    (g, weight included) and the pilot-station specific force fx_station.. (m/s^2)."""
    m = {_RENAME.get(k, k): np.asarray(v) * _TO_SI.get(k, 1.0) for k, v in frames.items()}
    weight_b = weight_direction(m["theta"], m["phi"])
    for axis, wb in zip("xyz", weight_b):
        m[f"f{axis}"] = m[f"fb{axis}"] + wb * m["gravity"] / G0
    station = specific_force([m[f"fb{a}"] * G0 for a in "xyz"], (m["p"], m["q"], m["r"]),
                             (m["pdot"], m["qdot"], m["rdot"]))
    m.update({f"f{a}_station": f for a, f in zip("xyz", station)})
    return m


def history(frames: Mapping[str, np.ndarray], meta: dict) -> History:
    """The 20 Hz ``History`` of a frame record (``Session.fly`` or ``Raw.frames``)."""
    m = si(frames)
    n = len(m["wow"])
    on_ground = m["wow"] > 0.5
    alpha, beta = m["alpha"], m["beta"]
    fb = (m["fx"], m["fy"], m["fz"])
    fw = wind_from_body(alpha, beta, *fb)
    mf = [np.where(on_ground, b, w) for b, w in zip(fb, fw)]
    inputs = {
        "MFXWB": mf[0], "MFYWB": mf[1], "MFZWB": mf[2],
        "UWD": mf[0] * G0, "VWD": mf[1] * G0, "WWD": mf[2] * G0,
        "UBD": fb[0] * G0, "VBDM": fb[1] * G0, "WBD": fb[2] * G0,
        "VCSAB": np.cos(alpha), "VSNAB": np.sin(alpha),
        "VCSB": np.cos(beta), "VSNB": np.sin(beta),
        "VCSPB": np.cos(m["theta"]), "VSNPB": np.sin(m["theta"]), "VSNRB": np.sin(m["phi"]),
        "VPR": m["q"], "VHR": m["r"], "VRR": m["p"],
        "VPRD": m["qdot"], "VHRD": m["rdot"], "VRRD": m["pdot"],
        "BUMPS": np.zeros(n),
    }
    discretes = {
        "on_ground": on_ground,
        "ground_speed_zero": on_ground & (m["vg"] < SPEED_ZERO),
        "freeze": np.zeros(n, bool),
        "return_to_ground": np.zeros(n, bool),
    }
    aircraft = {k: m[k] for k in AIRCRAFT_KEYS}
    aircraft.update({k: v for k, v in m.items() if k not in aircraft})
    return History(np.arange(n) * FRAME_S, inputs, discretes, aircraft, meta)
