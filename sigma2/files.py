"""Files read, for both packages (``kss747`` uses these too; nothing here knows it); every
output is written by ``sigma2.outputs``.

``read_input`` reads one regular file of at most a stated number of bytes (it reads at
most one byte more), and refuses anything else (``/dev/zero``, FIFOs, directories) at once;
``read_text`` also decodes it. These are the one place where a file that cannot be read becomes
an error: ``FILE: cannot read WHAT: reason``.

Caches (both packages' on-disk caches). ``cache_directory`` makes a cache directory private
(mode 0700) and refuses one that another user owns or others can write (``distrust``);
``read_cache_entry`` opens an entry only as such a user's regular file of bounded size (no link
followed, no FIFO or device opened) and on a hit records its use (its modification time, set
through the open file); ``write_cache_entry`` replaces an entry as a regular file inside the
directory, never writing through a link (cache entries are no outputs of a command: they do
not go through ``sigma2.outputs``, whose rule follows links). What lies in a cache directory,
its size limit and eviction: ``sigma2.cache_entries``.

Refusals are ``SourceError``s naming the file (line 0; a byte that is not text: its line and
column); a package turns them into its own error type with the same message.
"""
from __future__ import annotations

import contextlib
import os
import stat
import tempfile

from sigma2 import checks, text
from sigma2.errors import ArgumentError, SourceError, UntrustedCache

SOURCE_LIMIT = 4 << 20
"""bytes: largest assembler source or X-REF file read (MAINMN1.asm is 64 KB)."""
OBJECT_LIMIT = 32 << 20
"""bytes: largest object file read (all 65,536 words of memory take about 3 MB)."""
IMAGE_LIMIT = 16 << 20
"""bytes: largest memory image read (65,536 'LLLL WWWW' lines are 650 KB)."""


def _kind(mode: int) -> str:
    return ("a directory" if stat.S_ISDIR(mode) else "a character device" if stat.S_ISCHR(mode)
            else "a block device" if stat.S_ISBLK(mode) else "a FIFO" if stat.S_ISFIFO(mode)
            else "a socket" if stat.S_ISSOCK(mode) else "a special file")


def read_input(path: str, limit: int, what: str = "input") -> bytes:
    """The bytes of the regular file ``path`` (at most ``limit`` bytes). Anything else, a larger
    file, or one that cannot be opened or read (the ``OSError``'s reason: ``No such file or
    directory``) raises a ``SourceError`` naming the file and ``what`` it was read as; a
    ``path`` that is no path (``checks.path``) or a ``limit`` that is no int >= 0, an
    ``ArgumentTypeError`` / ``ArgumentError``."""
    path = checks.path(path, f"the {what} path")
    limit = checks.integer(limit, "limit", 0, checks.MAX_BUDGET)
    try:
        fd = os.open(path, _READ_FLAGS)
    except OSError as e:
        raise SourceError(path, 0, 0, f"cannot read {what}: {e.strerror or e}") from None
    return _read_open(fd, path, limit, f"cannot read {what}")


_READ_FLAGS = os.O_RDONLY | os.O_NONBLOCK | os.O_CLOEXEC | os.O_NOCTTY
"""How an input is opened: a FIFO without a writer opens at once (and is then refused), a
terminal does not become the controlling one."""


def _read_open(fd: int, path: str, limit: int, refusal: str,
               trusted: bool = False, touch: bool = False) -> bytes:
    """The bytes of the file open at ``fd`` (closed here): a regular file (with ``trusted``
    also one of this user's that no one else can write, ``distrust``) of at most ``limit``
    bytes, read in chunks and never more than one byte past the limit; else a ``SourceError``
    naming ``path``: ``REFUSAL: reason``. With ``touch``, once read its modification time is
    set to now through ``fd`` where it can be (a cache hit: ``sigma2.cache_entries``)."""
    try:
        st = os.fstat(fd)
        reason = (f"it is {_kind(st.st_mode)}, not a regular file"
                  if not stat.S_ISREG(st.st_mode) else distrust(st) if trusted else None)
        if reason is None and st.st_size > limit:
            reason = f"larger than the limit of {limit:,} bytes"
        if reason:
            raise SourceError(path, 0, 0, f"{refusal}: {reason}")
        chunks, size = [], 0
        while size <= limit:
            chunk = os.read(fd, min(limit + 1 - size, 1 << 20))
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
        if touch and size <= limit:
            with contextlib.suppress(OSError):      # (a read-only cache still serves hits)
                os.utime(fd)
    except OSError as e:
        raise SourceError(path, 0, 0, f"{refusal}: {e.strerror or e}") from None
    finally:
        os.close(fd)
    if size > limit:          # (it grew while read)
        raise SourceError(path, 0, 0, f"{refusal}: larger than the limit of {limit:,} bytes")
    return b"".join(chunks)


_TEXT = {"utf-8": "UTF-8", "utf-8-sig": "UTF-8", "ascii": "ASCII"}
"""The encodings ``read_text`` decodes, by the name its messages give them."""


