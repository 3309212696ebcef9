"""JSBSim's Boeing 747 at 120 Hz: load it quietly, trim it, fly it, record its raw channels.

``jsbsim.FGFDMExec(None)`` reads the model from the ``jsbsim`` package's own data
(``aircraft/B747/B747.xml``); nothing reaches the network. The start-up banner is printed by the
C++ library on the process's stdout (file descriptor 1, and through ``sys.stdout``) even at debug
level 0, so ``_quiet`` points both at ``/dev/null`` around construction and model loading.

A ``Raw`` record holds one row per 1/120 s model step; row 0 is the trimmed initial state, row
i is the state after i steps (time i/120 s). Units are SI (m, m/s, m/s^2, rad, rad/s, rad/s^2)
except the forces, which are kept as F/W in g: the report's TOTAL force, weight included
(eqs. 4.1-4.3: F_b g/W = u' - rv, ...; at rest on the ground F/W = 0), i.e. JSBSim's body-axis
force without gravity (``forces/fb?-total-lbs``) plus the weight's body components
(eq. 4.2: W_b/W = (-sin theta, cos theta sin phi, cos theta cos phi) x g_local/G0), divided by
``inertia/weight-lbs`` = mass x standard gravity.
"""
from __future__ import annotations

import contextlib
import os
import sys
from dataclasses import dataclass
from typing import Callable, Iterator, Mapping

import jsbsim
import numpy as np

from kss747.errors import Kss747Error

MODEL = "B747"
"""The JSBSim aircraft flown (``aircraft/B747/B747.xml`` of the jsbsim package)."""
STEPS_PER_FRAME = 6
"""Model steps per 50 ms frame: JSBSim runs at 120 Hz, the 1975 programs at 20 Hz."""
DT = 1.0 / 120.0
"""s: one model step."""
FT = 0.3048
"""m per ft."""
KT = 1852.0 / 3600.0
"""m/s per knot."""
G0 = 9.80665
"""m/s^2: standard gravity; JSBSim's weight is mass x G0, so F/W x G0 = F/m."""
ALPHA_GATE_VG = 5.0
"""m/s: below this ground speed alpha and beta are set to 0 (near standstill they are the angles
of a vanishing air-relative velocity, i.e. noise)."""

# raw channel -> (JSBSim property, factor to SI); forces are divided by the weight separately.
_CHANNELS: dict[str, tuple[str, float]] = {
    "alpha": ("aero/alpha-rad", 1.0), "beta": ("aero/beta-rad", 1.0),
    "phi": ("attitude/phi-rad", 1.0), "theta": ("attitude/theta-rad", 1.0),
    "psi": ("attitude/psi-rad", 1.0),
    "p": ("velocities/p-rad_sec", 1.0), "q": ("velocities/q-rad_sec", 1.0),
    "r": ("velocities/r-rad_sec", 1.0),
    "pdot": ("accelerations/pdot-rad_sec2", 1.0), "qdot": ("accelerations/qdot-rad_sec2", 1.0),
    "rdot": ("accelerations/rdot-rad_sec2", 1.0),
    "u": ("velocities/u-fps", FT), "v": ("velocities/v-fps", FT), "w": ("velocities/w-fps", FT),
    "udot": ("accelerations/udot-ft_sec2", FT), "vdot": ("accelerations/vdot-ft_sec2", FT),
    "wdot": ("accelerations/wdot-ft_sec2", FT),
    "fx_pilot": ("accelerations/a-pilot-x-ft_sec2", FT),
    "fy_pilot": ("accelerations/a-pilot-y-ft_sec2", FT),
    "fz_pilot": ("accelerations/a-pilot-z-ft_sec2", FT),
    "gravity": ("accelerations/gravity-ft_sec2", FT),
    "h_agl": ("position/h-agl-ft", FT), "vt": ("velocities/vt-fps", FT),
    "vg": ("velocities/vg-fps", FT), "vcas": ("velocities/vc-kts", KT),
    "hdot": ("velocities/h-dot-fps", FT),
    "elevator": ("fcs/elevator-cmd-norm", 1.0), "aileron": ("fcs/aileron-cmd-norm", 1.0),
    "rudder": ("fcs/rudder-cmd-norm", 1.0), "throttle": ("fcs/throttle-cmd-norm[0]", 1.0),
    "brake": ("fcs/left-brake-cmd-norm", 1.0), "flaps_deg": ("fcs/flap-pos-deg", 1.0),
    "pitch_trim": ("fcs/pitch-trim-cmd-norm", 1.0),
}
_FORCES = {"fx": "forces/fbx-total-lbs", "fy": "forces/fby-total-lbs",
           "fz": "forces/fbz-total-lbs"}


def weight_direction(theta: float, phi: float) -> tuple[float, float, float]:
    """W_b / W, the weight's body-axis components per unit weight (eq. 4.2; Euler angles rad)."""
    return (-np.sin(theta), np.cos(theta) * np.sin(phi), np.cos(theta) * np.cos(phi))


