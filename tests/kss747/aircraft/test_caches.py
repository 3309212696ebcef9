"""The caches are trusted and bounded (docs/reliability.md#caches): ``sigma2.files``' cache rule
and both caches that use it, the translation cache (``sigma2.translate``: object code the
process runs) and the flight cache (``kss747.aircraft.cache``: flown histories).

- a cache directory is made private (0700, every level made) and not used at all if another
  user owns it or others can write it (one ``warning:`` line; the run goes on without it);
- an entry is opened only as this user's regular file of bounded size, no one else able to
  write it: a FIFO (hung ``fly``), a link to /dev/zero (MemoryError), a link out of the cache,
  another's or a world-writable file are refused, compiled or flown again and replaced;
- an entry is replaced as a regular file inside the directory: a link there is replaced
  itself, its target (asm/FLTXREF.asm in the issue) left as it was.

Every test points the caches at a temporary directory.
"""
from __future__ import annotations

import io
import os
import shutil
import stat
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from helpers.caches import (
    OTHER_USER,
    ROOT,
    digest,
    hang_guard,
    mode_of,
    reference_run,
    translated_run,
    whole_entry,
)
from kss747.aircraft import cache, fly
from kss747.errors import OutputError
from sigma2 import files
from sigma2.errors import CacheWarning, SourceError, UntrustedCache

REPO = Path(__file__).resolve().parents[3]


def plant(path: Path, kind: str, victim: Path | None = None) -> None:
    """Put a bad entry at ``path``: a FIFO, a link to /dev/zero, a link to ``victim`` (out of
    the cache), a world-writable file, or another user's file (both holding ``victim``'s
    bytes when given, else the entry's own)."""
    data = victim.read_bytes() if victim else path.read_bytes() if path.exists() else b"x"
    if path.exists() or path.is_symlink():
        path.unlink()
    if kind == "fifo":
        os.mkfifo(path)
    elif kind == "dev-zero":
        path.symlink_to("/dev/zero")
    elif kind == "link-out":
        path.symlink_to(victim)
    else:
        path.write_bytes(data)
        if kind == "world-writable":
            os.chmod(path, 0o666)
        else:
            os.chown(path, OTHER_USER, OTHER_USER)


KINDS = ["fifo", "link-out", "world-writable",
         pytest.param("other-user", marks=pytest.mark.skipif(not ROOT, reason="needs chown"))]
"""The entries planted where a test then writes the cache. A link to /dev/zero is planted
only where nothing is written: a writer that wrongly followed it and renamed over its target
would replace the machine's /dev/zero (CI runs as root)."""


# ------------------------------------------------------------------ the rule (sigma2.files)
def test_a_cache_directory_is_made_private_at_every_level(tmp_path):
    parent = tmp_path / "home"
    parent.mkdir(mode=0o755)
    made = files.private_directory(str(parent / "a" / "b" / "cache"))
    assert made == str(parent / "a" / "b" / "cache")
    for level in ("a", "a/b", "a/b/cache"):
        assert mode_of(parent / level) == 0o700
    assert mode_of(parent) == 0o755                    # what was there is left as it was
    assert files.private_directory(made) == made        # an existing private one is used


@pytest.mark.parametrize("mode", [0o777, 0o775, 0o757])
def test_a_cache_directory_others_can_write_is_not_trusted(tmp_path, mode):
    os.chmod(tmp_path, mode)
    with pytest.raises(UntrustedCache, match=f"cache directory not used: others can write it "
                                             f"\\(mode {mode:04o}\\)"):
        files.private_directory(str(tmp_path))


@pytest.mark.skipif(not ROOT, reason="needs chown")
def test_a_cache_directory_another_user_owns_is_not_trusted(tmp_path):
    os.chown(tmp_path, OTHER_USER, OTHER_USER)
    with pytest.raises(UntrustedCache, match=f"owned by user {OTHER_USER}, not by this user"):
        files.private_directory(str(tmp_path))


def test_a_cache_directory_that_is_a_file_or_under_one_cannot_be_made(tmp_path):
    (tmp_path / "f").write_text("x")
    for path in (tmp_path / "f", tmp_path / "f" / "cache"):
        with pytest.raises(SourceError, match="cannot create the cache directory") as info:
            files.private_directory(str(path))
        assert not isinstance(info.value, UntrustedCache)


