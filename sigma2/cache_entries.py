"""What lies in a cache directory (``sigma2.files``' caches): its entries and their last use,
the size limit, least-recently-used eviction, clearing.

An **entry** is a regular file of this user's, directly in the directory, whose name is the
cache's pattern (``blocks-<hash>.o``, ``flown-<key>.npz``). Its **last use** is its
modification time: set when the entry is written, and again on each hit through the open file
(``files.read_cache_entry(touch=True)``), as ccache does. Nothing is rewritten and there is no
index to damage or to race: two processes at once each see what the directory holds.
A temporary file of ``files.write_cache_entry`` (``.NAME.XXXXXXXX.tmp``) older than
``LEFTOVER_S`` is a **leftover** of a writer that was killed, and goes with the entries; a
younger one is a write under way. **Everything else** (other names, symbolic links, never
followed, directories, FIFOs, other users' files) is counted and left as it is.

``evict`` removes leftovers, then entries least recently used first, until the entries left
fit in the limit; ``clear`` removes every entry and leftover. Each removal unlinks a name in
the open directory (``dir_fd``) after checking it is still the regular file that was surveyed
(same inode): an entry rewritten meanwhile by another process, now recent, is left, and one
already removed by another process is skipped.
"""
from __future__ import annotations

import contextlib
import os
import re
import stat
import time
from dataclasses import dataclass, field

from sigma2 import files
from sigma2.errors import SettingError, SourceError

LEFTOVER_S = 3600.0
"""s: a temporary file older than this is a killed writer's leftover (a write takes seconds)."""
_LEFTOVER = re.compile(r"\.(?P<entry>.+)\.[A-Za-z0-9_]{8}\.tmp")
"""``write_cache_entry``'s temporary names (``tempfile.mkstemp``: 8 random characters)."""
_SIZE = re.compile(r"([0-9]+(?:\.[0-9]+)?)[ \t]*(?:([kKMGT])(i?)B?|B)?")
"""A size: ASCII decimal, with an optional unit: B, k/K, M, G, T (powers of 1000) or Ki, Mi,
Gi, Ti (powers of 1024), each optionally followed by B."""
_POWER = {"k": 1, "K": 1, "M": 2, "G": 3, "T": 4}


@dataclass(frozen=True)
class Entry:
    """One file of the directory: its name, size (bytes), last use (s since the epoch: its
    modification time) and inode (checked again before it is removed)."""
    name: str
    size: int
    last_use: float
    inode: int


@dataclass
class Survey:
    """A cache directory as it is: ``directory`` (its real path, or the absolute path when it
    does not exist), whether it ``exists``, why the cache does not use it (``refused``: another
    user's, or others can write it; None if it is used), its ``entries`` (least recently used
    first), ``leftovers`` and the number of ``others``."""
    directory: str
    exists: bool
    refused: str | None = None
    entries: list[Entry] = field(default_factory=list)
    leftovers: list[Entry] = field(default_factory=list)
    others: int = 0

    @property
    def size(self) -> int:
        """bytes: the entries' sizes together."""
        return sum(e.size for e in self.entries)


@contextlib.contextmanager
def _opened(directory: str):
    """The directory open (its file descriptor; a link as its last component is not followed)."""
    fd = os.open(directory, os.O_RDONLY | os.O_DIRECTORY | os.O_NOFOLLOW | os.O_CLOEXEC)
    try:
        yield fd
    finally:
        os.close(fd)


def _survey(fd: int, directory: str, pattern: re.Pattern, now: float) -> Survey:
    found = Survey(directory, True, files.distrust(os.fstat(fd)))
    for item in os.scandir(fd):
        try:
            st = item.stat(follow_symlinks=False)
        except FileNotFoundError:                   # (removed meanwhile)
            continue
        mine = stat.S_ISREG(st.st_mode) and st.st_uid == os.geteuid()
        entry = Entry(item.name, st.st_size, st.st_mtime, st.st_ino)
        leftover = _LEFTOVER.fullmatch(item.name)
        if mine and pattern.fullmatch(item.name):
            found.entries.append(entry)
        elif mine and leftover and pattern.fullmatch(leftover["entry"]):
            if now - st.st_mtime > LEFTOVER_S:     # (a younger one: a write under way)
                found.leftovers.append(entry)
        else:
            found.others += 1
    found.entries.sort(key=lambda e: (e.last_use, e.name))
    return found


