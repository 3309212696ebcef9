"""The outputs of a command: one rule that checks them, one set that puts them in place together.
Both packages write every output file through here (``kss747.outputs`` adds its own files).

**The rule** (``OutputSet(outputs, inputs, protected)``, before anything runs). Each output
path is resolved: symbolic links followed (a link's target is what gets written; the link stays
a link), ``.`` and ``..`` removed. It is refused (``SourceError`` naming the path) if

- it cannot be written: its directory is missing or not writable, or it is a directory;
- it is one of ``inputs``, the files the run reads: the same resolved path, or the same file by
  device and inode (a hard link of it), also an input not there yet;
- it is, or lies inside, one of the ``protected`` directories ((description, directory) pairs:
  the program's own sources and caches), also as a hard link of a file in one;
- it is the file of another output.

``-`` is standard output, and so is any path that resolves to this process's standard output
(``/dev/stdout``, ``/dev/fd/1``, or the very file or FIFO standard output goes to): it then holds
that output alone (``to_stdout``: the command's own text goes to standard error), and two
outputs there are a ``UsageError``.

**The commit.** ``write(path, data)`` renders one declared output (text is UTF-8):

- standard output: written at once;
- a character device, FIFO or other special file (``/dev/null``, a terminal, ``/dev/full``, a
  link into /proc): kept, and written through (never replaced) by ``commit()``;
- a regular file or a new name: written to a temporary file next to its resolved target and
  fsync'ed; nothing is replaced yet.

``commit()`` then flushes standard output and writes the special files (what cannot be taken
back comes first: if that fails, no file has been replaced), and renames every temporary file
over its target with SIGINT held (``interrupts.uninterrupted``: Ctrl-C then acts after the
last rename). If a rename fails, the files already renamed are put back (each old file is kept
as a hard link until the end). Leaving the ``with`` block without ``commit()`` (any error,
Ctrl-C) removes every temporary file: every old file is as it was. A new file gets the umask's
permissions, a replaced one keeps its own.
"""
from __future__ import annotations

import contextlib
import os
import stat
import sys
import tempfile
from collections.abc import Iterable, Mapping

from sigma2 import interrupts, text
from sigma2.errors import ArgumentError, SourceError, UsageError

STDOUT = "-"
"""The name of standard output as an output path."""
_MAX_LINKS = 40  # as Linux's own limit on symbolic links followed in one path


def resolve(path: str) -> tuple[str, bool]:
    """The file a write to ``path`` reaches, following symbolic links, and whether it is written
    through (a special file, or a link into /proc such as /dev/stdout) rather than replaced."""
    p = os.path.abspath(path)
    for _ in range(_MAX_LINKS):
        p = os.path.join(os.path.realpath(os.path.dirname(p)), os.path.basename(p))
        if p.startswith("/proc/"):
            return p, True
        try:
            mode = os.lstat(p).st_mode
        except FileNotFoundError:
            return p, False
        except OSError as e:
            raise SourceError(path, 0, 0, f"cannot write: {e.strerror or e}") from None
        if stat.S_ISLNK(mode):
            p = os.path.join(os.path.dirname(p), os.readlink(p))
            continue
        if stat.S_ISDIR(mode):
            raise SourceError(path, 0, 0, "cannot write: it is a directory")
        return p, not stat.S_ISREG(mode)
    raise SourceError(path, 0, 0, "cannot write: too many levels of symbolic links")


def _identity(target: str) -> tuple[int, int] | None:
    """(st_dev, st_ino) of an existing file (two hard links are one file), else None."""
    try:
        st = os.stat(target)
    except (OSError, ValueError):
        return None
    return st.st_dev, st.st_ino


def _is_stdout(target: str) -> bool:
    """Whether a resolved output is this process's standard output: its /proc descriptor 1, or
    the very regular file or FIFO that descriptor 1 is (``fly --csv x.csv > x.csv``)."""
    if target in ("/proc/self/fd/1", f"/proc/{os.getpid()}/fd/1"):
        return True
    try:
        out, st = os.fstat(1), os.stat(target)
    except (OSError, ValueError):
        return False
    return ((stat.S_ISREG(out.st_mode) or stat.S_ISFIFO(out.st_mode))
            and (out.st_dev, out.st_ino) == (st.st_dev, st.st_ino))


def _inside(target: str, directory: str) -> bool:
    root = os.path.realpath(directory)
    return target == root or target.startswith(root.rstrip(os.sep) + os.sep)


