"""A cache a user can live with (docs/reliability.md#caches-where-how-big-clearing-kss747-cache):
``kss747 cache`` shows where both caches are, their entries and size, ``--clear`` empties them (only
this program's regular entry files); each keeps at most its limit, the least recently used entries
evicted first, the last use recorded on a hit without rewriting the entry; flight entries are
compressed.

Every test points the caches at its own temporary directory.
"""
from __future__ import annotations

import io
import json
import os
import subprocess
import sys
import time
import zipfile
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from helpers.caches import OTHER_USER, ROOT, digest, translated_run
from kss747.aircraft import cache, fly
from kss747.cli import cli
from kss747.errors import OutputError
from sigma2 import cache_entries, files
from sigma2.errors import CacheWarning, SettingError

REPO = Path(__file__).resolve().parents[3]
HOUR_AGO = time.time() - 3600
ENTRY = cache_entries.Entry


@pytest.fixture
def caches(tmp_path, monkeypatch) -> tuple[Path, Path]:
    """(flight cache, translation cache) of this test, neither made yet."""
    flights, translations = tmp_path / "kss747", tmp_path / "translated"
    monkeypatch.setenv("KSS747_CACHE", str(flights))
    monkeypatch.setenv("SIGMA2_TRANSLATE_DIR", str(translations))
    return flights, translations


def age(path: Path, seconds_ago: float) -> None:
    """Set the last use (modification time) of ``path`` so long ago."""
    when = time.time() - seconds_ago
    os.utime(path, (when, when), follow_symlinks=False)


def run(*args: str, env: dict | None = None):
    result = CliRunner().invoke(cli, ["cache", *args], env=env)
    return result.exit_code, result.stdout, result.stderr


# ------------------------------------------------------------------ sizes and limits
@pytest.mark.parametrize("text, size", [
    ("0", 0), ("1234", 1234), (" 500M ", 500_000_000), ("500MB", 500_000_000), ("2G", 2 * 10**9),
    ("10k", 10_000), ("10KB", 10_000), ("1.5GiB", 3 << 29), ("64Mi", 64 << 20), ("7B", 7),
    ("12x", None), ("1_0", None), ("١٠", None), ("-5", None), ("inf", None), ("1e6", None),
    ("M", None), ("5 MiBs", None)])
def test_a_size_is_ascii_decimal_with_an_optional_unit(text, size):
    assert cache_entries.parse_size(text) == size


def test_a_limit_that_is_no_size_is_a_setting_error(monkeypatch):
    monkeypatch.setenv("X_LIMIT", "lots")
    with pytest.raises(SettingError, match=r"X_LIMIT='lots': not a size"):
        cache_entries.limit("X_LIMIT", 5)
    for unset in ("", "  "):
        monkeypatch.setenv("X_LIMIT", unset)
        assert cache_entries.limit("X_LIMIT", 5) == 5
    monkeypatch.delenv("X_LIMIT")
    assert cache_entries.limit("X_LIMIT", 5) == 5


@pytest.mark.parametrize("size, text", [(0, "0 B"), (999, "999 B"), (47_000, "47 kB"),
                                        (19_190_785, "19.2 MB"), (500_000_000, "500 MB"),
                                        (1_500_000_000, "1.5 GB")])
def test_sizes_are_shown_in_powers_of_1000(size, text):
    assert cache_entries.format_size(size) == text


# ------------------------------------------------------------------ what lies in a directory
PATTERN = cache.ENTRY


def name(i: int) -> str:
    return f"flown-{i:032x}.npz"


