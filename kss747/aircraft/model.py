"""Our JSBSim 747 at 120 Hz: load it quietly, load it up, trim it, fly it, record it.

``Session`` loads ``variant.NAME`` from our package (``kss747/aircraft/data``, JSBSim's aircraft
path; the engines from the ``jsbsim`` package's own data); nothing reaches the network. The
start-up banner is printed by the C++ library on the process's stdout (file descriptor 1, and
through ``sys.stdout``) even at debug level 0, so ``_quiet`` points both at ``/dev/null`` around
construction and model loading. ``start`` sets the ballast of a ``loading.Loading``, the ICs,
trims and settles; the pilots (``pilots.engage``) then run inside JSBSim.

``Session.fly`` returns the frame record, summed inside JSBSim and read once a frame
(``recorder``); ``Session.fly_raw`` the 120 Hz record (``Raw``: row 0 the trimmed initial state,
row i the state after i steps, time i/120 s), whose ``Raw.frames`` is the same frame record
bit for bit. Both keep JSBSim's units (``recorder``); ``sampling`` forms SI, the total force
(weight included) and the program's inputs.
"""
from __future__ import annotations

import contextlib
import os
import sys
from dataclasses import dataclass
from typing import Iterator, Mapping

import jsbsim
import numpy as np

from kss747.aircraft import loading, recorder, variant
from kss747.aircraft.plans import Trim
from kss747.aircraft.progress import Progress
from kss747.aircraft.recorder import CHANNELS, STEPS_PER_FRAME
from kss747.errors import AircraftError

MODEL = f"{variant.NAME} (JSBSim's aircraft/B747, our loadings and systems)"
"""The JSBSim aircraft flown (``kss747.aircraft.variant``)."""
DT = 1.0 / 120.0
"""s: one model step."""
KT = 1852.0 / 3600.0
"""m/s per knot."""
G0 = 9.80665
"""m/s^2: standard gravity; JSBSim's weight is mass x G0, so F/W x G0 = F/m."""
PROGRESS_FRAMES = 200
"""Frames (10 s of flight) between two calls of a flight's progress callback."""


def weight_direction(theta, phi):
    """W_b / W, the weight's body-axis components per unit weight (eq. 4.2; Euler angles rad)."""
    return (-np.sin(theta), np.cos(theta) * np.sin(phi), np.cos(theta) * np.cos(phi))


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


@dataclass
class Raw:
    """The 120 Hz record of one flight: ``data[channel][i]`` after step i (row 0: the trimmed
    state), every ``recorder.CHANNELS`` in JSBSim units."""

    data: dict[str, np.ndarray]
    trim: dict[str, float]                  # the trimmed state at t = 0, SI

    @property
    def steps(self) -> int:
        return len(self.data["wow"]) - 1

    def frames(self) -> dict[str, np.ndarray]:
        """The sampling rule on the record: row 0, then per frame k the mean of rows 6k-5..6k
        of every STATE and DERIVED channel and row 6k of every POINT channel."""
        if self.steps % STEPS_PER_FRAME:
            raise AircraftError(f"{self.steps} model steps are not whole frames of "
                                f"{STEPS_PER_FRAME}")
        out = {}
        for name, x in self.data.items():
            if name in recorder.POINT:
                out[name] = x[::STEPS_PER_FRAME].copy()
            else:
                body = x[1:].reshape(-1, STEPS_PER_FRAME).mean(axis=1)
                out[name] = np.concatenate([x[:1], body])
        return out


class Session:
    """One JSBSim session of ``variant.NAME`` (load, loading, ICs, trim, engage, step)."""

    def __init__(self, seed: int = 0) -> None:
        root = jsbsim.get_default_root_dir()
        with _quiet():
            fdm = jsbsim.FGFDMExec(None)
            fdm.set_debug_level(0)
            fdm.set_aircraft_path(str(variant.DATA))
            fdm.set_engine_path(os.path.join(root, "engine"))
            fdm.set_systems_path(os.path.join(root, "systems"))
            if not fdm.load_model(variant.NAME):
                raise AircraftError(f"JSBSim could not load {variant.NAME} from "
                                    f"{variant.DATA} (engines from {root})")
        fdm.set_dt(DT)
        fdm["simulation/randomseed"] = seed
        self.fdm = fdm
        self._get = fdm.get_property_value

    def start(self, trim: Trim, load: loading.Loading,
              settings: Mapping[str, float] | None = None) -> dict[str, float]:
        """Set the ballast, apply the ICs, start every engine, trim, settle; ``settings`` (e.g.
        turbulence) come after. Returns the state (``recorder.row``, JSBSim units)."""
        fdm = self.fdm
        for i, lb in enumerate(load.ballast()):
            fdm[f"inertia/pointmass-weight-lbs[{i}]"] = lb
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
        return recorder.row(self._get)

    def mass(self) -> dict[str, float]:
        """The mass properties now: gross weight (lb), c.g. (in), inertia (slug ft^2)."""
        keys = ("weight-lbs", "cg-x-in", "cg-y-in", "cg-z-in", "ixx-slugs_ft2",
                "iyy-slugs_ft2", "izz-slugs_ft2", "ixz-slugs_ft2")
        return {k: self._get(f"inertia/{k}") for k in keys}

    def _step(self, i: int) -> None:
        if not self.fdm.run():
            raise AircraftError(f"JSBSim stopped at t = {i * DT:.3f} s")

    def fly(self, frames: int, progress: Progress | None = None) -> dict[str, np.ndarray]:
        """Fly ``frames`` 50 ms frames (the engaged pilots act inside JSBSim): the frame
        record by the sampling rule (``Raw.frames``), summed inside JSBSim and read once a
        frame. Frame 0 is the state now."""
        reader = recorder.FrameReader(self.fdm)
        first = recorder.row(self._get)
        reads = []
        run = self.fdm.run
        for k in range(frames):
            if not (run() and run() and run() and run() and run() and run()):
                raise AircraftError(f"JSBSim stopped in the frame ending at "
                                    f"t = {(k + 1) * STEPS_PER_FRAME * DT:.3f} s")
            reads.append(reader.frame())
            if progress is not None and ((k + 1) % PROGRESS_FRAMES == 0 or k + 1 == frames):
                progress(k + 1, frames)
        means = recorder.means(reads)
        return {n: np.concatenate([[first[n]], means[n]]) for n in CHANNELS}

    def fly_raw(self, frames: int) -> dict[str, np.ndarray]:
        """As ``fly``, every step recorded (``Raw.data``): one Python read per channel and
        step, about three times slower; for the tests and the 120 Hz figures."""
        rows = [recorder.row(self._get)]
        for i in range(frames * STEPS_PER_FRAME):
            self._step(i)
            rows.append(recorder.row(self._get))
        return {n: np.array([r[n] for r in rows]) for n in CHANNELS}