def test_a_missing_entry_is_none_and_a_regular_one_is_read(tmp_path):
    assert files.read_cache_entry(str(tmp_path), "e", 10) is None
    (tmp_path / "e").write_bytes(b"0123456789")
    os.chmod(tmp_path / "e", 0o644)
    assert files.read_cache_entry(str(tmp_path), "e", 10) == b"0123456789"
    with pytest.raises(SourceError, match="e: cache entry refused: larger than the limit of 9"):
        files.read_cache_entry(str(tmp_path), "e", 9)


@pytest.mark.parametrize("kind, reason", [
    ("fifo", "it is a FIFO, not a regular file"),
    ("dev-zero", "it is a symbolic link, not a regular file"),
    ("link-out", "it is a symbolic link, not a regular file"),
    ("world-writable", r"others can write it \(mode 0666\)"),
    pytest.param("other-user", f"it is owned by user {OTHER_USER}",
                 marks=pytest.mark.skipif(not ROOT, reason="needs chown"))])
def test_an_entry_is_opened_only_as_a_trusted_regular_file(tmp_path, kind, reason):
    victim = tmp_path / "victim"
    victim.write_bytes(b"a file outside the cache")
    cache_dir = tmp_path / "cache"
    cache_dir.mkdir(mode=0o700)
    plant(cache_dir / "e", kind, victim)
    with hang_guard(), pytest.raises(SourceError, match=f"e: cache entry refused: {reason}"):
        files.read_cache_entry(str(cache_dir), "e", 1 << 20)


def test_a_device_node_entry_is_refused_without_being_read(tmp_path):
    try:
        os.mknod(tmp_path / "e", stat.S_IFCHR | 0o600, os.makedev(1, 5))   # /dev/zero's
    except PermissionError:
        pytest.skip("cannot make a device node here")
    with hang_guard(), pytest.raises(SourceError, match="it is a character device"):
        files.read_cache_entry(str(tmp_path), "e", 1 << 20)


@pytest.mark.parametrize("kind", KINDS)
def test_an_entry_is_replaced_as_a_regular_file_inside_the_directory(tmp_path, kind):
    victim = tmp_path / "victim"
    victim.write_bytes(b"a file outside the cache")
    cache_dir = tmp_path / "cache"
    cache_dir.mkdir(mode=0o700)
    plant(cache_dir / "e", kind, victim)
    with hang_guard():
        files.write_cache_entry(str(cache_dir), "e", b"new entry")
    assert stat.S_ISREG(os.lstat(cache_dir / "e").st_mode) and mode_of(cache_dir / "e") == 0o600
    assert (cache_dir / "e").read_bytes() == b"new entry"
    assert victim.read_bytes() == b"a file outside the cache"
    assert sorted(os.listdir(cache_dir)) == ["e"]                     # no temporary left


def test_a_directory_in_place_of_an_entry_is_not_written_into(tmp_path):
    (tmp_path / "e").mkdir()
    with pytest.raises(SourceError, match="e: cannot write the cache entry"):
        files.write_cache_entry(str(tmp_path), "e", b"x")
    assert os.listdir(tmp_path / "e") == [] and sorted(os.listdir(tmp_path)) == ["e"]


# ------------------------------------------------------------------ the translation cache


def object_code_entry(directory: Path) -> Path:
    """The translation's object-code entry (the other is the kernel library's IR)."""
    (entry,) = directory.glob("blocks-*.o")
    return entry


def test_the_translation_cache_is_made_private(tmp_path):
    """Both entries of a translation, its object code and the kernel library linked into it
    (``kernels.py``), are whole private regular files in a private directory."""
    assert translated_run(tmp_path / "sigma2" / "translated") == reference_run()
    assert mode_of(tmp_path / "sigma2") == mode_of(tmp_path / "sigma2" / "translated") == 0o700
    entries = sorted((tmp_path / "sigma2" / "translated").iterdir())
    assert [e.name.split("-")[0] + e.suffix for e in entries] == ["blocks.o", "kernels.ll"]
    assert all(whole_entry(entry) for entry in entries)


