"""The one NPZ reader (``kss747.npzfile``; docs/reliability.md#untrusted-files): every damaged
archive it names is refused with one message, as a scenario file (``ScenarioError``, ``Error:`` at
the CLI, exit 1) and as a flight-cache entry (a warning, flown again, the entry replaced), and no
archive makes the reader inflate past its bound. The archives are built here with zipfile and
struct."""
from __future__ import annotations

import hashlib
import io
import os
import struct
import tracemalloc
import zipfile
import zlib

import numpy as np
import pytest
from click.testing import CliRunner

from helpers.npz import archive, good_members, npy
from kss747 import cli, npzfile
from kss747 import scenario_files as SF
from kss747 import scenarios as S
from kss747.aircraft import cache, fly
from sigma2.errors import CacheWarning, SourceError

LOCAL, CENTRAL, END = b"PK\x03\x04", b"PK\x01\x02", b"PK\x05\x06"


def headers(data: bytes) -> list[tuple[int, int]]:
    """(offset, kind) of every local (kind 0) and central (kind 1) header of ``data``."""
    z = zipfile.ZipFile(io.BytesIO(data))
    found = [(info.header_offset, 0) for info in z.infolist()]
    end = data.rfind(END)
    count, _, start = struct.unpack_from("<HII", data, end + 10)
    for _ in range(count):
        found.append((start, 1))
        names, extra, comment = struct.unpack_from("<HHH", data, start + 28)
        start += 46 + names + extra + comment
    return found


def patched(data: bytes, *, flags: int = 0, method: int | None = None,
            size: int | None = None) -> bytes:
    """``data`` with each header's flag bits OR'ed with ``flags``, its compression method and
    its declared (uncompressed) size replaced."""
    out = bytearray(data)
    for offset, kind in headers(data):
        base = offset + 2 * kind              # a central header has one more field first
        struct.pack_into("<H", out, base + 6, struct.unpack_from("<H", out, base + 6)[0] | flags)
        if method is not None:
            struct.pack_into("<H", out, base + 8, method)
        if size is not None:
            struct.pack_into("<I", out, base + 22, size)
    return bytes(out)