def populated(directory: Path, victim: Path) -> dict[str, Path]:
    """A cache directory holding two entries, an old leftover and a young temporary file of
    ``write_cache_entry``, and what is not this program's: a link named as an entry (to
    ``victim``), a directory and a FIFO named as entries, another file, another program's
    temporary file."""
    directory.mkdir(mode=0o700)
    paths = {k: directory / n for k, n in [
        ("a", name(1)), ("b", name(2)), ("leftover", f".{name(3)}.abcd_123.tmp"),
        ("writing", f".{name(4)}.x1y2z3w4.tmp"), ("link", name(5)), ("dir", name(6)),
        ("fifo", name(7)), ("other", "notes.txt"), ("foreign", ".other.abcdefgh.tmp")]}
    for k in ("a", "b", "leftover", "writing", "other", "foreign"):
        paths[k].write_bytes(k.encode() * 100)
    paths["link"].symlink_to(victim)
    paths["dir"].mkdir()
    os.mkfifo(paths["fifo"])
    age(paths["a"], 30)
    age(paths["leftover"], 2 * cache_entries.LEFTOVER_S)
    return paths


def test_a_survey_tells_entries_leftovers_and_what_is_not_ours(tmp_path):
    victim = tmp_path / "victim"
    victim.write_bytes(b"not the cache's")
    paths = populated(tmp_path / "c", victim)
    found = cache_entries.survey(str(tmp_path / "c"), PATTERN)
    assert found.exists and found.refused is None
    assert [e.name for e in found.entries] == [name(1), name(2)]         # oldest use first
    assert found.size == 200 and [e.name for e in found.leftovers] == [paths["leftover"].name]
    assert found.others == 5                      # link, dir, fifo, notes.txt, .other...tmp
    assert not cache_entries.survey(str(tmp_path / "missing"), PATTERN).exists
    assert not (tmp_path / "missing").exists()                          # nothing made


def test_clear_removes_only_this_programs_entries_and_leftovers(tmp_path):
    victim = tmp_path / "victim"
    victim.write_bytes(b"not the cache's")
    paths = populated(tmp_path / "c", victim)
    removed = cache_entries.clear(str(tmp_path / "c"), PATTERN)
    assert sorted(e.name for e in removed) == sorted([name(1), name(2), paths["leftover"].name])
    left = {k for k, p in paths.items() if os.path.lexists(p)}
    assert left == {"writing", "link", "dir", "fifo", "other", "foreign"}
    assert victim.read_bytes() == b"not the cache's" and paths["link"].is_symlink()
    assert cache_entries.clear(str(tmp_path / "missing"), PATTERN) == []


@pytest.mark.skipif(not ROOT, reason="needs chown")
def test_another_users_file_named_as_an_entry_is_left(tmp_path):
    (tmp_path / "c").mkdir(mode=0o700)
    theirs = tmp_path / "c" / name(1)
    theirs.write_bytes(b"x")
    os.chown(theirs, OTHER_USER, OTHER_USER)
    assert cache_entries.clear(str(tmp_path / "c"), PATTERN) == [] and theirs.exists()


def sized(directory: Path, sizes: list[int], named=name) -> list[Path]:
    """Entries of these sizes (names ``named(i)``), the first the least recently used."""
    directory.mkdir(mode=0o700, exist_ok=True)
    out = []
    for i, size in enumerate(sizes):
        path = directory / named(i)
        path.write_bytes(b"x" * size)
        age(path, 100 - i)
        out.append(path)
    return out


def test_eviction_removes_the_least_recently_used_until_the_rest_fit(tmp_path):
    paths = sized(tmp_path, [100, 100, 100, 100])
    age(paths[0], 1)                                                     # used just now
    removed = cache_entries.evict(str(tmp_path), PATTERN, 250)
    assert [e.name for e in removed] == [paths[1].name, paths[2].name]
    assert [p.exists() for p in paths] == [True, False, False, True]
    assert cache_entries.evict(str(tmp_path), PATTERN, 250) == []


def test_eviction_keeps_the_entry_just_written_and_removes_leftovers(tmp_path):
    paths = sized(tmp_path, [300, 100, 100])
    leftover = tmp_path / f".{name(9)}.abcdefgh.tmp"
    leftover.write_bytes(b"y" * 1000)
    age(leftover, 2 * cache_entries.LEFTOVER_S)
    removed = cache_entries.evict(str(tmp_path), PATTERN, 150, keep=frozenset([paths[0].name]))
    assert {e.name for e in removed} == {leftover.name, paths[1].name, paths[2].name}
    assert paths[0].exists()                       # alone over the limit: the writer's own


