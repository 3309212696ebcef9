"""Disk cache of flown histories: one compressed ``.npz`` per parameter set, refused unless it
is whole; at most ``size_limit()`` bytes in all, the least recently used entries evicted first.

Directory: ``$KSS747_CACHE`` if set, else ``~/.cache/kss747``; files ``flown-<key>.npz`` where
the key is the SHA-256 of the scenario name, its parameters, the duration in frames, the jsbsim
version, ``CODE_VERSION`` and ``ENTRY_FORMAT``. The directory and its files go through
``sigma2.files``' cache rule: the directory is made private (mode 0700) and not used at all if
another user owns it or others can write it (a ``CacheWarning``: the flight is flown and not
kept); an entry is read only as this user's regular file of at most ``FILE_LIMIT`` bytes (a
link, FIFO or device is never opened) and written as a regular file inside the directory
(temporary file, fsync, rename over the entry: a link there is replaced, never followed), so a
reader sees the old file, the new file or none. On reading, an entry refused so, or one that is
not a readable NPZ within its bounds (``kss747.npzfile``), carries another key, or is not a
whole history of that flight (``scenarios.check_history``) is refused with a ``CacheWarning``:
the flight is flown again and the entry replaced; nothing in it is trusted.

An entry (``ENTRY_FORMAT`` 2) holds every float64 array as its 8 byte planes (``NAME.planes``:
uint8, 8 x frames, least significant byte first), every member deflated at level 1: the
exponent and high mantissa bytes of a smooth signal compress well, the low ones hardly, so
a flown flight-hour takes 21 MB instead of the 40 MB of format 1 (``np.savez``, stored).
A hit records the entry's last use (its modification time, ``files.read_cache_entry``); each
entry written is followed by ``sigma2.cache_entries.evict`` down to ``size_limit()``.
"""
from __future__ import annotations

import hashlib
import importlib.metadata
import io
import json
import os
import re
import warnings
import zipfile
from pathlib import Path
from typing import Mapping

import numpy as np
from numpy.lib import format as npy

from kss747.errors import Kss747Error, OutputError
from kss747.frame import FRAME_S
from kss747.npzfile import read_npz
from kss747.scenarios import History, check_history
from sigma2 import cache_entries, files
from sigma2.errors import CacheWarning, SettingError, SourceError, UntrustedCache

JSBSIM_VERSION = importlib.metadata.version("jsbsim")
"""The installed jsbsim's version (its ``__version__``), read without importing JSBSim."""
CODE_VERSION = 4
"""Bump when the pilot scripts, the sampling rule or the derived inputs change."""
ENTRY_FORMAT = 2
"""How an entry is written (the module docstring); part of the key, so that an entry of
another format is never read as this one (it ages out of the cache)."""
FILE_LIMIT = 64 << 20
"""bytes: the largest entry read, and the most its arrays may inflate to (a flight-hour's
entry is about 21 MB and inflates to 40 MB; a 60 s one 0.35 MB)."""
MEMBER_LIMIT = 256
"""The most arrays an entry may hold (a flown history's has 75: 72 channels, t, key, meta)."""
DEFLATE_LEVEL = 1
"""zlib level of every member: level 6 (``np.savez_compressed``) makes a flight-hour 2 %
smaller for 30 % more time."""
PLANES = ".planes"
"""Appended to the name of an array kept as its byte planes."""
ENTRY = re.compile(r"flown-[0-9a-f]{32}\.npz")
"""The names of the flight cache's entries (``path_for``)."""
LIMIT = 500_000_000
"""bytes: what the flight cache keeps unless ``$KSS747_CACHE_LIMIT`` says otherwise (26
flight-hours, or about 1,600 flights of 60 s)."""
LIMIT_VARIABLE = "KSS747_CACHE_LIMIT"


def cache_dir() -> Path:
    env = os.environ.get("KSS747_CACHE")
    return Path(env) if env else Path.home() / ".cache" / "kss747"


def cache_key(name: str, frames: int, params: Mapping[str, object]) -> str:
    """The key of a flight: the scenario, its frame count (the duration), every parameter, the
    jsbsim version, ``CODE_VERSION`` and ``ENTRY_FORMAT``."""
    text = json.dumps({"scenario": name, "frames": frames, "params": dict(params),
                       "jsbsim": JSBSIM_VERSION, "code": CODE_VERSION,
                       "format": ENTRY_FORMAT}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:32]


