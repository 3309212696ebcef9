"""The scripted pilots: control loops that run inside JSBSim, as a 1975 crew would fly.

The loops are JSBSim system channels (``data/B747-kss/Systems/kss747-pilots.xml``, loaded with
the aircraft), executed in JSBSim's FCS before the aircraft's own flight_control once per
1/120 s step; ``engage`` sets their references (the trimmed state) and switches after the
trim, and no Python runs per step. Signs are JSBSim's: positive elevator command is trailing
edge down (nose down), positive aileron rolls right, positive rudder yaws left; ``do_trim``
sets the pitch trim and the throttles, so every loop adds to a trimmed aircraft and holds its
reference when the errors are zero. Gains per rad, per m, per m/s; integrals rectangular at
the model step, clamped (anti wind-up), and run only while their loop runs.

- ``pitch``: elevator = -4 (theta_c - theta) + 4 q, clipped to +-1. Proportional attitude
  hold with rate damping: 4 per rad (0.07 per deg) moves the elevator by a few degrees for a
  degree of error; q damps the short period and the flare.
- ``climb``: theta_c = theta_trim + 0.02 e + 0.004 integral(e), e = hdot_c - hdot (m/s),
  the integral within +-25 m (+-0.1 rad). A gentle pitch-for-vertical-speed loop: 1 m/s of
  error asks for 1.1 deg of pitch.
- ``altitude``: hdot_c = 0.1 /s x height error, within +-5 m/s (a 10 s height time constant).
- ``bank``: aileron = 3 (phi_c - phi) + 0.3 integral - p, the integral running only within
  2 deg of the command and within +-0.67 rad s: holds the steady-turn aileron without
  overshoot; p damps the roll.
- ``coordinate``: rudder = -(3 beta + integral(beta)), the integral within +-0.3: a
  turn-coordinator driving sideslip to zero (beta > 0 is wind from the right).
- ``heading`` (on the ground): rudder and nose-wheel steering = -4 (psi_c - psi) + 2 r on
  the runway heading.
- ``speed`` (autothrottle; the turn and the approach only, where there are no gusts):
  throttle = trim + 0.1 e + 0.02 integral(e), e = v_c - v (calibrated, m/s), the integral
  within +-20 m (+-0.4 throttle).

**In turbulence the thrust is set** (the throttles stay at the trim value, standard deviation
0, as a crew rides moderate turbulence: attitude held, thrust set, no chasing of the airspeed
needle); wings are held level, sideslip at zero, and the height by the altitude and climb
loops. The previous autothrottle on the unfiltered airspeed, gust included, swung the
throttles 0..1 (std 0.31).
"""
from __future__ import annotations

import functools
import re
import xml.etree.ElementTree as ET
from typing import Mapping

from kss747.aircraft import variant
from kss747.aircraft.model import KT
from kss747.aircraft.recorder import FT

LOOPS = ("bank", "coordinate", "heading", "altitude", "climb", "pitch", "speed", "turn")
"""The loop switches (``kss/use/<loop>``) a script may set; ``turn`` is the turn's bank ramp."""
SCRIPTS = ("roll", "takeoff", "touchdown")
"""The scripts with their own channel (``kss/scn/<name>``), which switch loops themselves."""
SENSES = ("t", "h", "hdot", "v")
"""The senses ``kss/<sense>`` (time since engage, s; c.g. height above ground, m; its rate,
m/s; calibrated airspeed, m/s), each computed in its own channel (``kss/sense/<sense>``) only
where a channel that can run reads it (``senses``): the height alone asks JSBSim for the
terrain under the aircraft, the cost of a gear unit's contact test."""
XML = variant.DATA / variant.NAME / "Systems" / "kss747-pilots.xml"
GEAR_TOUCH_M = 5.6
"""m: the flare's zero height, about the c.g. height at which the main bogeys touch in the flare
attitude (``kss/ref/gear-touch``)."""


@functools.cache
def _channels() -> tuple[tuple[str, frozenset[str], frozenset[str]], ...]:
    """Each pilot channel but the senses': (execute property, properties it writes, senses it
    reads)."""
    read = re.compile(r"\bkss/(" + "|".join(SENSES) + r")(?![\w/-])")
    out = []
    for channel in ET.parse(XML).getroot().iter("channel"):
        execute = channel.get("execute")
        if execute.startswith("kss/sense/"):
            continue
        writes = {c.get("name") for c in channel}
        writes |= {o.text.strip() for o in channel.iter("output")}
        reads = read.findall(" ".join(channel.itertext()))
        out.append((execute, frozenset(writes), frozenset(reads)))
    return tuple(out)


def senses(switches: set[str]) -> set[str]:
    """The senses read by the channels that can run once ``switches`` (``kss/scn/<script>``,
    ``kss/use/<loop>``) are on: those channels, and every channel whose execute property one
    of them writes (a script switches loops on), read no others."""
    on, needed, seen = set(switches), set(), set()
    while True:
        new = [c for c in _channels() if c[0] in on and c not in seen]
        if not new:
            return needed
        for execute, writes, reads in new:
            seen.add((execute, writes, reads))
            on |= writes
            needed |= reads


def engage(fdm, s0: Mapping[str, float], script: str | None = None,
           loops: tuple[str, ...] = ()) -> None:
    """Switch the pilots on after the trim: references from the trimmed state ``s0``
    (``recorder.row``, JSBSim units), time zero now, ``script``'s channel, ``loops`` and the
    senses they read on."""
    fdm["kss/ref/theta"] = s0["theta"]
    fdm["kss/ref/h"] = s0["h_agl"] * FT
    fdm["kss/ref/hdot"] = s0["hdot"] * FT
    fdm["kss/ref/v"] = s0["vcas"] * KT
    fdm["kss/ref/throttle"] = s0["throttle"]
    fdm["kss/ref/gear-touch"] = GEAR_TOUCH_M
    fdm["kss/t0"] = fdm["simulation/sim-time-sec"]
    switches = {f"kss/use/{loop}" for loop in loops}
    if script is not None:
        switches.add(f"kss/scn/{script}")
    for switch in sorted(switches):
        fdm[switch] = 1.0
    for sense in senses(switches):
        fdm[f"kss/sense/{sense}"] = 1.0
    fdm["kss/on"] = 1.0
