"""The record of a flight: which JSBSim properties are kept, and the frame means JSBSim sums.

Every channel is kept in JSBSim's own units (ft, ft/s, lbf, kt, rad); ``sampling`` turns frame
means into SI. Three kinds, by when the value a <system> sees during step j was computed
(JSBSim runs its FCS, and so our systems, after Propagate and before Auxiliary, the forces and
the accelerations of the step):
- ``STATE`` (attitude, rates, body velocities): propagated in step j, i.e. row j;
- ``DERIVED`` (alpha, beta, forces, accelerations, the eyepoint acceleration): row j - 1;
- ``POINT`` (heading, heights, speeds, gravity, controls, weight on wheels, weight): not
  averaged; read at the frame's last step.
``sums_xml`` is the <system> (``Systems/kss747-recorder.xml`` of the aircraft) that sums, per
50 ms frame of ``STEPS_PER_FRAME`` steps, the rows 6k-5..6k of each STATE channel and the rows
6k-5..6k-1 of each DERIVED channel: a step counter, a channel that restarts the sums on a
frame's first step and one that adds to them on the others (a <summer> per plain channel, the
cheapest component JSBSim has). After the frame's last step ``FrameReader.frame`` reads the
sums, the DERIVED properties of row 6k and the POINT values (``READS``: 53 plain node reads,
no arithmetic in Python); ``means`` then adds the last DERIVED row (gated, over the weight)
and divides by 6 for the whole flight at once. The sums run in the order numpy sums six
floats, and numpy repeats the per-step gate and division, so the means are bit-identical to
the means of the 120 Hz record (``model.Raw.frames``; a test holds this). Nothing is read per
step: the loops themselves run inside JSBSim (``Systems/kss747-pilots.xml``).
"""
from __future__ import annotations

import itertools
from typing import Callable, Sequence

import numpy as np

STEPS_PER_FRAME = 6
"""Model steps per 50 ms frame: JSBSim runs at 120 Hz, the 1975 programs at 20 Hz."""
FT = 0.3048
"""m per ft."""
ALPHA_GATE_VG = 5.0
"""m/s: below this ground speed alpha and beta are set to 0 (near standstill they are the angles
of a vanishing air-relative velocity, i.e. noise)."""
ALPHA_GATE_FPS = ALPHA_GATE_VG / FT

STATE = {
    "phi": "attitude/phi-rad", "theta": "attitude/theta-rad",
    "p": "velocities/p-rad_sec", "q": "velocities/q-rad_sec", "r": "velocities/r-rad_sec",
    "u": "velocities/u-fps", "v": "velocities/v-fps", "w": "velocities/w-fps",
}
DERIVED = {
    "alpha": "aero/alpha-rad", "beta": "aero/beta-rad",            # gated below ALPHA_GATE_VG
    "fbx": "forces/fbx-total-lbs", "fby": "forces/fby-total-lbs",  # over inertia/weight-lbs
    "fbz": "forces/fbz-total-lbs",
    "pdot": "accelerations/pdot-rad_sec2", "qdot": "accelerations/qdot-rad_sec2",
    "rdot": "accelerations/rdot-rad_sec2",
    "udot": "accelerations/udot-ft_sec2", "vdot": "accelerations/vdot-ft_sec2",
    "wdot": "accelerations/wdot-ft_sec2",
    "fx_eye": "accelerations/a-pilot-x-ft_sec2", "fy_eye": "accelerations/a-pilot-y-ft_sec2",
    "fz_eye": "accelerations/a-pilot-z-ft_sec2",
}
POINT = {
    "psi": "attitude/psi-rad", "h_agl": "position/h-agl-ft", "vt": "velocities/vt-fps",
    "vg": "velocities/vg-fps", "vcas": "velocities/vc-kts", "hdot": "velocities/h-dot-fps",
    "gravity": "accelerations/gravity-ft_sec2",
    "elevator": "fcs/elevator-cmd-norm", "aileron": "fcs/aileron-cmd-norm",
    "rudder": "fcs/rudder-cmd-norm", "throttle": "fcs/throttle-cmd-norm[0]",
    "brake": "fcs/left-brake-cmd-norm", "flaps_deg": "fcs/flap-pos-deg",
    "pitch_trim": "fcs/pitch-trim-cmd-norm", "speedbrake": "fcs/speedbrake-cmd-norm",
    "wow": "gear/wow", "weight": "inertia/weight-lbs",
}
CHANNELS = tuple(STATE) + tuple(DERIVED) + tuple(POINT)
"""Every channel of a record (JSBSim units; fbx..fbz are F/W in g without the weight)."""
_GATED = ("alpha", "beta")
_FORCES = ("fbx", "fby", "fbz")
_GATE, _WEIGHT = "vg", "weight"
"""The POINT channels that gate alpha and beta (ground speed) and divide the forces (weight)."""
READS = (tuple(f"kss/rec/{n}" for n in tuple(STATE) + tuple(DERIVED))
         + tuple(DERIVED.values()) + tuple(POINT.values()))