def path_for(key: str) -> Path:
    return cache_dir() / f"flown-{key}.npz"


def size_limit() -> int:
    """bytes: the flight cache's size limit, ``$KSS747_CACHE_LIMIT`` (``500M``, ``2G``,
    ``1.5GiB``; ``0`` keeps nothing), else ``LIMIT``; an ``OutputError`` if it holds no
    size."""
    try:
        return cache_entries.limit(LIMIT_VARIABLE, LIMIT)
    except SettingError as exc:
        raise OutputError(f"the flight cache: {exc}") from None


def directory() -> str | None:
    """The cache directory, made private if it is missing (``files.private_directory``), or None
    if it is not private to this user (a ``CacheWarning`` says so: the flight is not kept);
    ``OutputError`` if it cannot be made or the limit is no size (``size_limit``): both before
    anything is flown."""
    size_limit()
    try:
        return files.private_directory(str(cache_dir()))
    except UntrustedCache as exc:
        warnings.warn(f"{exc}; flights are flown and not kept", CacheWarning)
        return None
    except SourceError as exc:
        raise OutputError(f"the flight cache: {exc} (set KSS747_CACHE to a writable "
                          "directory)") from None


def _planes(value: np.ndarray) -> np.ndarray:
    """The byte planes of a float64 vector: uint8, 8 x len, least significant byte first."""
    return np.ascontiguousarray(np.ascontiguousarray(value, "<f8").view(np.uint8)
                                .reshape(-1, 8).T)


def _from_planes(planes: np.ndarray) -> np.ndarray:
    """The float64 vector whose byte planes are ``planes``; ``ValueError`` if they are none."""
    if planes.dtype != np.uint8 or planes.ndim != 2 or planes.shape[0] != 8:
        raise ValueError(f"dtype {planes.dtype}, shape {planes.shape} (not 8 byte planes)")
    return np.ascontiguousarray(planes.T).view("<f8").reshape(-1).astype(np.float64)


def encode_entry(key: str, h: History) -> bytes:
    """The entry of ``h`` under ``key`` (``ENTRY_FORMAT``: the module docstring)."""
    arrays = {"t": h.t, "key": np.array(key), "meta": np.array(json.dumps(dict(h.meta)))}
    arrays.update({f"si/{k}": v for k, v in h.si.items()})
    arrays.update({f"discretes/{k}": v for k, v in h.discretes.items()})
    arrays.update({f"aircraft/{k}": v for k, v in h.aircraft.items()})
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED, compresslevel=DEFLATE_LEVEL) as z:
        for name, value in arrays.items():
            if value.dtype == np.float64 and value.ndim == 1:
                name, value = name + PLANES, _planes(value)
            with z.open(f"{name}.npy", "w", force_zip64=True) as member:
                npy.write_array(member, np.asanyarray(value), allow_pickle=False)
    return buffer.getvalue()


def save(key: str, h: History) -> None:
    """Put ``h`` in the cache (``directory()``) under its key (``files.write_cache_entry``),
    then evict the least recently used entries beyond ``size_limit()`` (this one kept; ``0``:
    nothing is written). An entry that cannot be written, or is larger than the limit by
    itself, is a ``CacheWarning``."""
    where, most = directory(), size_limit()
    if where is None or not most:
        return
    data, name = encode_entry(key, h), path_for(key).name
    if len(data) > most:
        warnings.warn(f"{os.path.join(where, name)}: the entry of "
                      f"{cache_entries.format_size(len(data))} is larger than the flight "
                      f"cache's limit of {cache_entries.format_size(most)} ({LIMIT_VARIABLE}); "
                      "the flight is not kept", CacheWarning)
        return
    try:
        files.write_cache_entry(where, name, data)
    except SourceError as exc:
        warnings.warn(f"{exc}; the flight is not kept", CacheWarning)
        return
    try:
        cache_entries.evict(where, ENTRY, most, keep=frozenset([name]))
    except SourceError as exc:
        warnings.warn(str(exc), CacheWarning)


