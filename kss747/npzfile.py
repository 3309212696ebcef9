"""The one NPZ reader (scenario files, flight-cache entries): a zip archive of ``.npy`` arrays,
read within stated bounds and refused whole with one message otherwise.

``read_npz(path, data, members=, inflated=)`` takes the file's bytes (already read by the
bounded readers of ``sigma2.files``, so the file's own size is bounded there) and returns
``{name: array}`` (the member names less ``.npy``). Before anything is inflated it refuses an
empty file, a raw ``.npy`` file, a file that is no zip archive, more than ``members`` members
(an archive with far more directory-entry signatures is refused before its directory is
parsed), a member twice, a member that is not ``NAME.npy``, an encrypted member, "compressed
patched data", a compression method other than stored or deflate (numpy writes these; LZMA is
refused for the dictionary it may ask for) and members that declare more than ``inflated``
bytes in all. Each member is then inflated a chunk at a time, never past the size it declares
(and must hold exactly that, its CRC right), and its ``.npy`` header (format 1.0 or 2.0;
bools, numbers or strings) must agree with the length of its data before an array is made: no
archive makes this process hold more than ``inflated`` bytes of arrays.
Refusals are ``SourceError``s naming the file (``FILE: not a readable NPZ file: reason``); the
callers turn them into their own errors (``ScenarioError``) or a cache miss.
"""
from __future__ import annotations

import io
import math
import struct
import zipfile
import zlib
from collections.abc import Collection

import numpy as np
from numpy.lib import format as npy

from sigma2.errors import SourceError

METHODS = {zipfile.ZIP_STORED: "stored", zipfile.ZIP_DEFLATED: "deflate"}
"""The compression methods read: those numpy writes (``savez``, ``savez_compressed``)."""
KINDS = "biufcSU"
"""The dtype kinds of an array read: bools, integers, floats, complex numbers, strings."""
ENCRYPTED, PATCHED = 0x1, 0x20
"""General-purpose flag bits of a zip member: encrypted, compressed patched data."""
CENTRAL_ENTRY = b"PK\x01\x02"
"""The signature each central-directory entry starts with."""
SIGNATURE_SLACK = 1000
"""More ``CENTRAL_ENTRY`` signatures than the members allowed plus this (array data may hold
a few by chance) and the archive is refused before its directory is parsed."""
CHUNK = 1 << 20
"""bytes inflated at a time."""
HEADER_LIMIT = 10_000
"""bytes: the largest ``.npy`` header read (numpy's own default bound)."""
_ZIP_ERRORS = (zipfile.BadZipFile, zipfile.LargeZipFile, zlib.error, EOFError, OSError,
               ValueError, NotImplementedError, RuntimeError, struct.error, OverflowError)
"""What the zip module raises on a damaged archive (bad headers, CRC, truncated or invalid
compressed data, undecodable names)."""


def _refuse(path: str, reason: str) -> SourceError:
    return SourceError(path, 0, 0, f"not a readable NPZ file: {reason}")


def _members(path: str, archive: zipfile.ZipFile, inflated: int) -> list[zipfile.ZipInfo]:
    """The members of ``archive``, each checked as the module docstring says before any is
    inflated."""
    seen: set[str] = set()
    total = 0
    for info in archive.infolist():
        name = info.filename
        if name in seen:
            raise _refuse(path, f"member {name!r} appears twice")
        seen.add(name)
        if not name.endswith(".npy") or len(name) == 4:
            raise _refuse(path, f"member {name!r} is not a .npy array")
        if info.flag_bits & ENCRYPTED:
            raise _refuse(path, f"member {name!r} is encrypted")
        if info.flag_bits & PATCHED:
            raise _refuse(path, f"member {name!r} is compressed patched data")
        if info.compress_type not in METHODS:
            raise _refuse(path, f"member {name!r} uses compression method "
                                f"{info.compress_type} (read: {', '.join(METHODS.values())})")
        total += info.file_size
        if total > inflated:
            raise _refuse(path, f"its members inflate to more than the limit of "
                                f"{inflated:,} bytes")
    return archive.infolist()


def _inflate(path: str, archive: zipfile.ZipFile, info: zipfile.ZipInfo) -> bytearray:
    """The member's bytes, inflated a chunk at a time and never more than it declares."""
    data = bytearray()
    with archive.open(info) as member:
        while chunk := member.read(min(CHUNK, info.file_size + 1 - len(data))):
            data += chunk
            if len(data) > info.file_size:
                raise _refuse(path, f"member {info.filename!r} inflates to more than the "
                                    f"{info.file_size:,} bytes it declares")
    if len(data) != info.file_size:
        raise _refuse(path, f"member {info.filename!r} holds {len(data):,} bytes, not the "
                            f"{info.file_size:,} it declares")
    return data


def _array(path: str, name: str, data: bytearray) -> np.ndarray:
    """The ``.npy`` array in ``data``: its header checked against the data that follows it."""
    stream = io.BytesIO(data)
    try:
        version = npy.read_magic(stream)
        read_header = {(1, 0): npy.read_array_header_1_0, (2, 0): npy.read_array_header_2_0}
        if version not in read_header:
            raise ValueError(f".npy format {version[0]}.{version[1]} (read: 1.0, 2.0)")
        shape, fortran, dtype = read_header[version](stream, max_header_size=HEADER_LIMIT)
    except (ValueError, SyntaxError, TypeError, KeyError, OverflowError) as exc:
        raise _refuse(path, f"member {name!r}: not a .npy array ({exc})") from None
    if dtype.kind not in KINDS or dtype.itemsize == 0 or dtype.subdtype is not None:
        raise _refuse(path, f"member {name!r}: dtype {dtype} (not bools, numbers or strings)")
    if any(n < 0 for n in shape):
        raise _refuse(path, f"member {name!r}: shape {shape}")
    count = math.prod(shape)
    offset = stream.tell()
    if count * dtype.itemsize != len(data) - offset:
        raise _refuse(path, f"member {name!r}: its header says {count:,} values of "
                            f"{dtype.itemsize} bytes, its data is {len(data) - offset:,} bytes")
    flat = np.frombuffer(data, dtype=dtype, count=count, offset=offset)
    return flat.reshape(shape, order="F" if fortran else "C")


def read_npz(path: str, data: bytes, *, members: int, inflated: int,
             only: Collection[str] | None = None) -> dict[str, np.ndarray]:
    """The arrays of the NPZ file ``path`` whose bytes are ``data``: ``{name: array}`` in the
    archive's order, at most ``members`` of them and ``inflated`` bytes in all; anything else
    a ``SourceError`` naming ``path`` (the module docstring). With ``only``, just the arrays of
    those names are inflated and returned (every member is still checked before any is)."""
    if not data:
        raise _refuse(path, "the file is empty")
    if data.startswith(b"\x93NUMPY"):
        raise _refuse(path, "it is one .npy array, not an .npz archive of named arrays")
    if data.count(CENTRAL_ENTRY) > members + SIGNATURE_SLACK:
        raise _refuse(path, f"more than {members} members")
    try:
        with zipfile.ZipFile(io.BytesIO(data)) as archive:
            infos = _members(path, archive, inflated)
            if len(infos) > members:
                raise _refuse(path, f"more than {members} members")
            arrays = {info.filename[:-4]: _array(path, info.filename,
                                                 _inflate(path, archive, info))
                      for info in infos if only is None or info.filename[:-4] in only}
    except _ZIP_ERRORS as exc:
        raise _refuse(path, f"{type(exc).__name__}: {exc}") from None
    return arrays
