"""The ``kss747 fly`` summary (``format_summary``)."""
from __future__ import annotations

import math

import numpy as np

from kss747 import scenario_params
from kss747 import variables as V
from kss747.frame import FRAME_S
from kss747.platform import default_geometry
from kss747.sweep import stroke_used
from sigma2.timing import DEFAULT_TIMING

ENGINES = {"reference": "reference interpreter", "fast": "fast interpreter",
           "translated": "fast interpreter, then translated (sigma2.tiers)"}
"""How the summary names ``Flight.interpreter``."""


def format_summary(flight) -> str:
    """The ``kss747 fly`` summary: scenario, frames, peak commands in SI, leg stroke used, limit
    violations, saturated frames, modelled CPU time per frame per program."""
    g = default_geometry()
    source = flight.meta.get("model") or ("scenario file" if "file" in flight.meta
                                          else "kinematic motion, kss747.scenarios")
    lines = [f"kss747 fly: scenario {flight.scenario} ({source})"]
    params = scenario_params.recorded(flight.meta)
    if params:
        lines.append(f"parameters      : {scenario_params.assigned(params)}")
    if "trim" in flight.meta:
        lines.append(f"trim            : {flight.meta['trim']}")
    lines.append(f"frames          : {flight.frames} x 50 ms = {flight.frames * FRAME_S:g} s, "
                 f"{ENGINES[flight.interpreter]}")
    peaks = []
    for s in V.COMMANDS:
        x = flight.si[s]
        k = int(np.argmax(np.abs(x)))
        deg = V.variable(s).unit == "rad"
        value = math.degrees(x[k]) if deg else x[k]
        peaks.append(f"{s} {value:+.3f} {'deg' if deg else 'm'} at {flight.t[k]:.2f} s")
    lines.append("peak commands   : " + "\n                  ".join(peaks))
    achieved = flight.achieved
    lines.append(f"leg stroke used : achieved {stroke_used(achieved.legs, g):.1f} % of the way "
                 f"from neutral to a stroke end (legs {achieved.legs.min():.3f} .. "
                 f"{achieved.legs.max():.3f} m, stroke {g.leg_min:.3f} .. {g.leg_max:.3f} m)")
    lines.append(f"                  commanded {stroke_used(flight.legs, g):.1f} % (legs "
                 f"{flight.legs.min():.3f} .. {flight.legs.max():.3f} m, the float transform "
                 "of the commands)")
    acted = achieved.limited_frames()
    lines.append("limiting        : " + ("none acted (MOTOUT: soft stop, leg speed; the base: "
                                        "velocity, acceleration, end stop)" if not acted else
                                        "; ".join(f"{name} {len(f)} frame(s) from "
                                                  f"{flight.t[f[0]]:.2f} s"
                                                  for name, f in acted.items())))
    v = flight.limits.violations
    if v:
        lines.append(f"command limits  : {len(v)} violation(s) in "
                     f"{int(np.sum(flight.limits.status == 'over'))} frame(s); first: "
                     f"{v[0].display().strip()}")
    else:
        lines.append("command limits  : none exceeded (stroke, leg speed, Table 1 axes)")
    sat = flight.saturated_frames()
    lines.append("saturated       : " + ("none" if not sat else "; ".join(
        f"{s} {len(f)} frame(s) from frame {f[0]}" for s, f in sat.items())))
    per = flight.range_us()
    total = per.sum(axis=1)
    parts = ", ".join(f"{name} {per[:, i].mean() / 1000:.2f}"
                      for i, name in enumerate(flight.range_names) if per[:, i].any())
    lines.append(f"CPU time/frame  : mean {total.mean() / 1000:.2f} ms, max "
                 f"{total.max() / 1000:.2f} ms ({parts} ms)")
    lines.append(f"                  {DEFAULT_TIMING.describe()}")
    return "\n".join(lines)