def read_text(path: str, limit: int, what: str = "input", encoding: str = "utf-8") -> str:
    """``read_input`` decoded as ``encoding`` (a key of ``_TEXT``; ``utf-8-sig`` drops a byte
    order mark); the first byte that does not decode raises a ``SourceError`` at its line and
    column (characters from 1): ``cannot read WHAT: byte X'FF' is not UTF-8 text``."""
    if encoding not in _TEXT:
        raise ArgumentError(f"encoding must be one of {', '.join(_TEXT)}, not {encoding!r:.40}")
    data = read_input(path, limit, what)
    try:
        return data.decode(encoding)
    except UnicodeDecodeError as e:
        before = data[:e.start].decode(encoding)
        line, column = text.line_column(before, len(before))
        raise SourceError(path, line, column, f"cannot read {what}: byte X'{data[e.start]:02X}' "
                                              f"is not {_TEXT[encoding]} text") from None


# ------------------------------------------------------------------ caches
# Both caches (sigma2.translate's object code, kss747.aircraft.cache's flown histories) keep
# their files through these: a cached object file is machine code that the process runs, so a
# cache is used only from a directory that no one but this user can write, and only regular
# files of bounded size are read from it.

CACHE_DIRECTORY_MODE = 0o700
"""A cache directory's permissions when it is made: this user's alone."""
CACHE_FILE_MODE = 0o600
"""A cache entry's permissions."""


def distrust(st: os.stat_result) -> str | None:
    """Why a file or directory (its ``os.stat``) cannot be trusted, or None: another user owns
    it, or its group or others can write it."""
    if st.st_uid != os.geteuid():
        return f"it is owned by user {st.st_uid}, not by this user ({os.geteuid()})"
    if st.st_mode & (stat.S_IWGRP | stat.S_IWOTH):
        return f"others can write it (mode {stat.S_IMODE(st.st_mode):04o})"
    return None


def private_directory(path: str) -> str:
    """The real path of the cache directory ``path``, made first where it is missing (each
    missing level with ``CACHE_DIRECTORY_MODE``). An ``UntrustedCache`` if it is not a
    directory of this user's that no one else can write (``distrust``): the cache must not be
    used; a ``SourceError`` naming ``path`` if it cannot be made or examined."""
    path = os.path.abspath(path)
    missing, level = [], path
    while not os.path.lexists(level):
        missing.append(level)
        level = os.path.dirname(level)
    try:
        for level in reversed(missing):
            with contextlib.suppress(FileExistsError):        # (made by another process)
                os.mkdir(level, CACHE_DIRECTORY_MODE)
                os.chmod(level, CACHE_DIRECTORY_MODE)          # (whatever the umask)
        real = os.path.realpath(path)
        st = os.stat(real)
    except OSError as e:
        raise SourceError(path, 0, 0, f"cannot create the cache directory: "
                                      f"{e.strerror or e}") from None
    if not stat.S_ISDIR(st.st_mode):
        raise SourceError(path, 0, 0, f"cannot create the cache directory: it is "
                                      f"{_kind(st.st_mode)}")
    reason = distrust(st)
    if reason:
        raise UntrustedCache(path, 0, 0, f"cache directory not used: {reason}; a cache must "
                                         "be private to its user (chmod 700, or another one)")
    return real


def read_cache_entry(directory: str, name: str, limit: int, touch: bool = False) -> bytes | None:
    """The bytes of the entry ``name`` of the cache ``directory`` (``cache_directory``), or
    None if there is none. It is opened only as a regular file of this user's that no one else
    can write, of at most ``limit`` bytes; anything else raises a ``SourceError`` naming it
    (``FILE: cache entry refused: reason``) without opening it: a symbolic link (never
    followed), a FIFO (would block), a device, a directory, a larger file. With ``touch`` (a
    hit) the entry's use is recorded: its modification time set to now through the open file,
    the entry itself not rewritten (``sigma2.cache_entries``: the last use)."""
    path = os.path.join(directory, name)
    refusal = "cache entry refused"
    try:
        mode = os.lstat(path).st_mode
        if stat.S_ISLNK(mode) or not stat.S_ISREG(mode):
            kind = "a symbolic link" if stat.S_ISLNK(mode) else _kind(mode)
            raise SourceError(path, 0, 0, f"{refusal}: it is {kind}, not a regular file")
        fd = os.open(path, _READ_FLAGS | os.O_NOFOLLOW)
    except FileNotFoundError:
        return None
    except OSError as e:
        raise SourceError(path, 0, 0, f"{refusal}: {e.strerror or e}") from None
    return _read_open(fd, path, limit, refusal, trusted=True, touch=touch)


def write_cache_entry(directory: str, name: str, data: bytes) -> None:
    """Put ``data`` in the cache ``directory`` (``cache_directory``) as the regular file
    ``name`` (``CACHE_FILE_MODE``), whole or not at all: a temporary file in the directory
    (``mkstemp``: made new, never through a link), fsync'ed and renamed over ``name``, which
    replaces whatever is there, a symbolic link included, itself; nothing outside the
    directory is written. A ``SourceError`` naming the entry if it cannot be (no temporary
    file is left)."""
    path = os.path.join(directory, name)
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{name}.", suffix=".tmp", dir=directory)
    except OSError as e:
        raise SourceError(path, 0, 0, f"cannot write the cache entry: {e.strerror or e}") from None
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, CACHE_FILE_MODE)
        os.replace(tmp, path)
    except BaseException as exc:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        if isinstance(exc, OSError):
            raise SourceError(path, 0, 0, "cannot write the cache entry: "
                                          f"{exc.strerror or exc}") from None
        raise