def test_an_entry_rewritten_after_the_survey_is_not_removed(tmp_path):
    """Another process replaced the entry (a new inode, now recent) between this survey and
    its removal: it is left; one already removed is skipped."""
    (old,) = sized(tmp_path, [10])
    surveyed = cache_entries.survey(str(tmp_path), PATTERN).entries
    files.write_cache_entry(str(tmp_path), old.name, b"new")
    fd = os.open(tmp_path, os.O_RDONLY | os.O_DIRECTORY)
    try:
        assert cache_entries._remove(fd, surveyed) == [] and old.read_bytes() == b"new"
        os.unlink(old)
        assert cache_entries._remove(fd, surveyed) == []
    finally:
        os.close(fd)


def test_a_hit_records_the_use_without_rewriting_the_entry(tmp_path):
    (path,) = sized(tmp_path, [10])
    before = os.stat(path)
    assert files.read_cache_entry(str(tmp_path), path.name, 100) == b"x" * 10
    assert os.stat(path).st_mtime == before.st_mtime                    # a plain read: no use
    assert files.read_cache_entry(str(tmp_path), path.name, 100, touch=True) == b"x" * 10
    after = os.stat(path)
    assert after.st_mtime > before.st_mtime + 50 and after.st_ino == before.st_ino
    assert path.read_bytes() == b"x" * 10


def test_a_hit_on_a_cache_whose_times_cannot_be_set_is_still_served(tmp_path, monkeypatch):
    """A read-only file system (EROFS): the entry is read; only its use goes unrecorded."""
    (path,) = sized(tmp_path, [10])
    before = os.stat(path).st_mtime

    def read_only(*args, **kwargs):
        raise OSError(30, "Read-only file system")
    monkeypatch.setattr(files.os, "utime", read_only)
    assert files.read_cache_entry(str(tmp_path), path.name, 100, touch=True) == b"x" * 10
    assert os.stat(path).st_mtime == before


# ------------------------------------------------------------------ the flight cache
def members(path: Path) -> list[zipfile.ZipInfo]:
    with zipfile.ZipFile(path) as z:
        return z.infolist()


def test_flight_entries_are_deflated_byte_planes_and_read_back_bit_for_bit(caches):
    """Format 1 was ``np.savez`` (stored): 35 MB a flight-hour; 20 s of roll are 0.67 of it."""
    h = fly("roll", 20.0)
    entry = cache.path_for(h.meta["cache_key"])
    infos = members(entry)
    assert {i.compress_type for i in infos} == {zipfile.ZIP_DEFLATED}
    names = {i.filename for i in infos}
    assert "si/UBD.planes.npy" in names and "discretes/on_ground.npy" in names
    plain = io.BytesIO()
    np.savez(plain, t=h.t, key=np.array(h.meta["cache_key"]),
             meta=np.array(json.dumps(h.meta)), **{f"si/{k}": v for k, v in h.si.items()},
             **{f"discretes/{k}": v for k, v in h.discretes.items()},
             **{f"aircraft/{k}": v for k, v in h.aircraft.items()})
    assert entry.stat().st_size < 0.8 * len(plain.getvalue())
    hit = cache.load(h.meta["cache_key"], h.frames)
    assert digest(hit) == digest(h) and hit.meta == h.meta
    assert all(v.dtype == np.float64 for v in (hit.t, *hit.si.values(), *hit.aircraft.values()))


