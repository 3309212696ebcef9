"""Time series packed for the page: every frame kept, compressed.

Two blocks, each a stack of C series of F frames, byte-shuffled (byte 0 of every value of a
series, then byte 1 ...: the slowly changing high bytes then deflate well), deflated (zlib) and
base64 encoded:

- ``words``: program variables as their 16-bit words (two's complement) with each one's LSB in
  SI, so the page's value ``word * lsb`` is the file's SI value exactly (``variables.to_si``);
- ``float32``: every other series as the nearest float32 (7 significant digits: 0.24 um on a
  3 m leg, 0.1 urad on an angle).

The page inflates them with the browser's own ``DecompressionStream('deflate')``
(``assets/data.js``); ``unpack_series`` is the same decoding in Python (the tests').
"""
from __future__ import annotations

import base64
import zlib
from typing import Mapping

import numpy as np

ENCODING = "shuffle-deflate-base64"
"""The name the page checks before decoding (``assets/data.js``)."""
LEVEL = 6
"""zlib level: 9 makes a flight-hour's page under 1 % smaller and takes twice as long."""


def _block(matrix: np.ndarray) -> str:
    """A (C, F) array of one dtype, shuffled, deflated, base64."""
    c, f, size = matrix.shape[0], matrix.shape[1], matrix.dtype.itemsize
    planes = np.ascontiguousarray(matrix).view(np.uint8).reshape(c, f, size).transpose(0, 2, 1)
    return base64.b64encode(zlib.compress(planes.tobytes(), LEVEL)).decode("ascii")


def pack(floats: Mapping[str, np.ndarray], words: Mapping[str, tuple[np.ndarray, float]],
         frames: int) -> dict:
    """The page's ``series``: ``floats`` {name: (F,) numbers} as float32 and ``words`` {name:
    (uint16 (F,), lsb)}, every series ``frames`` long."""
    return {"encoding": ENCODING, "frames": frames,
            "float32": {"names": list(floats), "data": _block(np.array(
                [np.asarray(x, "<f4") for x in floats.values()], "<f4").reshape(-1, frames))},
            "words": {"names": list(words), "lsb": [lsb for _, lsb in words.values()],
                      "data": _block(np.array([w.view("<i2") for w, _ in words.values()],
                                              "<i2").reshape(-1, frames))}}


def _unblock(block: Mapping, frames: int, dtype: str) -> np.ndarray:
    size = np.dtype(dtype).itemsize
    raw = np.frombuffer(zlib.decompress(base64.b64decode(block["data"])), np.uint8)
    planes = raw.reshape(len(block["names"]), size, frames).transpose(0, 2, 1)
    return np.ascontiguousarray(planes).view(dtype)[:, :, 0]


def unpack_series(packed: Mapping) -> dict[str, np.ndarray]:
    """{name: (F,) values} of a ``pack`` result as the page decodes it: float32 series, and
    words times their LSB (float64)."""
    frames = packed["frames"]
    floats = _unblock(packed["float32"], frames, "<f4")
    words = _unblock(packed["words"], frames, "<i2")
    out = {n: floats[i] for i, n in enumerate(packed["float32"]["names"])}
    out |= {n: words[i] * lsb for i, (n, lsb) in enumerate(zip(packed["words"]["names"],
                                                                 packed["words"]["lsb"]))}
    return out
