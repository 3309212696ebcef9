"""Hand-made NPZ archives (test_npz_files, test_fuzz_files)."""
from __future__ import annotations

import io
import zipfile

import numpy as np

from kss747 import scenario_files as SF


def npy(array) -> bytes:
    buffer = io.BytesIO()
    np.lib.format.write_array(buffer, np.asarray(array))
    return buffer.getvalue()


def archive(members: dict[str, bytes], method: int = zipfile.ZIP_STORED) -> bytes:
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", method) as z:
        for name, data in members.items():
            z.writestr(name, data)
    return buffer.getvalue()


def good_members(n: int = 4) -> dict[str, bytes]:
    """A scenario of ``n`` frames, every required column zero but the cosines (1)."""
    ones = {"VCSAB", "VCSB", "VCSPB"}
    return {f"{name}.npy": npy(np.full(n, 1.0 if name in ones else 0.0))
            for name in SF.REQUIRED_COLUMNS}
