"""hypothesis over the file families (docs/reliability.md#fuzz: a fuzz test per input family,
fixed budget): scenario files (CSV and NPZ: random bytes, mutated valid files, archives of
random members) give a History or one ``ScenarioError``; cache entries (flight and
translation caches, random or mutated, planted in a temporary cache, also as links out of it,
FIFOs, world-writable files) are used if whole or refused and rebuilt: the result is the
reference's, nothing outside the cache is written, the cache holds one whole entry after. No
traceback, no hang (every example is bounded), no crash of the process."""
from __future__ import annotations

import contextlib
import functools
import hashlib
import io
import os
import shutil
import stat
import warnings
import zipfile

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from helpers.caches import hang_guard, mode_of, reference_run, translated_run, whole_entry
from helpers.npz import archive, good_members, npy
from kss747 import scenario_files as SF
from kss747 import scenarios as S
from kss747.aircraft import cache, fly
from sigma2.errors import CacheWarning

FUZZ = settings(max_examples=150, deadline=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])

GOOD_CSV = ("# a scenario\n" + ",".join(("t", *SF.REQUIRED_COLUMNS, "freeze")) + "\n" + "".join(
    ",".join([f"{k * 0.05:.2f}", *("1.0" if c.startswith("VCS") else "0.01"
                                   for c in SF.REQUIRED_COLUMNS), str(k % 2)]) + "\n"
    for k in range(5))).encode()
GOOD_NPZ = archive(good_members(5), zipfile.ZIP_DEFLATED)


@st.composite
def mutated(draw, data: bytes) -> bytes:
    """``data`` with a few bytes flipped, inserted, deleted or a span repeated."""
    out = bytearray(data)
    for _ in range(draw(st.integers(1, 4))):
        at = draw(st.integers(0, max(len(out) - 1, 0)))
        how = draw(st.sampled_from(["flip", "insert", "delete", "repeat", "cut"]))
        if how == "flip" and out:
            out[at] ^= draw(st.integers(1, 255))
        elif how == "insert":
            out[at:at] = draw(st.binary(min_size=1, max_size=8))
        elif how == "delete":
            del out[at:at + draw(st.integers(1, 8))]
        elif how == "repeat":
            out[at:at] = out[at:at + draw(st.integers(1, 64))] * draw(st.integers(1, 20))
        else:
            del out[at:]
    return bytes(out)


MEMBER_NAMES = st.one_of(st.sampled_from([f"{c}.npy" for c in SF.REQUIRED_COLUMNS[:4]]),
                         st.sampled_from(["t.npy", "freeze.npy", "x.npy", "d/", ".npy"]),
                         st.text(max_size=8))
MEMBER_DATA = st.one_of(
    st.binary(max_size=64),
    st.builds(lambda n, kind: npy(np.zeros(n, kind)), st.integers(0, 6),
              st.sampled_from(["f8", "i2", "u1", "?", ">f4", "c16", "U3", "S2", "M8[s]"])),
    st.builds(lambda shape: npy(np.ones(shape)), st.sampled_from([(), (5, 1), (2, 5)])))


@st.composite
def random_archive(draw) -> bytes:
    """A zip of random members, each stored or compressed by any method, some flag bits of
    the headers then set at random."""
    members = draw(st.lists(st.tuples(MEMBER_NAMES, MEMBER_DATA), max_size=5))
    base = dict(good_members(5)) if draw(st.booleans()) else {}
    buffer = io.BytesIO()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")                  # (zipfile: "Duplicate name")
        with zipfile.ZipFile(buffer, "w") as z:
            for name, data in [*base.items(), *members]:
                method = draw(st.sampled_from([zipfile.ZIP_STORED, zipfile.ZIP_DEFLATED,
                                               zipfile.ZIP_BZIP2, zipfile.ZIP_LZMA]))
                z.writestr(zipfile.ZipInfo(name or "x"), data, method)
    data = buffer.getvalue()
    flags = draw(st.sampled_from([0, 0, 0x1, 0x8, 0x20, 0x40, 0x800]))
    first = b"PK\x03\x04\x14\x00"                        # the first local header's flags
    return data.replace(first + b"\x00\x00", first + flags.to_bytes(2, "little"), 1)


def read_or_refuse(tmp_path_factory, name: str, data: bytes) -> None:
    path = tmp_path_factory.mktemp("scenario") / name
    path.write_bytes(data)
    try:
        with hang_guard():
            history = SF.read_history(str(path))
    except S.ScenarioError as exc:
        assert str(exc).startswith(str(path)) and "\n" not in str(exc)
        return
    assert S.check_history(history, history.frames) is not None


@FUZZ
@given(data=st.one_of(st.binary(max_size=300), mutated(GOOD_CSV)))
def test_any_scenario_csv_is_a_history_or_one_scenario_error(tmp_path_factory, data):
    read_or_refuse(tmp_path_factory, "s.csv", data)


@FUZZ
@given(data=st.one_of(st.binary(max_size=300), mutated(GOOD_NPZ), random_archive()))
def test_any_scenario_npz_is_a_history_or_one_scenario_error(tmp_path_factory, data):
    read_or_refuse(tmp_path_factory, "s.npz", data)


