"""The motion-output stage: the KSS B-747 motion base as a 6-6 Stewart platform.

The 1975 "actuator extension transformation" (report Fig. 2, block 13) turned the six
lead-compensated commands x_c, y_c, z_c, psi_c, theta_c, phi_c into servo-actuator lengths. That
code is lost; this module is our reconstruction of it, over a geometry read from a data file.

Conventions (the report's earth-fixed frame O_e X_e Y_e Z_e, section "reference frames", item 3):

- A **pose** is ``[x, y, z, psi, theta, phi]``: the displacement (m) of the motion-system centroid
  from its neutral position in O_e (x forward, y right, z down; so up is negative z) and the
  attitude (rad) of the platform, applied yaw-pitch-roll, ``R = Rz(psi) Ry(theta) Rx(phi)``, the
  matrix of the report's eqs. (7.1)-(7.3). Nose up is +theta, right wing down +phi, nose right +psi.
- **Base frame**: axes parallel to O_e (z down), origin directly below the neutral centroid in
  the plane of the lower joints (for the usual layout, the centre of the lower joint circle).
- **Platform frame**: origin at the centroid (the pose's reference point), axes fixed to the
  platform, parallel to O_e in the neutral pose.
- In the neutral pose the centroid is ``neutral_height`` m above the base-frame origin, so a base
  joint b (base frame) sits at ``b + [0, 0, neutral_height]`` in O_e, and leg i is the vector
  ``p + R q_i - b_i`` from base joint i to platform joint i.

Leg i joins base joint i to platform joint i. Legs are numbered 1..6 in reports, 0..5 in arrays.

The package: ``poses`` (pose arrays, rotations, the leg and Jacobian kernels), ``geometry`` (the
``Geometry`` record, ``symmetric_hexapod``), ``datafile`` (the geometry file format),
``kinematics`` (IK, Jacobian, FK), ``workspace`` (single-DOF limits), ``limits`` (Table 1,
``check_limits``), ``description`` (``describe``, ``format_description``) and ``figure``
(``plot_geometry``; matplotlib itself only in ``kss747.plots``). Everything public is here.
"""
from __future__ import annotations

from kss747.errors import ConvergenceError, GeometryError, PlatformError, PlotError, PoseShapeError

from .datafile import (
                           DEFAULT_GEOMETRY,
                           default_geometry,
                           geometry_from_dict,
                           load_geometry,
                           save_geometry,
)
from .description import describe, format_description
from .figure import plot_geometry
from .geometry import Geometry, symmetric_hexapod
from .kinematics import ForwardResult, forward, jacobian, leg_lengths, leg_vectors
from .limits import TABLE1, AxisLimits, LimitReport, Violation, check_limits, load_table1
from .poses import AXES, ROTATIONAL, rotation_matrices
from .workspace import SEARCH_SPAN, SingleDofLimits, neutral_velocity_limits, single_dof_limits

__all__ = [
    "AXES", "DEFAULT_GEOMETRY", "ROTATIONAL", "SEARCH_SPAN", "TABLE1", "AxisLimits",
    "ConvergenceError", "ForwardResult", "Geometry", "GeometryError", "LimitReport",
    "PlatformError", "PlotError", "PoseShapeError", "SingleDofLimits", "Violation",
    "check_limits", "default_geometry", "describe", "format_description", "forward",
    "geometry_from_dict", "jacobian", "leg_lengths", "leg_vectors", "load_geometry",
    "load_table1", "neutral_velocity_limits", "plot_geometry", "rotation_matrices",
    "save_geometry", "single_dof_limits", "symmetric_hexapod",
]
