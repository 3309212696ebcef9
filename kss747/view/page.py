"""The page: ``assets/page.html`` with its style and scripts put inside it and the flight's data
as one JSON object, so that the file alone, opened from disk, is the whole viewer (nothing is
fetched: no network, no other file)."""
from __future__ import annotations

import html
import json
import re
from importlib import resources

from kss747 import platform as pf
from kss747 import variables as V
from kss747.frame import FRAME_S
from sigma2.text import printable

from . import channels, packing
from .flightfile import ACHIEVED_LEGS, ACHIEVED_POSE, LEGS, SavedFlight

ASSETS = ("view.css", "data.js", "base3d.js", "charts.js", "main.js")
"""The package data put inside the page (``kss747/view/assets``), in this order."""
SLOTS = ("/*STYLE*/", "/*SCRIPT*/", "{{TITLE}}", "{{DATA}}")
"""The places of ``page.html`` the page is assembled into, each there once."""


def _asset(name: str) -> str:
    return (resources.files("kss747.view") / "assets" / name).read_text(encoding="utf-8")


def _geometry() -> dict:
    """The packaged base as the page draws it (O_e, m: origin at the neutral centroid)."""
    g = pf.default_geometry()
    return {"name": g.name, "base": g.base_joints_earth.tolist(),
            "platform": g.platform_joints.tolist(), "leg_min": g.leg_min,
            "leg_max": g.leg_max, "neutral": g.neutral_lengths.tolist(),
            "leg_speed_max": g.leg_speed_max}


def _info(saved: SavedFlight, name: str) -> dict:
    meta = saved.meta
    scenario = meta.get("scenario_meta") if isinstance(meta.get("scenario_meta"), dict) else {}
    return {"file": printable(name), "scenario": printable(str(meta.get("scenario", "?"))),
            "model": printable(str(scenario.get("model", "kinematic motion"))),
            "interpreter": printable(str(meta.get("interpreter", "?"))),
            "frames": saved.frames, "frame_s": FRAME_S,
            "achieved": saved.achieved_poses is not None}


def page_data(saved: SavedFlight, name: str) -> dict:
    """Everything the page shows, as plain JSON data (``series`` packed by ``packing``)."""
    floats, words, rows = channels.series_and_charts(saved)
    limit_words, limits = channels.limits(saved)
    achieved = saved.achieved_poses is not None
    return {"info": _info(saved, name), "geometry": _geometry(), "charts": rows,
            "limits": limits, "pose": list(V.MOTION_BLOCK), "legs": list(LEGS),
            "achieved_pose": list(ACHIEVED_POSE) if achieved else None,
            "achieved_legs": list(ACHIEVED_LEGS) if achieved else None,
            "series": packing.pack(floats, words | limit_words, saved.frames)}


def page_html(saved: SavedFlight, name: str | None = None) -> str:
    """The self-contained HTML page of ``saved``, titled by ``name`` (default its path)."""
    name = saved.path if name is None else name
    pieces = re.split("(" + "|".join(map(re.escape, SLOTS)) + ")", _asset("page.html"))
    assert sorted(pieces[1::2]) == sorted(SLOTS), "page.html: each slot once"
    script = "\n".join(_asset(a) for a in ASSETS if a.endswith(".js"))
    assert "</script" not in script.lower(), "a script may not end its own element"
    data = json.dumps(page_data(saved, name), separators=(",", ":"), allow_nan=False)
    parts = {"/*STYLE*/": _asset("view.css"), "/*SCRIPT*/": script,
             "{{TITLE}}": html.escape(f"kss747 view: {printable(name)}"),
             "{{DATA}}": data.replace("<", "\\u003c")}    # no </script> or <!-- in the data
    return "".join(parts.get(p, p) if i % 2 else p for i, p in enumerate(pieces))