@pytest.mark.parametrize("kind", KINDS)
def test_a_planted_translation_entry_is_refused_compiled_again_and_replaced(tmp_path, kind):
    """The issue's FIFO (``fly`` hung; its link to /dev/zero: the read test above), a link
    to a file out of the cache (whose bytes are a whole entry: refused all the same), an entry
    others can write or another user owns: one warning, the run is the reference's, the entry
    is compiled again into a private regular file and the victim is left as it was."""
    cache_dir = tmp_path / "cache"
    translated_run(cache_dir)
    entry, names = object_code_entry(cache_dir), sorted(os.listdir(cache_dir))
    victim = tmp_path / "victim.o"
    shutil.copy(entry, victim)
    plant(entry, kind, victim)
    with hang_guard(), pytest.warns(CacheWarning, match=f"{entry}: cache entry refused: .*; "
                                                        "compiled again"):
        assert translated_run(cache_dir) == reference_run()
    assert whole_entry(entry) and sorted(os.listdir(cache_dir)) == names
    assert victim.read_bytes() == entry.read_bytes()


def test_a_translation_cache_others_can_write_is_not_used(tmp_path):
    os.chmod(tmp_path, 0o777)
    with pytest.warns(CacheWarning, match="cache directory not used: others can write it "
                                          r"\(mode 0777\).*; translations are compiled"):
        assert translated_run(tmp_path) == reference_run()
    assert os.listdir(tmp_path) == []


RANDOM_CODE = """
import hashlib, os, sys
sys.path.insert(0, {tests!r})
from helpers import caches
directory = sys.argv[1]
caches.translated_run(directory)                      # the entry, then its bytes replaced:
(name,) = [n for n in os.listdir(directory) if n.startswith("blocks-")]
body = bytes(range(256)) * 64                         # not object code, a correct SHA-256
path = os.path.join(directory, name)
os.unlink(path)
with open(path, "wb") as f:
    f.write(hashlib.sha256(body).digest() + body)
os.chmod(path, int(sys.argv[2], 8))
os.chmod(directory, int(sys.argv[3], 8))
print(caches.translated_run(directory) == caches.reference_run())
"""


@pytest.mark.parametrize("file_mode, dir_mode, refusal", [
    ("666", "700", "cache entry refused: others can write it"),
    ("600", "777", "cache directory not used: others can write it")])
def test_random_code_with_a_correct_hash_is_not_loaded_from_an_untrusted_cache(
        tmp_path, file_mode, dir_mode, refusal):
    """The issue's segmentation fault: random bytes under a correct SHA-256 header were loaded
    as object code. Planted where others can write (the file, or the directory), they are
    refused; the run (in a child process: a crash must not take the suite) is the
    reference's, with a one-line warning."""
    cache_dir = tmp_path / "translated"
    done = subprocess.run([sys.executable, "-c", RANDOM_CODE.format(tests=str(REPO / "tests")),
                           str(cache_dir), file_mode, dir_mode], capture_output=True, text=True,
                          timeout=600, env=dict(os.environ, PYTHONPATH=str(REPO)))
    assert done.returncode == 0 and done.stdout == "True\n", done.stderr[-2000:]
    assert refusal in done.stderr


# ------------------------------------------------------------------ the flight cache


def test_the_flight_cache_is_made_private(flight_cache):
    h = fly("roll", 1.0)
    assert mode_of(flight_cache) == 0o700
    entry = cache.path_for(h.meta["cache_key"])
    assert stat.S_ISREG(os.lstat(entry).st_mode) and mode_of(entry) == 0o600


@pytest.mark.parametrize("kind", KINDS)
def test_a_planted_flight_entry_is_refused_flown_again_and_replaced(flight_cache, tmp_path,
                                                                    kind):
    """Never written through a link (docs/reliability.md#caches): a flight-cache entry replaced by a
    link to asm/FLTXREF.asm was overwritten through the link (here a copy of it stands in: the
    package's own file is never put at risk); a FIFO hung ``fly``. Each planted entry is refused
    with one warning, the flight flown again and the entry replaced by a private regular file; the
    victim is left as it was."""
    h1 = fly("roll", 1.0)
    entry = cache.path_for(h1.meta["cache_key"])
    victim = tmp_path / "FLTXREF.asm"
    shutil.copy(REPO / "asm" / "reconstructed" / "FLTXREF.asm", victim)
    before = victim.read_bytes()
    plant(entry, kind, victim)
    with hang_guard(), pytest.warns(CacheWarning, match=f"{entry}: cache entry refused: .*; "
                                                        "flown again"):
        h2 = fly("roll", 1.0)
    assert digest(h2) == digest(h1) and victim.read_bytes() == before
    assert stat.S_ISREG(os.lstat(entry).st_mode) and mode_of(entry) == 0o600
    assert sorted(os.listdir(flight_cache)) == [entry.name]
    assert digest(cache.load(h1.meta["cache_key"], h1.frames)) == digest(h1)


