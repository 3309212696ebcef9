"""The motion-base figure of ``kss747 platform --plot``: which poses are drawn and how they are
labelled (the drawing itself is ``kss747.plots``)."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from kss747 import plots

from .datafile import geometry_or_default
from .geometry import Geometry
from .poses import AXES, ROTATIONAL, rotation_matrices, unit_pose
from .workspace import legs_at_end, single_dof_limits

AXIS_VIEW = ("side", "rear", "side", "top", "side", "rear")
"""The view that shows each axis's motion."""


def _pose(g: Geometry, pose: np.ndarray, binding: frozenset = frozenset()) -> plots.BasePose:
    r = rotation_matrices(pose[3], pose[4], pose[5])[0]
    return plots.BasePose(g.base_joints_earth, pose[:3] + g.platform_joints @ r.T, pose[:3],
                          r[:, 0], binding)


def plot_geometry(path: str | Path | None, geometry: Geometry | None = None, *,
                  write: plots.Write | None = None):
    """The base and platform in the neutral pose (side, rear and top views) and at each of the
    12 single-DOF stroke limits (each in the view that shows its axis): the Figure, written to
    the image file ``path`` exactly if given (format from its suffix, PNG if none; by ``write``
    if given, e.g. a command's ``OutputSet.write``). Raises PlotError, leaving no file, on
    failure."""
    if path is not None and write is None:
        plots.check_plot(path)
    elif path is not None:
        plots.figure_format(path)
    g = geometry_or_default(geometry)
    sd = single_dof_limits(g)
    neutral = _pose(g, np.zeros(6))
    panels = [plots.BasePanel(f"neutral, {v} view", v, neutral) for v in plots.VIEWS]
    for k, name in enumerate(AXES):
        for side, value, end in (("min", sd.lower[k], sd.lower_end[k]),
                                 ("max", sd.upper[k], sd.upper_end[k])):
            if not math.isfinite(value):
                panels.append(plots.BasePanel(f"{name} {side}: unbounded", AXIS_VIEW[k], neutral))
                continue
            shown = f"{math.degrees(value):+.1f} deg" if ROTATIONAL[k] else f"{value:+.3f} m"
            legs = legs_at_end(g, k, value, str(end))
            which = ("all legs" if legs.size == 6 else ("leg " if legs.size == 1 else "legs ")
                     + ",".join(str(i + 1) for i in legs))
            pose = _pose(g, unit_pose(k, value), frozenset(legs.tolist()))
            panels.append(plots.BasePanel(f"{name} {side}: {shown} ({which} at {end})",
                                          AXIS_VIEW[k], pose, neutral))
    return plots.plot_base_panels(
        path, panels, f"{g.name or 'motion base'}: neutral and single-DOF stroke limits. Grey: "
        "base joints and the neutral pose; blue: platform and legs; red: legs at a stroke end; "
        "black: centroid and platform x axis", write=write)
