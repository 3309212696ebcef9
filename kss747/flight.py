"""One flight of MAINMN1 + MAINMN2 as data (``Flight``, what ``kss747.harness.fly`` returns and
every report reads), and the cab motion its recorded words give."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np

from kss747 import achieved as ach
from kss747 import platform as pf
from kss747 import variables as V
from kss747.scenarios import History
from sigma2.timing import DEFAULT_TIMING, TimingModel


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