RAW_CHANNELS = tuple(_CHANNELS) + tuple(_FORCES) + ("wow",)
"""Every channel of a ``Raw`` record: the properties above, fx fy fz (total F/W, body axes, g)
and wow."""


class AircraftError(Kss747Error):
    """The flight model could not be loaded, trimmed or flown as asked."""


@contextlib.contextmanager
def _quiet() -> Iterator[None]:
    """Silence JSBSim's banner and trim reports, printed whatever the debug level, for the
    block: file descriptor 1 (the C library's stdout) points at /dev/null, and so does
    ``sys.stdout`` (the module writes its C++ stream through it: under click's CliRunner, or
    any ``sys.stdout`` that is not fd 1, the banner reached the captured output)."""
    sys.stdout.flush()
    saved = os.dup(1)
    null = os.open(os.devnull, os.O_WRONLY)
    try:
        with open(os.devnull, "w") as sink, contextlib.redirect_stdout(sink):
            os.dup2(null, 1)
            yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)
        os.close(null)


@dataclass(frozen=True)
class Trim:
    """An initial condition: ``ic/...`` properties, controls set before trimming, trim mode.

    ``mode`` is JSBSim's trim type (1 = full longitudinal, 2 = ground, 5 = turn) or None for no
    trim (the state of the ICs as given).
    """

    ic: Mapping[str, float]
    controls: Mapping[str, float]
    mode: int | None
    settle_s: float = 0.0                   # s flown with the trim controls before t = 0

    def describe(self) -> str:
        ic = ", ".join(f"{k.removeprefix('ic/')}={v:g}" for k, v in self.ic.items())
        ctl = ", ".join(f"{k.removeprefix('fcs/')}={v:g}" for k, v in self.controls.items())
        how = "untrimmed" if self.mode is None else f"do_trim({self.mode})"
        return f"{ic}; {ctl}; {how}"


@dataclass
class Raw:
    """The 120 Hz record of one flight: ``data[channel][i]`` at time ``i * DT``."""

    data: dict[str, np.ndarray]
    trim: dict[str, float]                  # the trimmed controls and state at t = 0

    @property
    def steps(self) -> int:
        return len(self.data["wow"]) - 1


Pilot = Callable[[float, Mapping[str, float]], Mapping[str, float]]
"""A pilot: (t in s, the current state by raw channel) -> fcs/... properties to set."""


class Flight:
    """One JSBSim session of the B747 (load, ICs, trim, step, record)."""

    def __init__(self, seed: int = 0) -> None:
        root = jsbsim.get_default_root_dir()
        with _quiet():
            fdm = jsbsim.FGFDMExec(None)
            fdm.set_debug_level(0)
            if not fdm.load_model(MODEL):
                raise AircraftError(f"JSBSim could not load {MODEL} from {root}")
        fdm.set_dt(DT)
        fdm["simulation/randomseed"] = seed
        self.fdm = fdm

    def start(self, trim: Trim, settings: Mapping[str, float] | None = None) -> dict[str, float]:
        """Apply the ICs, start every engine, trim; ``settings`` (e.g. turbulence) come after."""
        fdm = self.fdm
        for name, value in trim.ic.items():
            fdm[name] = value
        for name, value in trim.controls.items():
            fdm[name] = value
        if not fdm.run_ic():
            raise AircraftError(f"JSBSim refused the initial condition {dict(trim.ic)}")
        fdm["propulsion/set-running"] = -1
        if trim.mode is not None:
            try:
                with _quiet():
                    fdm.do_trim(trim.mode)
            except jsbsim.TrimFailureError as exc:
                raise AircraftError(f"trim failed at {trim.describe()}: {exc}") from exc
        for _ in range(int(round(trim.settle_s / DT))):
            fdm.run()
        for name, value in (settings or {}).items():
            fdm[name] = value
        return self.state()

    def state(self) -> dict[str, float]:
        fdm = self.fdm
        s = {k: fdm[prop] * f for k, (prop, f) in _CHANNELS.items()}
        weight = fdm["inertia/weight-lbs"]
        for k, weight_b in zip(_FORCES, weight_direction(s["theta"], s["phi"])):
            s[k] = fdm[_FORCES[k]] / weight + weight_b * s["gravity"] / G0
        s["wow"] = float(fdm["gear/wow"])
        if s["vg"] < ALPHA_GATE_VG:
            s["alpha"] = s["beta"] = 0.0
        return s

    def fly(self, frames: int, pilot: Pilot) -> Raw:
        """Fly ``frames`` 50 ms frames, the pilot acting before every model step."""
        fdm = self.fdm
        s = self.state()
        trim = {k: s[k] for k in ("elevator", "aileron", "rudder", "throttle", "pitch_trim",
                                  "alpha", "theta", "vcas", "h_agl")}
        rows = [s]
        for i in range(frames * STEPS_PER_FRAME):
            for name, value in pilot(i * DT, s).items():
                fdm[name] = value
            if not fdm.run():
                raise AircraftError(f"JSBSim stopped at t = {i * DT:.3f} s")
            s = self.state()
            rows.append(s)
        return Raw({k: np.array([row[k] for row in rows]) for k in RAW_CHANNELS}, trim)
