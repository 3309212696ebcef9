"""A saved flight (``kss747 fly --out F.npz``, ``harness.npz_bytes``) read back and checked.

The file is read by the bounded readers (``sigma2.files.read_input``, then the one NPZ
reader ``kss747.npzfile``, within ``FILE_LIMIT``, ``MEMBERS`` and ``INFLATED_LIMIT``) and
refused whole, with one ``FlightFileError`` naming the file and what is wrong, when it is no
flight file (no ``meta`` of ``kss747 fly``), damaged, or lacks an array the page shows or
holds one of the wrong shape (arrays it does not show are left alone). Its columns are 1-D,
one value per frame, ``t[k] = k * 0.05 s``; the poses are the motion output block
(``variables.MOTION_BLOCK``) and the legs ``leg1``..``leg6`` must be the packaged base's
lengths of those poses (to ``LEG_TOLERANCE``): the base the page draws.

Achieved motion (what the base made of the commands, ``Flight.achieved``) is optional: the
arrays ``ACHIEVED_POSE`` (m, rad) and ``ACHIEVED_LEGS`` (m), all or none.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Mapping

import numpy as np

from kss747 import platform as pf
from kss747 import variables as V
from kss747.errors import FlightFileError
from kss747.frame import FRAME_S
from kss747.npzfile import read_npz
from sigma2 import files
from sigma2.errors import SourceError

FILE_LIMIT = 512 << 20
"""bytes: the largest flight file read (a flight-hour of ``kss747 fly --out``: 47 MB)."""
INFLATED_LIMIT = 1 << 30
"""bytes: its arrays at most, inflated (a flight-hour: 97 MB)."""
MEMBERS = 2000
"""arrays in a flight file at most (``kss747 fly --out`` writes 243)."""
PROGRAM = "KSS B-747 main motion simulation"
"""How the ``meta`` of a saved flight names its program (``harness.metadata``)."""
LEGS = tuple(f"leg{i}" for i in range(1, 7))
"""The commanded leg lengths, m: the packaged base's transform of the poses."""
ACHIEVED_POSE = tuple(f"achieved_{axis}" for axis in pf.AXES)
"""The achieved pose [x, y, z (m), psi, theta, phi (rad)], optional."""
ACHIEVED_LEGS = tuple(f"achieved_leg{i}" for i in range(1, 7))
"""The achieved leg lengths, m, optional (with ``ACHIEVED_POSE``)."""
LEG_TOLERANCE = 1e-6
"""m: how far a saved leg may be from the packaged base's length of its saved pose."""
NOT_COLUMNS = ("meta", "input_addresses", "input_words")
"""Arrays of a flight file that are not one value per frame."""


@dataclass(frozen=True, eq=False)
class SavedFlight:
    """One saved flight: ``path``; ``meta`` (``harness.metadata``); ``columns`` {name: array}
    as in the file (SI; ``words_*`` uint16; checked when used: ``column``, ``words``); ``t``
    (F,) s; ``poses`` (F, 6) and ``legs`` (F, 6) commanded; ``achieved_poses`` /
    ``achieved_legs`` (F, 6) or None."""

    path: str
    meta: Mapping[str, object]
    columns: Mapping[str, np.ndarray]
    t: np.ndarray
    poses: np.ndarray
    legs: np.ndarray
    achieved_poses: np.ndarray | None
    achieved_legs: np.ndarray | None

    @property
    def frames(self) -> int:
        return len(self.t)

    def column(self, name: str) -> np.ndarray:
        """(F,) float64 values of column ``name``; FlightFileError if the file has none or one
        that is not finite."""
        return _finite(self.path, name, self.columns, self.frames)

    def words(self, symbol: str) -> np.ndarray:
        """uint16 (F,): the recorded words of program variable ``symbol`` (``words_<symbol>``);
        FlightFileError unless its SI column is exactly ``variables.to_si`` of them."""
        name = f"words_{symbol}"
        words = self.columns.get(name)
        if words is None or words.dtype != np.uint16 or words.shape != (self.frames,):
            raise _refuse(self.path, f"not a complete saved flight: no array {name!r} of one "
                                     "uint16 word per frame")
        si = self.column(symbol)
        off = np.flatnonzero(V.to_si(symbol, words) != si)
        if off.size:
            k = off[0]
            raise _refuse(self.path, f"array {symbol!r} at frame {k} is {float(si[k])!r}, not "
                                     f"the SI value of its word X'{words[k]:04X}'")
        return words


def _refuse(path: str, reason: str) -> FlightFileError:
    return FlightFileError(f"{path}: {reason}")


def _arrays(path: str) -> dict[str, np.ndarray]:
    """Every array of the NPZ file ``path``, by the one bounded reader (``kss747.npzfile``)."""
    try:
        return read_npz(path, files.read_input(path, FILE_LIMIT, "saved flight"),
                        members=MEMBERS, inflated=INFLATED_LIMIT)
    except SourceError as exc:
        raise FlightFileError(str(exc)) from None