def _linked_into(identity: tuple[int, int], directory: str) -> bool:
    """Whether the file ``identity`` is also a file somewhere under ``directory``."""
    for root, _, names in os.walk(directory):
        if any(_identity(os.path.join(root, name)) == identity for name in names):
            return True
    return False


def _check_writable(path: str, target: str, through: bool) -> None:
    if through:
        if not os.access(target, os.W_OK):
            raise SourceError(path, 0, 0, "cannot write: permission denied")
        return
    directory = os.path.dirname(target)
    if not os.path.isdir(directory):
        raise SourceError(path, 0, 0, f"cannot write: directory {directory} does not exist")
    if not os.access(directory, os.W_OK):
        raise SourceError(path, 0, 0, f"cannot write: directory {directory} is not writable")


def _new_file_mode(target: str) -> int:
    """The permissions of the file written: those it has, or what the umask gives a new file."""
    if os.path.exists(target):
        return os.stat(target).st_mode & 0o7777
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


def _own_descriptor(target: str) -> int | None:
    """N when ``target`` is this process's /proc/<pid>/fd/N, else None."""
    head, name = os.path.split(target)
    return (int(name) if head in ("/proc/self/fd", f"/proc/{os.getpid()}/fd")
            and name.isdecimal() else None)


def _write_through(target: str, data: bytes) -> None:
    """Write to a special file as it is; an open descriptor of ours (/dev/stderr) is written
    itself, so that the output lands where the program's own printing goes."""
    own = _own_descriptor(target)
    fd = own if own is not None else os.open(target, os.O_WRONLY | os.O_CLOEXEC | os.O_NOCTTY)
    try:
        view = memoryview(data)
        while view:
            view = view[os.write(fd, view):]
    finally:
        if own is None:
            os.close(fd)