"""The properties ``FrameReader.frame`` reads after a frame's last step, in order: the STATE and
DERIVED sums, the DERIVED values of that step, the POINT values."""


def _term(name: str) -> str:
    """The XML of DERIVED channel ``name``'s value in a step (gated, or over the weight)."""
    prop = f"<property>{DERIVED[name]}</property>"
    if name in _GATED:
        return (f"<product>{prop}<ge><property>{POINT[_GATE]}</property>"
                f"<value>{ALPHA_GATE_FPS!r}</value></ge></product>")
    if name in _FORCES:
        return f"<quotient>{prop}<property>{POINT[_WEIGHT]}</property></quotient>"
    return prop


def _function(name: str, body: str) -> str:
    return (f'    <fcs_function name="kss/rec/{name}">\n      <function>{body}</function>\n'
            "    </fcs_function>\n")


def _add(name: str) -> str:
    """A step of channel ``name``'s running sum: a <summer> (0 + sum + value, the order numpy
    sums in) where the value is a property, else a function of the same order."""
    acc = f"kss/rec/{name}"
    if name not in _GATED + _FORCES:
        return (f'    <summer name="{acc}">\n      <input>{acc}</input>\n'
                f"      <input>{STATE.get(name, DERIVED.get(name))}</input>\n    </summer>\n")
    return _function(name, f"<sum><property>{acc}</property>{_term(name)}</sum>")


def sums_xml() -> str:
    """The recorder <system>: a step counter modulo ``STEPS_PER_FRAME`` and one running sum
    per channel, restarted by the frame's first step (``FrameReader`` starts the count)."""
    last = STEPS_PER_FRAME - 1
    head = ('<?xml version="1.0"?>\n<!-- Generated by kss747.aircraft.variant from '
            "kss747.aircraft.recorder (do not edit): the per-frame sums of the record. -->\n"
            '<system name="kss747-recorder">\n  <channel name="kss-record" execute="kss/on">\n'
            + _function("phase", f"<ifthen><ge><property>kss/rec/phase</property><value>{last}"
                        "</value></ge><value>0</value><sum><property>kss/rec/phase</property>"
                        "<value>1</value></sum></ifthen>")
            + _function("first", "<eq><property>kss/rec/phase</property><value>0</value></eq>")
            + "  </channel>\n")
    first = "".join(_function(n, f"<property>{p}</property>") for n, p in STATE.items())
    first += "".join(_function(n, "<value>0</value>") for n in DERIVED)
    rest = "".join(_add(n) for n in tuple(STATE) + tuple(DERIVED))
    return (head + '  <channel name="kss-record-first" execute="kss/rec/first">\n' + first
            + '  </channel>\n  <channel name="kss-record-rest" execute="kss/rec/phase">\n'
            + rest + "  </channel>\n</system>\n")


def _now(get: Callable[[str], float], name: str) -> float:
    """DERIVED channel ``name`` of the step just run, computed as the recorder does."""
    value = get(DERIVED[name])
    if name in _GATED:
        return value * float(get(POINT[_GATE]) >= ALPHA_GATE_FPS)
    if name in _FORCES:
        return value / get(POINT[_WEIGHT])
    return value


def row(get: Callable[[str], float]) -> dict[str, float]:
    """Every channel of the state after the step just run (``get``: property -> value)."""
    out = {n: get(p) for n, p in STATE.items()}
    out.update({n: _now(get, n) for n in DERIVED})
    out.update({n: get(p) for n, p in POINT.items()})
    return out


class FrameReader:
    """Reads a frame after its last step (``READS``, through property nodes looked up once) and
    starts the recorder's step count, so that the next step is a frame's first."""

    def __init__(self, fdm) -> None:
        pm = fdm.get_property_manager()
        self._nodes = [pm.get_node(p) for p in READS]
        self._get = type(self._nodes[0]).get_double_value   # unbound: map calls it directly
        fdm["kss/rec/phase"] = STEPS_PER_FRAME - 1

    def frame(self) -> list[float]:
        """The values of ``READS`` now."""
        return list(map(self._get, self._nodes))


def means(frames: Sequence[Sequence[float]]) -> dict[str, np.ndarray]:
    """``FrameReader.frame`` of each frame -> channel -> its frame means (POINT channels: the
    last step's), as ``model.Raw.frames`` forms them from the 120 Hz record."""
    table = np.fromiter(itertools.chain.from_iterable(frames), float,
                        len(frames) * len(READS)).reshape(len(frames), len(READS))
    ns, nd = len(STATE), len(DERIVED)
    point = {name: table[:, ns + 2 * nd + i] for i, name in enumerate(POINT)}
    out = {name: table[:, i] / STEPS_PER_FRAME for i, name in enumerate(STATE)}
    for i, name in enumerate(DERIVED):
        now = table[:, ns + nd + i]
        if name in _GATED:
            now = now * (point[_GATE] >= ALPHA_GATE_FPS)
        elif name in _FORCES:
            now = now / point[_WEIGHT]
        out[name] = (table[:, ns + i] + now) / STEPS_PER_FRAME
    out.update((name, x.copy()) for name, x in point.items())
    return out
