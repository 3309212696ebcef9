"""One flight of MAINMN1 + MAINMN2 as data (``Flight``, what ``kss747.harness.fly`` returns and
every report reads), the cab motion its recorded words give, and its columns with units (what
``kss747.flight_files`` saves)."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np

from kss747 import achieved as ach
from kss747 import channels, checks, flight_plots, notebook
from kss747 import platform as pf
from kss747 import variables as V
from kss747.frame import FRAME_S
from kss747.scenarios import AIRCRAFT_KEYS, History
from sigma2.timing import DEFAULT_TIMING, TimingModel


@notebook.summarised(notebook.flight_summary)
@dataclass(frozen=True, eq=False)
class Flight:
    """One flight of MAINMN1 + MAINMN2, every frame as data (SI unless named words).

    t          (F,) s, frame k at k * 0.05 s (values are read at the frame's end)
    words      {symbol: uint16[F]} every output and state of ``kss747.variables`` at frame end
    si         {symbol: float64[F]} the same in SI (``variables.to_si``)
    inputs_si  {symbol: float64[F]} the scenario's inputs (``History.si``, before quantisation)
    input_words (addresses int[n], uint16[F, n]): exactly what was written before each frame
    discretes  {name: bool[F]} the scenario's discrete inputs
    legs       (F, 6) m, actuator lengths of ``poses``: the motion output block [MXC, MYC, MZ,
               MYAWC, MPITCHC, MROLLC], heave MZ = MZC + BUMPS (``variables.MOTION_BLOCK``)
    limits     ``kss747.platform.check_limits`` report of those poses
    counts     int64[F, len(range_names), N_COUNTERS] per frame and address range, the
               counters of ``sigma2.state.Counter`` (instructions, cycles, MULs, DIVs, shifts)
    range_names names of the ``counts`` ranges (the image's sections, then "other")
    saturated  {input symbol: bool[F]} frames clipped (only with saturate=True; else all False)
    scenario   the scenario's name; ``meta``: its History.meta; ``history``: the History
    interpreter "reference", "fast" (the compiled interpreter) or "translated" (the compiled
               interpreter, then the translated code: ``sigma2.tiers``); ``memory``:
               uint16[65536] after the last frame
    geometry   the motion base the legs are computed for (``kss747.platform``)
    actuator_legs (F, 6) m, the lengths MOTOUT's actuator words MLEG1..6 command (limited to
               the stroke and the leg speed: ``kss747.motout``)
    achieved   ``kss747.achieved.Achieved``: what the base makes of them (legs, poses, the cab's
               specific force and rates, the frames where a limit acted)
    profile    None, or with ``fly(..., profile=True)`` int64[65536, N_COUNTS]: the same
               counters per instruction address, summed over the flight (``Machine.profile``)
    events     None, or with the profile int64[65536, N_EVENTS]: per instruction address the
               instructions that set OV and the shifts that lost bits (``Machine.events``)
    """

    t: np.ndarray
    words: Mapping[str, np.ndarray]
    si: Mapping[str, np.ndarray]
    inputs_si: Mapping[str, np.ndarray]
    input_words: tuple[np.ndarray, np.ndarray]
    discretes: Mapping[str, np.ndarray]
    legs: np.ndarray
    limits: pf.LimitReport
    counts: np.ndarray
    range_names: tuple[str, ...]
    saturated: Mapping[str, np.ndarray]
    scenario: str
    meta: Mapping[str, object]
    history: History
    interpreter: str
    memory: np.ndarray
    geometry: pf.Geometry
    actuator_legs: np.ndarray
    achieved: ach.Achieved
    profile: np.ndarray | None = None
    events: np.ndarray | None = None

    @property
    def frames(self) -> int:
        return len(self.t)

    @property
    def poses(self) -> np.ndarray:
        """(F, 6) [x, y, z (m), psi, theta, phi (rad)]: the motion output block in SI, the six
        commands with the heave word MZ = MZC + BUMPS (what the legs are computed from)."""
        return motion_poses(self.si)

    @property
    def cab_specific_force(self) -> np.ndarray:
        """(F, 3) m/s^2, the specific force the program gives the cab (``cab_specific_force``)."""
        return cab_specific_force(self.si)

    def frame_us(self, model: TimingModel = DEFAULT_TIMING) -> np.ndarray:
        """(F,) modelled CPU time of each frame, us (all ranges)."""
        return self.range_us(model).sum(axis=1)

    def range_us(self, model: TimingModel = DEFAULT_TIMING) -> np.ndarray:
        """(F, ranges) modelled CPU time per frame per range, us (``model.microseconds``)."""
        return model.microseconds(self.counts)

    def saturated_frames(self) -> dict[str, np.ndarray]:
        """{input symbol: frame numbers} for the inputs that saturated in some frame."""
        return {s: np.flatnonzero(m) for s, m in self.saturated.items() if m.any()}

    def to_dataframe(self):
        """The saved columns (``columns``) as a pandas DataFrame indexed by t (s), the units in
        ``attrs["units"]``, ``metadata`` in ``attrs["meta"]`` (``notebook.dataframe``; needs
        the ``pandas`` extra)."""
        return notebook.dataframe(columns(self), metadata(self))

    def plot(self, path=None, *, window: tuple[float, float] | None = None,
             layout: str = "full"):
        """The flight's matplotlib Figure (``flight_plots.plot_flight``), written to ``path``
        only if one is given."""
        return flight_plots.plot_flight(path, self, window=window, layout=layout)


def motion_poses(si: Mapping[str, np.ndarray]) -> np.ndarray:
    """(F, 6) platform poses [x, y, z (m), psi, theta, phi (rad)] of the motion output block
    (``variables.MOTION_BLOCK``: heave MZ = MZC + BUMPS, the word the motion output program
    reads, Part 2 lines 631-647), from recorded SI values."""
    return np.stack([si[s] for s in V.MOTION_BLOCK], axis=1)


def cab_specific_force(si: Mapping[str, np.ndarray]) -> np.ndarray:
    """(F, 3) m/s^2: the specific force (acceleration minus gravity) the program gives the cab,
    in cab axes: R^T (a - g), a = [MXMDD, MYMDD, MZMDD] (the inertial accelerations after the
    translational washout, from which the position commands are integrated, Appendix A
    section 8) and R = Rz(MYAWSM) Ry(MPITCHSM) Rx(MROLLSM) (the simulator's Euler angles)."""
    acc = np.stack([si["MXMDD"], si["MYMDD"], si["MZMDD"]], axis=1)
    rot = pf.rotation_matrices(si["MYAWSM"], si["MPITCHSM"], si["MROLLSM"])
    return np.einsum("nji,nj->ni", rot, acc - np.array([0.0, 0.0, V.G]))


def columns(flight: Flight) -> dict[str, tuple[str, np.ndarray]]:
    """Every saved column, name -> (unit, float64[F]): ``t``; the scenario's inputs as
    ``in_<SYMBOL>`` (SI, before quantisation: a saved flight flies again as a scenario file);
    the discretes (0/1); every output and state by symbol (SI, from the recorded words); the
    legs ``leg1``..``leg6`` (m, the float transform of the commands); the commanded cab's
    specific force ``cab_fx``.. (m/s^2, ``cab_specific_force``); the aircraft's channels
    (``scenarios.AIRCRAFT_KEYS`` it has: attitude, rates, accelerations, specific force at the
    pilot's eye and at the program's station ``fx_station``..); what the base achieves
    (``Achieved.columns``). Names and units: ``kss747.channels``."""
    checks.instance(flight, Flight, "flight")
    out = {"t": ("s", flight.t)}
    for s, x in flight.inputs_si.items():
        out[f"in_{s}"] = (V.variable(s).unit, np.asarray(x, float))
    for name, x in flight.discretes.items():
        out[name] = ("1", x.astype(float))
    for s in V.RECORDED:
        out[s] = (V.variable(s).unit, flight.si[s])
    for i in range(6):
        out[f"leg{i + 1}"] = ("m", flight.legs[:, i])
    cab = flight.cab_specific_force
    for i, axis in enumerate("xyz"):
        out[f"cab_f{axis}"] = (channels.unit(f"cab_f{axis}"), cab[:, i])
    for key in AIRCRAFT_KEYS:
        if key in flight.history.aircraft:
            out[key] = (channels.unit(key), np.asarray(flight.history.aircraft[key], float))
    return out | flight.achieved.columns()


def metadata(flight: Flight) -> dict:
    """The run as plain JSON data: scenario and its meta, interpreter, units, scales,
    saturated frames, timing model."""
    checks.instance(flight, Flight, "flight")
    return {
        "program": "KSS B-747 main motion simulation (MAINMN1 + MAINMN2, 1975) on sigma2",
        "scenario": flight.scenario,
        "scenario_meta": {k: _plain(v) for k, v in flight.meta.items()},
        "frames": flight.frames, "frame_s": FRAME_S, "interpreter": flight.interpreter,
        "units": {name: unit for name, (unit, _) in columns(flight).items()},
        "scales": {s: V.variable(s).scale for s in (*V.INPUTS, *V.RECORDED)},
        "saturated_frames": {s: f.tolist() for s, f in flight.saturated_frames().items()},
        "timing_model": DEFAULT_TIMING.describe(),
    }


def _plain(value):
    if isinstance(value, np.generic):
        return value.item()
    plain = (str, int, float, bool, type(None), list, dict)
    return value if isinstance(value, plain) else str(value)