# ------------------------------------------------------------------ cache entries
@contextlib.contextmanager
def environment(**values):
    saved = {k: os.environ.get(k) for k in values}
    os.environ.update(values)
    try:
        yield
    finally:
        for k, v in saved.items():
            os.environ.pop(k) if v is None else os.environ.__setitem__(k, v)


def digest(h) -> str:
    parts = [h.t, *h.si.values(), *h.discretes.values(), *h.aircraft.values()]
    return hashlib.sha256(b"".join(np.ascontiguousarray(x).tobytes() for x in parts)).hexdigest()


@functools.lru_cache(maxsize=1)
def reference():
    """The flight every planted flight-cache entry must give."""
    return fly("roll", 1.0, use_cache=False)
ENTRY_KINDS = st.sampled_from(["file", "file", "file", "link-out", "fifo", "world-writable"])


def planted(tmp_path_factory, entry_name: str, good: bytes, data: bytes, kind: str):
    """A private cache directory holding ``data`` as ``entry_name`` (as ``kind``), and a
    victim file outside it; (directory, entry, victim)."""
    base = tmp_path_factory.mktemp("planted")
    directory, victim = base / "cache", base / "victim"
    directory.mkdir(mode=0o700)
    victim.write_bytes(data)
    entry = directory / entry_name
    if kind == "link-out":
        entry.symlink_to(victim)
    elif kind == "fifo":
        os.mkfifo(entry)
    else:
        entry.write_bytes(data)
        os.chmod(entry, 0o666 if kind == "world-writable" else 0o600)
    return directory, entry, victim


@pytest.fixture(scope="module")
def good_flight(tmp_path_factory) -> bytes:
    """A whole flight-cache entry of ``reference()``."""
    directory = tmp_path_factory.mktemp("good") / "cache"
    with environment(KSS747_CACHE=str(directory)):
        fly("roll", 1.0)
    (entry,) = directory.iterdir()
    return entry.read_bytes()


@settings(FUZZ, max_examples=60)
@given(data=st.data(), kind=ENTRY_KINDS)
def test_any_flight_cache_entry_is_used_whole_or_flown_again(tmp_path_factory, good_flight,
                                                            data, kind):
    good = good_flight
    bad = data.draw(st.one_of(st.binary(max_size=400), mutated(good), random_archive(),
                              st.just(good)))
    name = cache.path_for(reference().meta["cache_key"]).name
    directory, entry, victim = planted(tmp_path_factory, name, good, bad, kind)
    with environment(KSS747_CACHE=str(directory)), hang_guard(), \
            warnings.catch_warnings(record=True) as said:
        warnings.simplefilter("always")
        assert digest(fly("roll", 1.0)) == digest(reference())
        assert digest(cache.load(reference().meta["cache_key"], reference().frames)) == \
            digest(reference())
    assert all(w.category is CacheWarning for w in said)
    refused = [w for w in said if "refused" in str(w.message)]
    assert len(refused) <= 1 and (refused or (kind == "file" and entry.read_bytes() == bad))
    assert victim.read_bytes() == bad and os.listdir(directory) == [name]
    assert stat.S_ISREG(os.lstat(entry).st_mode) and mode_of(entry) == 0o600


@pytest.fixture(scope="module")
def good_translation(tmp_path_factory) -> dict[str, tuple[str, bytes]]:
    """The whole translation-cache entries of ``test_caches.PROGRAM``: its object code
    (``blocks``) and the kernel library's IR linked into it (``kernels``), (name, bytes)."""
    directory = tmp_path_factory.mktemp("good") / "cache"
    translated_run(directory)
    return {entry.name.split("-")[0]: (entry.name, entry.read_bytes())
            for entry in directory.iterdir()}


@settings(FUZZ, max_examples=40)
@given(data=st.data(), kind=ENTRY_KINDS, which=st.sampled_from(["blocks", "kernels"]))
def test_any_translation_cache_entry_is_used_whole_or_compiled_again(tmp_path_factory,
                                                                      good_translation, data,
                                                                      kind, which):
    """Random or mutated object files or kernel libraries, and whole ones (a correct SHA-256
    over random bytes too) planted where they must not be trusted: the run is the reference's
    and both entries are whole after. The object code is planted beside a whole library; the
    library alone (so that the object code is compiled again, reading it). (A whole entry of
    random code in the private cache would be run: that is the trust model,
    docs/reliability.md#caches.)"""
    name, good = good_translation[which]
    body = data.draw(st.binary(min_size=1, max_size=300))
    hashed = hashlib.sha256(body).digest() + body
    if kind == "file":
        bad = data.draw(st.one_of(st.binary(max_size=300), mutated(good), st.just(good)))
    else:
        bad = data.draw(st.sampled_from([good, hashed]))
    directory, entry, victim = planted(tmp_path_factory, name, good, bad, kind)
    if which == "blocks":
        library, text = good_translation["kernels"]
        (directory / library).write_bytes(text)
        os.chmod(directory / library, 0o600)
    with hang_guard(), warnings.catch_warnings():
        warnings.simplefilter("ignore", CacheWarning)
        assert translated_run(directory) == reference_run()
    names = sorted(name for name, _ in good_translation.values())
    assert victim.read_bytes() == bad and sorted(os.listdir(directory)) == names
    assert all(whole_entry(directory / name) for name in names)
    assert entry.read_bytes() == good or entry.read_bytes() == bad
    shutil.rmtree(directory.parent)