def _fsync_directory(directory: str) -> None:
    with contextlib.suppress(OSError):  # the renames themselves on disk, where the system allows
        fd = os.open(directory, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


def _unlink(path: str) -> None:
    with contextlib.suppress(OSError):
        os.unlink(path)


class OutputSet:
    """The outputs of one command (see the module docstring). ``outputs``: option name (for
    messages) -> path, ``None`` for an output not asked for; ``inputs``: paths the run reads;
    ``protected``: (description, directory) pairs the run reads from."""

    def __init__(self, outputs: Mapping[str, str | None], inputs: Iterable[str] = (),
                 protected: Iterable[tuple[str, str]] = ()):
        self.paths = {name: str(p) for name, p in outputs.items() if p is not None}
        self.protected = [(what, str(d)) for what, d in protected]
        self._targets: dict[str, tuple[str, bool]] = {}   # path -> (resolved, written through)
        self._staged: dict[str, str] = {}                  # path -> its temporary file
        self._through: list[tuple[str, bytes]] = []        # (path, data) for special files
        self._committed = False
        stdout = [name for name, p in self.paths.items()
                  if p == STDOUT or _is_stdout(resolve(p)[0])]
        if len(stdout) > 1:
            raise UsageError(f"{' and '.join(stdout)} cannot both be - (standard output)")
        self.to_stdout = bool(stdout)
        self._stdout = {self.paths[name] for name in stdout}
        seen: dict[tuple[int, int] | str, str] = {}
        for path in self.paths.values():
            if path in self._stdout:
                continue
            target, through = resolve(path)
            _check_writable(path, target, through)
            key = _identity(target) or target
            if not through and key in seen:
                raise SourceError(path, 0, 0, f"cannot write: {seen[key]} names the same file "
                                              "for another output")
            seen[key] = path
            self._targets[path] = (target, through)
        self.refuse_inputs(inputs)

    # --- the rule --------------------------------------------------------------------------

    def refuse_inputs(self, inputs: Iterable[str]) -> None:
        """Refuse (``SourceError``) an output that is one of ``inputs`` or lies in a protected
        directory; called again when a run learns of more files it reads (``*#XREF`` lines)."""
        inputs = [str(i) for i in inputs if "\0" not in str(i)]
        identities = {_identity(i) for i in inputs} - {None}
        resolved = {os.path.realpath(i) for i in inputs}
        for path, (target, through) in self._targets.items():
            if through:
                continue
            identity = _identity(target)
            if target in resolved or (identity is not None and identity in identities):
                raise SourceError(path, 0, 0, "cannot write: it is one of the input files")
            for what, directory in self.protected:
                if _inside(target, directory):
                    raise SourceError(path, 0, 0, f"cannot write: it is in {what} "
                                                  f"({directory})")
                if (identity is not None and os.stat(target).st_nlink > 1
                        and _linked_into(identity, directory)):
                    raise SourceError(path, 0, 0, f"cannot write: it is a hard link of a file "
                                                  f"in {what} ({directory})")

    # --- rendering and committing ----------------------------------------------------------

    def write(self, path: str, data: str | bytes) -> None:
        """Render the output ``path`` (declared when the set was made) as the module docstring
        says; ``SourceError`` naming it if it cannot be."""
        path = str(path)
        if path not in self.paths.values():
            raise ArgumentError(f"{text.printable(path)} is not an output of this command")
        if self._committed:
            raise ArgumentError("the outputs are already committed")
        raw = (data.encode("utf-8", "backslashreplace") if isinstance(data, str)
               else bytes(data))
        if path in self._stdout:
            self._print(raw)
        elif self._targets[path][1]:
            self._through.append((path, raw))
        else:
            self._guard(path, self._stage, path, raw)

    @staticmethod
    def _print(raw: bytes) -> None:
        sys.stdout.flush()
        sys.stdout.buffer.write(raw)
        sys.stdout.flush()

    def _stage(self, path: str, raw: bytes) -> None:
        target = self._targets[path][0]
        with interrupts.uninterrupted():                     # no temporary file made and not known
            fd, tmp = tempfile.mkstemp(prefix=f".{os.path.basename(target)}.", suffix=".tmp",
                                       dir=os.path.dirname(target))
            old, self._staged[path] = self._staged.get(path), tmp
        if old:
            _unlink(old)
        with os.fdopen(fd, "wb") as f:
            f.write(raw)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, _new_file_mode(target))

    def _guard(self, path: str, action, *args) -> None:
        """Run ``action``; an ``OSError`` becomes the ``SourceError`` naming ``path``."""
        try:
            action(*args)
        except OSError as e:
            raise SourceError(path, 0, 0, f"cannot write: {e.strerror or e}") from None

    def commit(self) -> None:
        """Put every output written in place (see the module docstring); one not written is
        left as it was."""
        sys.stdout.flush()                      # an OSError here: "standard output: ..."
        for path, raw in self._through:
            self._guard(path, _write_through, self._targets[path][0], raw)
        with interrupts.uninterrupted():
            done: list[tuple[str, str | None, bool]] = []  # (target, old file's link, existed)
            try:
                for path, tmp in self._staged.items():
                    done.append(self._rename(path, tmp))
            except BaseException:
                for target, backup, existed in reversed(done):
                    if backup is not None:
                        with contextlib.suppress(OSError):
                            os.replace(backup, target)
                    elif not existed:
                        _unlink(target)
                raise
            finally:
                for _, backup, _ in done:
                    if backup is not None:
                        _unlink(backup)
            self._staged.clear()
            self._committed = True
        for directory in {os.path.dirname(t) for t, _, _ in done}:
            _fsync_directory(directory)

    def _rename(self, path: str, tmp: str) -> tuple[str, str | None, bool]:
        """Rename ``tmp`` over the target of ``path``, keeping the old file as a hard link
        beside it (None where links cannot be made); (target, that link, whether it existed)."""
        target = self._targets[path][0]
        existed, backup = os.path.lexists(target), None
        if existed:
            try:
                os.link(target, tmp + ".old")
                backup = tmp + ".old"
            except OSError:
                pass
        try:
            self._guard(path, os.replace, tmp, target)
        except BaseException:
            if backup is not None:
                _unlink(backup)
            raise
        return target, backup, existed

    def __enter__(self) -> OutputSet:
        return self

    def __exit__(self, *exc) -> None:
        with interrupts.uninterrupted():
            for tmp in self._staged.values():
                _unlink(tmp)
            self._staged.clear()


def check_output(path: str, inputs: Iterable[str] = ()) -> None:
    """Refuse (``SourceError``) ``path`` as an ``OutputSet`` of one would, writing nothing."""
    OutputSet({"output": path}, inputs)


def write_output(path: str, data: str | bytes, inputs: Iterable[str] = ()) -> None:
    """Write one output now: ``data`` to ``path`` as an ``OutputSet`` of one would (checked,
    then whole or not at all); ``SourceError`` naming ``path`` if it cannot be."""
    with OutputSet({"output": path}, inputs) as out:
        out.write(path, data)
        out.commit()