def test_byte_planes_of_another_shape_are_refused_and_flown_again(caches):
    h = fly("roll", 1.0)
    entry = cache.path_for(h.meta["cache_key"])
    buffer = io.BytesIO()
    with zipfile.ZipFile(entry) as z, zipfile.ZipFile(buffer, "w") as out:
        for info in z.infolist():
            data = z.read(info)
            if info.filename == "si/UBD.planes.npy":
                planes = np.load(io.BytesIO(data))
                np.save(b := io.BytesIO(), planes[:7])
                data = b.getvalue()
            out.writestr(info.filename, data)
    entry.write_bytes(buffer.getvalue())
    with pytest.warns(CacheWarning, match=r"cache entry refused: array 'si/UBD': dtype uint8, "
                                          r"shape \(7, 20\) \(not 8 byte planes\); flown again"):
        assert digest(fly("roll", 1.0)) == digest(h)


def test_the_flight_cache_evicts_the_least_recently_used(caches, monkeypatch):
    """Three flights into a cache that holds two: the one used longest ago goes (a hit
    counts as a use: the first flight, read again, stays)."""
    flights, _ = caches
    a, b = fly("roll", 2.0), fly("roll", 2.05)
    entry_a, entry_b = (cache.path_for(h.meta["cache_key"]) for h in (a, b))
    age(entry_a, 100)
    age(entry_b, 50)
    assert digest(fly("roll", 2.0)) == digest(a)                     # a hit: a is used now
    assert time.time() - entry_a.stat().st_mtime < 25
    monkeypatch.setenv("KSS747_CACHE_LIMIT", str(int(2.5 * entry_a.stat().st_size)))
    c = fly("roll", 1.95)
    assert sorted(flights.iterdir()) == sorted([entry_a, cache.path_for(c.meta["cache_key"])])


def test_a_limit_of_zero_keeps_nothing_and_one_too_small_says_so(caches, monkeypatch):
    flights, _ = caches
    monkeypatch.setenv("KSS747_CACHE_LIMIT", "0")
    fly("roll", 1.0)
    assert list(flights.iterdir()) == []
    monkeypatch.setenv("KSS747_CACHE_LIMIT", "1k")
    with pytest.warns(CacheWarning, match=r"is larger than the flight cache's limit of 1 kB "
                                          r"\(KSS747_CACHE_LIMIT\); the flight is not kept"):
        fly("roll", 1.0)
    assert list(flights.iterdir()) == []


def test_a_bad_limit_fails_before_the_flight(caches, monkeypatch):
    monkeypatch.setenv("KSS747_CACHE_LIMIT", "half")
    monkeypatch.setattr("kss747.aircraft.flown.fly_raw", None)         # must not be reached
    with pytest.raises(OutputError, match=r"the flight cache: KSS747_CACHE_LIMIT='half': not "
                                          "a size"):
        fly("roll", 1.0)


TWO_WRITERS = """
import sys
from kss747.aircraft import fly
print(fly("roll", float(sys.argv[1])).frames)
"""