def zeros_bomb(inflated: int) -> bytes:
    """One deflated member of ``inflated`` zero bytes (declared so), built by repeating a
    fully flushed block instead of compressing it all: 3.7 GB take 3.6 MB."""
    block = 1 << 20
    c = zlib.compressobj(9, zlib.DEFLATED, -15)
    first = c.compress(bytes(block)) + c.flush(zlib.Z_FULL_FLUSH)
    again = c.compress(bytes(block)) + c.flush(zlib.Z_FULL_FLUSH)
    stream = first + again * (inflated // block - 1) + c.flush()
    name = b"MFXWB.npy"
    local = struct.pack("<4s5H3I2H", LOCAL, 20, 0, 8, 0, 0, 0, len(stream), inflated,
                        len(name), 0) + name
    central = struct.pack("<4s6H3I5HII", CENTRAL, 20, 20, 0, 8, 0, 0, 0, len(stream),
                          inflated, len(name), 0, 0, 0, 0, 0, 0) + name
    body = local + stream
    return body + central + struct.pack("<4s4H2IH", END, 0, 0, 1, 1, len(central),
                                        len(body), 0)


def huge_header() -> bytes:
    """A .npy member whose header promises 10^12 float64 values over 8 bytes of data."""
    data = bytearray(npy(np.zeros(1)))
    text = data[10:].split(b"\n")[0]
    new = text.replace(b"(1,)", b"(1000000000000,)").rstrip().ljust(len(text))
    return archive({**good_members(), "MFXWB.npy": bytes(data[:10] + new + data[10 + len(text):])})


def object_member() -> bytes:
    header = b"{'descr': '|O', 'fortran_order': False, 'shape': (1,), }"
    header += b" " * (117 - len(header)) + b"\n"
    return archive({**good_members(), "MFXWB.npy": b"\x93NUMPY\x01\x00" + struct.pack(
        "<H", len(header)) + header + b"\x00" * 8})


def _twice() -> bytes:
    buffer = io.BytesIO()
    with pytest.warns(UserWarning, match="Duplicate name"):
        with zipfile.ZipFile(buffer, "w") as z:
            for name, data in [*good_members().items(), ("MFXWB.npy", npy(np.zeros(4)))]:
                z.writestr(name, data)
    return buffer.getvalue()


BAD = {   # the list first, then the rest of the class
    "encrypted": (lambda: patched(archive(good_members()), flags=0x1), "is encrypted"),
    "method 98": (lambda: patched(archive(good_members()), method=98),
                  "uses compression method 98"),
    "patched data": (lambda: patched(archive(good_members()), flags=0x20),
                     "is compressed patched data"),
    "not .npy": (lambda: archive({**good_members(), "README.txt": b"hello"}),
                 "member 'README.txt' is not a .npy array"),
    "raw .npy": (lambda: npy(np.zeros(4)), "it is one .npy array, not an .npz archive"),
    "empty": (lambda: b"", "the file is empty"),
    "3.7 GB bomb": (lambda: zeros_bomb(3_700_000_000),
                    "its members inflate to more than the limit of"),
    "declares less": (lambda: patched(archive(good_members(), zipfile.ZIP_DEFLATED), size=3),
                      "MFXWB.npy"),
    "lzma": (lambda: archive(good_members(), zipfile.ZIP_LZMA), "uses compression method 14"),
    "huge header": (huge_header, "its header says 1,000,000,000,000 values of 8 bytes"),
    "object dtype": (object_member, "dtype object"),
    "member twice": (_twice, "appears twice"),
    "not a zip": (lambda: b"PK\x03\x04 but nothing else", "BadZipFile"),
    "too many members": (lambda: archive({f"c{i}.npy": b"" for i in range(1100)}),
                         r"more than \d+ members"),
    "many signatures": (lambda: CENTRAL * 3000, r"more than \d+ members"),
}


def test_a_good_archive_of_each_method_is_read():
    for method in (zipfile.ZIP_STORED, zipfile.ZIP_DEFLATED):
        arrays = npzfile.read_npz("f.npz", archive(good_members(3), method), members=30,
                                  inflated=1 << 20)
        assert list(arrays) == list(SF.REQUIRED_COLUMNS) and arrays["VCSB"].tolist() == [1] * 3
    fortran = np.asfortranarray(np.arange(6.0).reshape(2, 3))
    (back,) = npzfile.read_npz("f.npz", archive({"a.npy": npy(fortran)}), members=1,
                               inflated=1 << 10).values()
    assert np.array_equal(back, fortran)


@pytest.mark.parametrize("case", BAD)
def test_a_bad_scenario_npz_is_one_scenario_error(tmp_path, case):
    build, reason = BAD[case]
    path = tmp_path / "bad.npz"
    path.write_bytes(build())
    tracemalloc.start()
    try:
        with pytest.raises(S.ScenarioError, match="not a readable NPZ file: .*" + reason):
            SF.read_history(str(path))
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 64 << 20                     # nothing inflated past the bound (3.7 GB bomb)


@pytest.mark.parametrize("case", ["encrypted", "method 98", "raw .npy", "empty", "3.7 GB bomb"])
def test_kss747_fly_refuses_a_bad_npz_in_one_line(tmp_path, case):
    """The CLI: one ``Error:`` line naming the file, exit status 1 (an empty file was an
    EOFError behind ``Aborted!``)."""
    path = tmp_path / "bad.npz"
    path.write_bytes(BAD[case][0]())
    result = CliRunner().invoke(cli.cli, ["fly", "--scenario", str(path)])
    assert result.exit_code == 1
    assert result.output.startswith(f"Error: {path}: not a readable NPZ file: ")
    assert result.output.count("\n") == 1 and "Traceback" not in result.output


def test_a_scenario_npz_of_too_many_frames_is_refused_before_conversion(tmp_path, monkeypatch):
    monkeypatch.setattr(SF, "MAX_FILE_FRAMES", 3)
    path = tmp_path / "long.npz"
    path.write_bytes(archive(good_members(4)))
    with pytest.raises(S.ScenarioError, match="column MFXWB: 4 frames, more than a scenario "
                                              "file may hold \\(3\\)"):
        SF.read_history(str(path))


def digest(h) -> str:
    parts = [h.t, *h.si.values(), *h.discretes.values(), *h.aircraft.values()]
    return hashlib.sha256(b"".join(np.ascontiguousarray(x).tobytes() for x in parts)).hexdigest()


@pytest.mark.parametrize("case", BAD)
def test_a_bad_cache_entry_is_flown_again_and_replaced(tmp_path, monkeypatch, case):
    monkeypatch.setenv("KSS747_CACHE", str(tmp_path))
    h1 = fly("roll", 1.0)
    entry = cache.path_for(h1.meta["cache_key"])
    entry.write_bytes(BAD[case][0]())
    with pytest.warns(CacheWarning, match=f"{entry}: cache entry refused: not a readable NPZ "
                                          f"file: .*{BAD[case][1]}.*; flown again"):
        h2 = fly("roll", 1.0)
    assert digest(h2) == digest(h1)
    assert digest(cache.load(h1.meta["cache_key"], h1.frames)) == digest(h1)
    assert os.listdir(tmp_path) == [entry.name]


def test_the_reader_raises_source_errors_only():
    with pytest.raises(SourceError, match="f.npz: not a readable NPZ file: the file is empty"):
        npzfile.read_npz("f.npz", b"", members=1, inflated=1)