def survey(path: str, pattern: re.Pattern) -> Survey:
    """The cache directory ``path`` as it is (made by no one here: a missing one is a
    ``Survey`` that does not exist). A ``SourceError`` naming it if it is not a directory or
    cannot be read."""
    directory = os.path.realpath(path)
    try:
        with _opened(directory) as fd:
            return _survey(fd, directory, pattern, time.time())
    except FileNotFoundError:
        return Survey(os.path.abspath(path), False)
    except OSError as e:
        reason = "it is not a directory" if isinstance(e, NotADirectoryError) else e.strerror
        raise SourceError(path, 0, 0, f"cannot read the cache directory: {reason or e}") from None


def _remove(fd: int, entries: list[Entry]) -> list[Entry]:
    """Those of ``entries`` removed: each unlinked if its name is still the regular file
    surveyed (same inode)."""
    removed = []
    for entry in entries:
        with contextlib.suppress(FileNotFoundError):
            st = os.lstat(entry.name, dir_fd=fd)
            if stat.S_ISREG(st.st_mode) and st.st_ino == entry.inode:
                os.unlink(entry.name, dir_fd=fd)
                removed.append(entry)
    return removed


def _change(path: str, pattern: re.Pattern, choose) -> list[Entry]:
    """Remove ``choose(survey)`` of the directory ``path``; the entries removed. A
    ``SourceError`` naming the directory if it cannot be read or an entry cannot be removed."""
    directory = os.path.realpath(path)
    try:
        with _opened(directory) as fd:
            return _remove(fd, choose(_survey(fd, directory, pattern, time.time())))
    except FileNotFoundError:
        return []
    except OSError as e:
        raise SourceError(path, 0, 0, f"cannot remove cache entries: {e.strerror or e}") from None


def evict(path: str, pattern: re.Pattern, limit: int, keep: frozenset[str] = frozenset()
          ) -> list[Entry]:
    """Remove the leftovers of the cache directory ``path``, then its entries least recently
    used first (none named in ``keep``: the entry just written) until those left take at most
    ``limit`` bytes; the files removed."""
    def chosen(found: Survey) -> list[Entry]:
        over = found.size - limit
        out = list(found.leftovers)
        for entry in found.entries:
            if over <= 0:
                break
            if entry.name not in keep:
                out.append(entry)
                over -= entry.size
        return out
    return _change(path, pattern, chosen)


def clear(path: str, pattern: re.Pattern) -> list[Entry]:
    """Remove every entry and leftover of the cache directory ``path`` (nothing else that lies
    there); the files removed."""
    return _change(path, pattern, lambda found: found.entries + found.leftovers)


def parse_size(text: str) -> int | None:
    """bytes: the size ``text`` (``_SIZE``: ``500M``, ``2G``, ``1.5GiB``, ``0``, blanks around
    it allowed), or None if it is none."""
    match = _SIZE.fullmatch(text.strip(" \t"))
    if not match:
        return None
    number, unit, binary = match.groups()
    base = 1024 if binary else 1000
    return int(float(number) * base ** _POWER[unit]) if unit else int(float(number))


def limit(variable: str, default: int) -> int:
    """bytes: the size limit set by the environment variable ``variable``, else ``default``;
    a ``SettingError`` if it holds no size."""
    text = os.environ.get(variable)
    if text is None or not text.strip(" \t"):
        return default
    size = parse_size(text)
    if size is None:
        raise SettingError(f"{variable}={text!r:.60}: not a size (bytes, or with a unit: "
                           "500M, 2G, 1.5GiB; 0 keeps nothing)")
    return size


def format_size(size: int) -> str:
    """``size`` bytes for people: ``35 B``, ``612 kB``, ``19.2 MB``, ``1.5 GB`` (powers of
    1000)."""
    for unit, scale in (("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if size >= scale:
            value = size / scale
            return f"{value:.3g} {unit}" if value < 100 else f"{value:.0f} {unit}"
    return f"{size} B"
