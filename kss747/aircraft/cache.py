"""Disk cache of flown histories: one ``.npz`` per parameter set, refused unless it is whole.

Directory: ``$KSS747_CACHE`` if set, else ``~/.cache/kss747``; files ``flown-<key>.npz`` where
the key is the SHA-256 of the scenario name, its parameters, the duration in frames, the jsbsim
version and ``CODE_VERSION``. The directory and its files go through ``sigma2.files``' cache
rule: the directory is made private (mode 0700) and not used at all if another user owns it or
others can write it (a ``CacheWarning``: the flight is flown and not kept); an entry is read
only as this user's regular file of at most ``FILE_LIMIT`` bytes (a link, FIFO or device is
never opened) and written as a regular file inside the directory (temporary file, fsync,
rename over the entry: a link there is replaced, never followed), so a reader sees the old
file, the new file or none. On reading, an entry refused so, or one that is not a readable NPZ
within its bounds (``kss747.npzfile``), carries another key, or is not a whole history of that
flight (``scenarios.check_history``) is refused with a ``CacheWarning``: the flight is flown
again and the entry replaced; nothing in it is trusted.
"""
from __future__ import annotations

import hashlib
import io
import json
import os
import warnings
from pathlib import Path
from typing import Mapping

import jsbsim
import numpy as np

from kss747.errors import Kss747Error, OutputError
from kss747.npzfile import read_npz
from kss747.scenarios import History, check_history
from sigma2 import files
from sigma2.errors import CacheWarning, SourceError, UntrustedCache

CODE_VERSION = 4
"""Bump when the pilot scripts, the sampling rule or the derived inputs change."""
FILE_LIMIT = 64 << 20
"""bytes: the largest entry read, and the most its arrays may inflate to (a flight-hour's
entry is about 37 MB; a 60 s one 0.6 MB)."""
MEMBER_LIMIT = 256
"""The most arrays an entry may hold (a flown history has 43 and its key and meta)."""


def cache_dir() -> Path:
    env = os.environ.get("KSS747_CACHE")
    return Path(env) if env else Path.home() / ".cache" / "kss747"


def cache_key(name: str, frames: int, params: Mapping[str, object]) -> str:
    """The key of a flight: the scenario, its frame count (the duration), every parameter, the
    jsbsim version and ``CODE_VERSION``."""
    text = json.dumps({"scenario": name, "frames": frames, "params": dict(params),
                       "jsbsim": jsbsim.__version__, "code": CODE_VERSION}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:32]


def path_for(key: str) -> Path:
    return cache_dir() / f"flown-{key}.npz"


def directory() -> str | None:
    """The cache directory, made private if it is missing (``files.cache_directory``), or None
    if it is not private to this user (a ``CacheWarning`` says so: the flight is not kept);
    ``OutputError`` if it cannot be made."""
    try:
        return files.cache_directory(str(cache_dir()))
    except UntrustedCache as exc:
        warnings.warn(f"{exc}; flights are flown and not kept", CacheWarning)
        return None
    except SourceError as exc:
        raise OutputError(f"the flight cache: {exc} (set KSS747_CACHE to a writable "
                          "directory)") from None


def save(key: str, h: History) -> None:
    """Put ``h`` in the cache (``directory()``) under its key (``files.write_cache_entry``);
    an entry that cannot be written is a ``CacheWarning``."""
    where = directory()
    if where is None:
        return
    arrays = {"t": h.t, "key": np.array(key), "meta": np.array(json.dumps(dict(h.meta)))}
    arrays.update({f"si/{k}": v for k, v in h.si.items()})
    arrays.update({f"discretes/{k}": v for k, v in h.discretes.items()})
    arrays.update({f"aircraft/{k}": v for k, v in h.aircraft.items()})
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    try:
        files.write_cache_entry(where, path_for(key).name, buffer.getvalue())
    except SourceError as exc:
        warnings.warn(f"{exc}; the flight is not kept", CacheWarning)


def _history(path: str, key: str, data: bytes, frames: int) -> History:
    """The history of ``frames`` frames in the entry ``data`` (of ``path``) of ``key``; a
    ``SourceError`` naming ``path`` if it is not that flight's whole history."""
    def refused(reason: str) -> SourceError:
        return SourceError(path, 0, 0, f"cache entry refused: {reason}")
    try:
        arrays = read_npz(path, data, members=MEMBER_LIMIT, inflated=FILE_LIMIT)
    except SourceError as exc:
        raise refused(exc.message) from None
    if "key" not in arrays or arrays["key"].shape != () or str(arrays["key"]) != key:
        raise refused("it holds another flight (its key differs)")
    groups: dict[str, dict[str, np.ndarray]] = {"si": {}, "discretes": {}, "aircraft": {}}
    for name, value in arrays.items():
        group, _, sub = name.partition("/")
        if group in groups:
            groups[group][sub] = value
        elif name not in ("t", "key", "meta"):
            raise refused(f"an unknown array {name!r}")
    meta = arrays.get("meta")
    try:
        if meta is None or meta.dtype.kind != "U" or meta.shape != ():
            raise ValueError("no meta string")
        h = History(arrays.get("t"), groups["si"], groups["discretes"], groups["aircraft"],
                    json.loads(str(meta)))
        return check_history(h, frames, "the cached history")
    except (ValueError, RecursionError, Kss747Error) as exc:     # (meta: no JSON, no dict)
        raise refused(str(exc)) from None


def load(key: str, frames: int) -> History | None:
    """The cached history of ``key`` (a flight of ``frames`` frames), or None: no cache
    (``directory()``), no entry, or one refused (``CacheWarning``; the caller flies again and
    replaces it). ``OutputError`` if the cache directory cannot be made."""
    where = directory()
    if where is None:
        return None
    path = os.path.join(where, path_for(key).name)
    try:
        data = files.read_cache_entry(where, path_for(key).name, FILE_LIMIT)
        return None if data is None else _history(path, key, data, frames)
    except SourceError as exc:
        warnings.warn(f"{exc}; flown again", CacheWarning)
        return None
