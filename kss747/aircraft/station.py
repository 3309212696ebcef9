"""The cues at the program's pilot station: the rigid-body specific force R_x ahead of the c.g.

The 1975 program forms the specific force at the motion centroid, ``CENTROID_X`` (R_x, KUBC x
10 in Appendix A) ahead of the c.g. on the body x axis, from the c.g. terms (eqs. 5.2-5.4,
Part 1 lines 423-460: UBCD = UBD - (q^2 + r^2) R_x, VBCD = VBDM + (p q + r') R_x,
WBCD = WBD + (p r - q') R_x). ``specific_force`` is that rigid-body transform,
f_s = f_cg + w' x R + w x (w x R) with R = (R_x, 0, 0), applied to the aircraft's own c.g.
specific force: the point the simulator's cab is driven to reproduce. JSBSim's eyepoint
(``accelerations/a-pilot-*``, 4.17 m above and 0.53 m left of the c.g.) is another point.
"""
from __future__ import annotations

import numpy as np

from kss747.kinematics import CENTROID_X


def specific_force(f_cg, rates, rates_dot, arm_x: float = CENTROID_X):
    """(fx, fy, fz) m/s^2 at ``arm_x`` m ahead of the c.g. on the body x axis, from the c.g.
    specific force ``f_cg`` (m/s^2, body axes), ``rates`` (p, q, r; rad/s) and ``rates_dot``
    (p', q', r'; rad/s^2); arrays or floats."""
    fx, fy, fz = (np.asarray(f, float) for f in f_cg)
    p, q, r = (np.asarray(w, float) for w in rates)
    _, qd, rd = (np.asarray(w, float) for w in rates_dot)
    return (fx - (q * q + r * r) * arm_x,
            fy + (p * q + rd) * arm_x,
            fz + (p * r - qd) * arm_x)
