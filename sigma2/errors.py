"""Typed, located errors. Library code raises these; only the CLIs turn them into messages."""
from __future__ import annotations

import contextlib
import sys
import warnings


class Sigma2Error(Exception):
    """Base of every error the sigma2 package raises on bad input or a machine fault."""


class SourceError(Sigma2Error):
    """An error located in a source or data file: ``file:line:column: message`` (line 0: the
    file as a whole, printed ``file: message``)."""

    def __init__(self, file: str, line: int, column: int, message: str):
        self.file, self.line, self.column, self.message = str(file), line, column, message
        where = f"{self.file}:{line}:{column}" if line else self.file
        super().__init__(f"{where}: {message}")


class UnreadableSource(SourceError):
    """A source file that could not be read at all (missing, not a regular file, too large, not
    text): the including ``*#XREF`` line reports it at that line."""

    def __init__(self, cause: SourceError):
        super().__init__(cause.file, cause.line, cause.column, cause.message)


class UntrustedCache(SourceError):
    """A cache directory that this user cannot trust (another user's, or one others can
    write): ``sigma2.files.private_directory`` refuses it, and the cache is not used."""


class SettingError(Sigma2Error):
    """An environment setting whose value is not what it must be (a cache's size limit:
    ``sigma2.cache_entries.limit``): ``NAME='value': what it must be``."""


class CacheWarning(UserWarning):
    """A cache directory or entry was refused (``sigma2.files``, the caches section): the run
    goes on without it, or rebuilds the entry. The CLIs print it as one line on stderr."""


class SourceErrors(Sigma2Error):
    """Several located errors found in one pass (an assembler reports all of them)."""

    def __init__(self, errors: list[SourceError]):
        self.errors = list(errors)
        super().__init__("\n".join(str(e) for e in self.errors))


class UsageError(Sigma2Error):
    """A command line that asks for the impossible (two outputs on standard output): the CLIs
    report it as a usage error, exit status 2."""


class ArgumentError(Sigma2Error, ValueError):
    """A library call got an argument of the right type but a wrong value or shape."""


class ArgumentTypeError(Sigma2Error, TypeError):
    """A library call got an argument of the wrong type."""


class MachineFault(Sigma2Error):
    """The machine met an instruction it cannot execute; its state is as before that instruction.

    ``p`` is the address of the instruction (P_instr), ``word`` the instruction word and ``text``
    its disassembly (docs/isa.md#fault-report); ``word`` is None when P itself is outside memory.
    ``frame`` is the index of the frame it happened in (``frames.run_frames``), or None.
    """

    def __init__(self, p: int, word: int | None, text: str, reason: str,
                 frame: int | None = None):
        self.p, self.word, self.text, self.reason, self.frame = p, word, text, reason, frame
        what = "" if word is None else f"{word:04X} {text}: "
        where = "" if frame is None else f"frame {frame}: "
        super().__init__(f"{where}machine fault at {p:04X}: {what}{reason}")

    def in_frame(self, frame: int) -> MachineFault:
        """The same fault, said to have happened in frame ``frame``."""
        return MachineFault(self.p, self.word, self.text, self.reason, frame)


def one_line_warnings() -> None:
    """From now on print each ``CacheWarning`` as one line on stderr, ``warning: message``
    (the CLIs call this first; other warnings as Python prints them)."""
    shown = warnings.showwarning
    if getattr(shown, "one_line", False):
        return

    def show(message, category, filename, lineno, file=None, line=None):
        if not issubclass(category, CacheWarning):
            return shown(message, category, filename, lineno, file, line)
        with contextlib.suppress(OSError, ValueError):   # (a closed stderr: nothing to say)
            print(f"warning: {message}", file=file or sys.stderr, flush=True)
    show.one_line = True
    warnings.showwarning = show