def test_two_processes_evicting_at_once_leave_whole_entries_within_the_limit(caches):
    """Two processes flying into a cache that holds about one of their flights at a time:
    both succeed, and what is left is whole entries (each read back as its flight), no
    temporary file, within the limit."""
    flights, _ = caches
    size = cache.path_for(fly("roll", 3.0).meta["cache_key"]).stat().st_size
    env = dict(os.environ, PYTHONPATH=str(REPO), KSS747_CACHE_LIMIT=str(int(1.5 * size)))
    runs = [subprocess.Popen([sys.executable, "-c", TWO_WRITERS, seconds], env=env,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            for seconds in ("2.95", "3.05")]
    outputs = [r.communicate(timeout=600) for r in runs]
    assert [r.returncode for r in runs] == [0, 0], outputs
    assert [o[0] for o in outputs] == ["59\n", "61\n"]
    left = sorted(flights.iterdir())
    assert all(cache.ENTRY.fullmatch(p.name) for p in left)
    assert sum(p.stat().st_size for p in left) <= int(1.5 * size)
    for p in left:
        key = p.name[len("flown-"):-len(".npz")]
        assert cache.load(key, len(cache._arrays(str(p), p.read_bytes(), ("t",))["t"]))


# ------------------------------------------------------------------ the translation cache
def test_a_translation_hit_is_a_use_and_the_oldest_translations_go(caches, monkeypatch):
    _, translations = caches
    first = translated_run(translations)
    (entry,) = translations.glob("blocks-*.o")
    age(entry, 1000)
    assert translated_run(translations) == first
    assert time.time() - entry.stat().st_mtime < 500                    # the hit: a use
    size = entry.stat().st_size
    (library,) = translations.glob("kernels-*.ll")      # the kernel library linked in
    planted = sized(translations, [size] * 3, lambda i: f"blocks-{i:032x}.o")
    monkeypatch.setenv("SIGMA2_TRANSLATE_LIMIT", str(2 * size + library.stat().st_size))
    entry.unlink()
    assert translated_run(translations) == first                        # compiled, kept
    assert sorted(translations.iterdir()) == sorted([entry, planted[-1], library])


def test_a_bad_translation_limit_is_a_warning_and_the_default(caches, monkeypatch):
    _, translations = caches
    monkeypatch.setenv("SIGMA2_TRANSLATE_LIMIT", "plenty")
    with pytest.warns(CacheWarning, match=r"SIGMA2_TRANSLATE_LIMIT='plenty': not a size .*; "
                                          "the default 100 MB is used"):
        translated_run(translations)
    assert len(list(translations.glob("blocks-*.o"))) == 1


# ------------------------------------------------------------------ kss747 cache
def test_kss747_cache_shows_both_caches_without_making_them(caches):
    flights, translations = caches
    code, out, err = run()
    assert code == 0, err
    assert out == (f"flight cache: {flights} ($KSS747_CACHE)\n  not made yet: no entries; at "
                   "most 500 MB (default; $KSS747_CACHE_LIMIT unset); the least recently used "
                   f"go first\ntranslation cache: {translations} ($SIGMA2_TRANSLATE_DIR)\n  not "
                   "made yet: no entries; at most 100 MB (default; $SIGMA2_TRANSLATE_LIMIT "
                   "unset); the least recently used go first\n")
    assert not flights.exists() and not translations.exists()


def test_kss747_cache_lists_each_flight(caches):
    flights, _ = caches
    roll = fly("roll", 1.0)
    fly("turbulence", 0.5, severity=4, seed=1, model="milspec")
    entry = cache.path_for(roll.meta["cache_key"])
    age(entry, 3600)
    used = entry.stat().st_mtime
    code, out, err = run("--list", "--json")
    assert code == 0, err
    found = json.loads(out)["flight_cache"]
    assert found["entries"] == 2 and found["directory"] == str(flights)
    assert found["bytes"] == sum(p.stat().st_size for p in flights.iterdir())
    first, second = found["list"]                                    # least recently used first
    assert first == {"file": entry.name, "bytes": entry.stat().st_size,
                     "last_use": first["last_use"], "scenario": "roll", "params": {},
                     "frames": 20, "seconds": 1.0, "current": True}
    assert abs(time.mktime(time.strptime(first["last_use"][:19], "%Y-%m-%dT%H:%M:%S"))
               - used) < 1
    assert second["scenario"] == "turbulence" and second["seconds"] == 0.5
    assert second["params"] == {"severity": 4, "seed": 1, "model": "milspec"}
    assert entry.stat().st_mtime == used                             # a listing is no use
    code, out, err = run("--list")
    assert code == 0 and "2 entries" in out
    assert "      1 s  roll        -\n" in out
    assert "    0.5 s  turbulence  severity=4, seed=1, model=milspec" in out


def test_kss747_cache_lists_damaged_and_stale_entries(caches):
    flights, _ = caches
    h = fly("roll", 1.0)
    entry = cache.path_for(h.meta["cache_key"])
    stale = flights / name(1)                    # a flight of this name's key no longer
    stale.write_bytes(cache.encode_entry(name(1)[6:-4], h))
    broken = flights / name(2)
    broken.write_bytes(b"PK not a zip")
    code, out, err = run("--list", "--json")
    assert code == 0, err
    by_file = {i["file"]: i for i in json.loads(out)["flight_cache"]["list"]}
    assert by_file[entry.name]["current"] and not by_file[stale.name]["current"]
    assert by_file[broken.name]["damaged"].startswith("cache entry refused: not a readable NPZ")
    code, out, err = run("--list")
    assert "(stale: an older program or jsbsim; never read)" in out
    assert "damaged: cache entry refused: not a readable NPZ file" in out


def test_kss747_cache_clear_empties_the_flight_cache_only(caches, tmp_path):
    flights, translations = caches
    fly("roll", 1.0)
    translated_run(translations)
    victim = tmp_path / "victim"
    victim.write_bytes(b"keep me")
    (flights / name(9)).symlink_to(victim)
    (flights / "README").write_text("mine")
    size = sum(p.stat().st_size for p in flights.glob("flown-*.npz") if not p.is_symlink())
    code, out, err = run("--clear")
    assert code == 0, err
    assert out == (f"flight cache: removed 1 file ({cache_entries.format_size(size)}) from "
                   f"{flights}; 2 other files left as they are\n")
    assert sorted(p.name for p in flights.iterdir()) == sorted(["README", name(9)])
    assert victim.read_bytes() == b"keep me"
    assert sorted(p.name.split("-")[0] for p in translations.iterdir()) == ["blocks", "kernels"]
    code, out, err = run("--clear-translations", "--json")
    assert code == 0, err
    cleared = json.loads(out)["cleared"]["translation_cache"]
    assert cleared["removed"] == 2 and cleared["entries"] == 0     # object code, kernel library
    assert list(translations.iterdir()) == []
    code, out, err = run("--clear", "--clear-translations")
    assert code == 0 and out.count("removed 0 files") == 2


def test_kss747_cache_clear_of_a_missing_cache_makes_nothing(caches):
    flights, _ = caches
    code, out, err = run("--clear")
    assert code == 0 and out == f"flight cache: {flights} does not exist: nothing to remove\n"
    assert not flights.exists()


@pytest.mark.parametrize("env, message", [
    ({"KSS747_CACHE_LIMIT": "12x"}, "Error: the flight cache: KSS747_CACHE_LIMIT='12x': not a "
                                    "size (bytes, or with a unit: 500M, 2G, 1.5GiB; 0 keeps "
                                    "nothing)\n"),
    ({"KSS747_CACHE": "/etc/passwd"}, "Error: the flight cache: /etc/passwd: cannot read the "
                                      "cache directory: it is not a directory\n")])
def test_kss747_cache_errors_are_one_line(caches, env, message):
    code, out, err = run(env=env)
    assert code == 1 and err == message


def test_kss747_cache_says_a_bad_translation_limit_and_uses_the_default(caches):
    done = subprocess.run([sys.executable, "-c", "from kss747.cli import cli; cli()",
                           "cache"], capture_output=True, text=True, timeout=600,
                          env=dict(os.environ, PYTHONPATH=str(REPO),
                                   SIGMA2_TRANSLATE_LIMIT="lots"))
    assert done.returncode == 0
    assert done.stderr == ("warning: SIGMA2_TRANSLATE_LIMIT='lots': not a size (bytes, or with "
                           "a unit: 500M, 2G, 1.5GiB; 0 keeps nothing); the default 100 MB is "
                           "used\n")


def test_kss747_cache_shows_a_cache_it_does_not_use(caches):
    flights, _ = caches
    flights.mkdir()
    os.chmod(flights, 0o777)
    code, out, err = run()
    assert code == 0
    assert "NOT USED: others can write it (mode 0777)" in out


def test_clear_and_list_are_not_given_together(caches):
    code, out, err = run("--clear", "--list")
    assert code == 2 and "--list shows the caches; it takes no --clear" in err