def _meta(path: str, arrays: Mapping[str, np.ndarray]) -> dict:
    """The ``meta`` JSON object of a flight saved by ``kss747 fly --out``."""
    what = "not a flight saved by kss747 fly --out"
    raw = arrays.get("meta")
    if raw is None or raw.shape != () or raw.dtype.kind != "U":
        raise _refuse(path, f"{what} (no 'meta' text array)")
    try:
        meta = json.loads(str(raw))
    except ValueError as exc:
        raise _refuse(path, f"{what}: its meta is not JSON ({exc})") from None
    if not isinstance(meta, dict) or not str(meta.get("program", "")).startswith(PROGRAM):
        raise _refuse(path, f"{what} (its meta names no {PROGRAM!r} program)")
    return meta


def _finite(path: str, name: str, columns: Mapping[str, np.ndarray],
            frames: int) -> np.ndarray:
    """Column ``name`` as float64: 1-D, ``frames`` numbers, all finite."""
    if name not in columns:
        raise _refuse(path, f"not a complete saved flight: no array {name!r}")
    a = columns[name]
    if a.ndim != 1 or a.dtype.kind not in "biuf" or len(a) != frames:
        raise _refuse(path, f"array {name!r}: expected {frames:,} numbers (one per frame), "
                            f"got shape {a.shape} of {a.dtype}")
    values = a.astype(np.float64)
    bad = np.flatnonzero(~np.isfinite(values))
    if bad.size:
        k = bad[0]
        raise _refuse(path, f"array {name!r}: {float(values[k])} at frame {k} is not finite")
    return values


def _stack(path: str, names, columns, frames: int) -> np.ndarray:
    return np.stack([_finite(path, n, columns, frames) for n in names], axis=1)


def _times(path: str, meta: dict, arrays: Mapping[str, np.ndarray]) -> np.ndarray:
    """``t``: at least one frame, ``t[k] = k * FRAME_S``, as many as ``meta`` says."""
    t = arrays.get("t")
    if t is None or t.ndim != 1 or t.dtype.kind != "f" or len(t) == 0:
        raise _refuse(path, "not a complete saved flight: no array 't' of frame times")
    if meta.get("frames") != len(t) or meta.get("frame_s") != FRAME_S:
        raise _refuse(path, f"its meta says {meta.get('frames')!r} frames of "
                            f"{meta.get('frame_s')!r} s, its 't' holds {len(t):,} of {FRAME_S} s")
    expected = np.arange(len(t)) * FRAME_S
    off = np.flatnonzero(~(np.abs(t - expected) <= 1e-9 * np.maximum(1.0, expected)))
    if off.size:
        raise _refuse(path, f"array 't': frame {off[0]} is at {float(t[off[0]])!r} s, not "
                            f"{expected[off[0]]:g} s")
    return t


def _check_legs(path: str, what: str, poses: np.ndarray, legs: np.ndarray) -> None:
    """``legs`` are the packaged base's lengths of ``poses`` (to ``LEG_TOLERANCE``)."""
    base = pf.leg_lengths(poses)
    off = np.abs(base - legs)
    k, i = np.unravel_index(np.argmax(off), off.shape)
    if not off[k, i] <= LEG_TOLERANCE:
        raise _refuse(path, f"the {what} legs are not the packaged base's lengths of the {what} "
                            f"poses (leg {i + 1} at frame {k}: {legs[k, i]:.6f} m, the base "
                            f"gives {base[k, i]:.6f} m): flown on another motion base?")


def read_flight(path: str) -> SavedFlight:
    """The saved flight in the NPZ file ``path``, checked (the module docstring);
    ``FlightFileError`` naming the file and the first problem otherwise."""
    arrays = _arrays(path)
    meta = _meta(path, arrays)
    t = _times(path, meta, arrays)
    columns = {n: a for n, a in arrays.items() if n not in NOT_COLUMNS}
    frames = len(t)
    poses, legs = (_stack(path, V.MOTION_BLOCK, columns, frames),
                   _stack(path, LEGS, columns, frames))
    _check_legs(path, "commanded", poses, legs)
    achieved = [n for n in (*ACHIEVED_POSE, *ACHIEVED_LEGS) if n in columns]
    achieved_poses = achieved_legs = None
    if achieved:
        missing = [n for n in (*ACHIEVED_POSE, *ACHIEVED_LEGS) if n not in columns]
        if missing:
            raise _refuse(path, f"achieved motion incomplete: {achieved[0]!r} but no "
                                f"{missing[0]!r}")
        achieved_poses = _stack(path, ACHIEVED_POSE, columns, frames)
        achieved_legs = _stack(path, ACHIEVED_LEGS, columns, frames)
        _check_legs(path, "achieved", achieved_poses, achieved_legs)
    return SavedFlight(path, meta, columns, t, poses, legs, achieved_poses, achieved_legs)