def test_a_flight_cache_others_can_write_is_not_used(flight_cache):
    flight_cache.mkdir()
    os.chmod(flight_cache, 0o777)
    with pytest.warns(CacheWarning, match="cache directory not used: others can write it "
                                          r"\(mode 0777\).*; flights are flown and not kept"):
        h = fly("roll", 1.0)
    assert h.frames == 20 and os.listdir(flight_cache) == []


@pytest.mark.skipif(not ROOT, reason="needs chown")
def test_a_flight_cache_another_user_owns_is_not_used(flight_cache):
    flight_cache.mkdir(mode=0o700)
    os.chown(flight_cache, OTHER_USER, OTHER_USER)
    with pytest.warns(CacheWarning, match=f"owned by user {OTHER_USER}"):
        fly("roll", 1.0)
    assert os.listdir(flight_cache) == []


def test_a_flight_cache_that_cannot_be_made_fails_before_the_flight(flight_cache, monkeypatch):
    flight_cache.write_text("not a directory")
    monkeypatch.setattr("kss747.aircraft.flown.fly_raw", None)         # must not be reached
    with pytest.raises(OutputError, match="flight cache: .*cannot create.*KSS747_CACHE"):
        fly("roll", 1.0)


def test_kss747_fly_says_an_untrusted_cache_in_one_line(tmp_path):
    """At the CLI the refusal is one ``warning:`` line on stderr and the command goes on."""
    directory = tmp_path / "shared"
    directory.mkdir()
    os.chmod(directory, 0o777)
    done = subprocess.run([sys.executable, "-c", "from kss747.cli import cli; cli()", "fly",
                           "--scenario", "roll", "--seconds", "1"], capture_output=True,
                          text=True, timeout=600,
                          env=dict(os.environ, KSS747_CACHE=str(directory),
                                   PYTHONPATH=str(REPO)))
    assert done.returncode == 0, done.stderr
    assert done.stderr == (f"warning: {directory}: cache directory not used: others can write "
                           "it (mode 0777); a cache must be private to its user (chmod 700, or "
                           "another one); flights are flown and not kept\n")


def entry_arrays(path: Path) -> dict:
    """The arrays of an entry, its byte planes made float64 again (``cache._arrays``); written
    back with ``np.savez``, float64 as they are, which the reader takes too."""
    return cache._arrays(str(path), path.read_bytes())


@pytest.mark.parametrize("change, reason", [
    (lambda a: a.update(key=np.array("0" * 32)), "it holds another flight"),
    (lambda a: a.update(extra=np.zeros(3)), "an unknown array 'extra'"),
    (lambda a: a.pop("meta"), "no meta string"),
    (lambda a: a.update(meta=np.array("{not json")), "Expecting property name"),
    (lambda a: a.update(meta=np.array("[1, 2]")), "meta must be a dict"),
    (lambda a: a.update(meta=np.array("[" * 100_000)), "recursion"),
    (lambda a: a.update(t=a["t"][:-1]), "has 19 frames, 20 asked for"),
    (lambda a: a.pop("si/VHR"), "si has no VHR"),
    (lambda a: a.update({"discretes/freeze": np.full(20, 2)}), "must hold 0 or 1"),
    (lambda a: a.update({"si/VHR": np.array(["x"] * 20)}), "must be numbers")])
def test_a_whole_npz_entry_that_is_not_the_flights_history_is_refused(flight_cache, change,
                                                                      reason):
    h1 = fly("roll", 1.0)
    entry = cache.path_for(h1.meta["cache_key"])
    arrays = entry_arrays(entry)
    change(arrays)
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    entry.write_bytes(buffer.getvalue())
    with pytest.warns(CacheWarning, match=f"cache entry refused: .*{reason}"):
        assert cache.load(h1.meta["cache_key"], h1.frames) is None
    with pytest.warns(CacheWarning, match=f"cache entry refused: .*{reason}.*; flown again"):
        assert digest(fly("roll", 1.0)) == digest(h1)          # refused again, flown again
    assert digest(cache.load(h1.meta["cache_key"], h1.frames)) == digest(h1)