def _arrays(path: str, data: bytes, only=None) -> dict[str, np.ndarray]:
    """The arrays of the entry ``data`` (of ``path``), byte planes made float64 again (all of
    them, or ``only`` those and the key); a ``SourceError`` naming ``path`` if it is no such
    entry."""
    def refused(reason: str) -> SourceError:
        return SourceError(path, 0, 0, f"cache entry refused: {reason}")
    wanted = (None if only is None
              else {n for name in ("key", *only) for n in (name, name + PLANES)})
    try:
        arrays = read_npz(path, data, members=MEMBER_LIMIT, inflated=FILE_LIMIT, only=wanted)
    except SourceError as exc:
        raise refused(exc.message) from None
    out = {}
    for name, value in arrays.items():
        if name.endswith(PLANES):
            name = name[:-len(PLANES)]
            try:
                value = _from_planes(value)
            except ValueError as exc:
                raise refused(f"array {name!r}: {exc}") from None
        if name in out:
            raise refused(f"array {name!r} twice")
        out[name] = value
    if "key" not in out or out["key"].shape != () or out["key"].dtype.kind != "U":
        raise refused("it holds no key")
    return out


def _meta(path: str, arrays: dict[str, np.ndarray]):
    """The entry's meta (JSON: ``check_history`` or ``describe_entry`` checks it is an object); a
    ``SourceError`` naming ``path`` if it is no JSON string."""
    meta = arrays.get("meta")
    try:
        if meta is None or meta.dtype.kind != "U" or meta.shape != ():
            raise ValueError("no meta string")
        return json.loads(str(meta))
    except (ValueError, RecursionError) as exc:          # (no JSON, nested too deep)
        raise SourceError(path, 0, 0, f"cache entry refused: {exc}") from None


def _history(path: str, key: str, data: bytes, frames: int) -> History:
    """The history of ``frames`` frames in the entry ``data`` (of ``path``) of ``key``; a
    ``SourceError`` naming ``path`` if it is not that flight's whole history."""
    def refused(reason: str) -> SourceError:
        return SourceError(path, 0, 0, f"cache entry refused: {reason}")
    arrays = _arrays(path, data)
    if str(arrays["key"]) != key:
        raise refused("it holds another flight (its key differs)")
    groups: dict[str, dict[str, np.ndarray]] = {"si": {}, "discretes": {}, "aircraft": {}}
    for name, value in arrays.items():
        group, _, sub = name.partition("/")
        if group in groups:
            groups[group][sub] = value
        elif name not in ("t", "key", "meta"):
            raise refused(f"an unknown array {name!r}")
    meta = _meta(path, arrays)
    try:
        h = History(arrays.get("t"), groups["si"], groups["discretes"], groups["aircraft"],
                    meta)
        return check_history(h, frames, "the cached history")
    except Kss747Error as exc:
        raise refused(str(exc)) from None


def load(key: str, frames: int) -> History | None:
    """The cached history of ``key`` (a flight of ``frames`` frames), or None: no cache
    (``directory()``), no entry, or one refused (``CacheWarning``; the caller flies again and
    replaces it). A hit records the entry's use. ``OutputError`` if the cache directory cannot
    be made or the limit is no size."""
    where = directory()
    if where is None:
        return None
    path = os.path.join(where, path_for(key).name)
    try:
        data = files.read_cache_entry(where, path_for(key).name, FILE_LIMIT, touch=True)
        return None if data is None else _history(path, key, data, frames)
    except SourceError as exc:
        warnings.warn(f"{exc}; flown again", CacheWarning)
        return None


def describe_entry(where: str, name: str) -> dict:
    """What the entry ``name`` of the cache directory ``where`` holds, read without recording
    a use: ``scenario``, ``params``, ``frames``, ``seconds`` and ``current`` (whether this
    program would read it: its key is the one of that flight now; an entry of an older
    ``CODE_VERSION``, format or jsbsim is never read again, and ages out), or ``damaged``: why
    it would be refused."""
    path = os.path.join(where, name)
    try:
        data = files.read_cache_entry(where, name, FILE_LIMIT)
        if data is None:
            return {"damaged": "removed meanwhile"}
        arrays = _arrays(path, data, only=("meta", "t"))
        meta = _meta(path, arrays)
        meta = meta if isinstance(meta, dict) else {}
        scenario, params, frames = meta.get("scenario"), meta.get("params"), arrays.get("t")
        if not isinstance(scenario, str) or not isinstance(params, dict) or frames is None:
            raise SourceError(path, 0, 0, "cache entry refused: no scenario, parameters or t")
    except SourceError as exc:
        return {"damaged": exc.message}
    key = str(arrays["key"])
    current = name == path_for(key).name and key == cache_key(scenario, len(frames), params)
    return {"scenario": scenario, "params": params, "frames": len(frames),
            "seconds": round(len(frames) * FRAME_S, 6), "current": current}
