"""The application's outputs, by sigma2's one rule and one commit (``sigma2.outputs``).

A command makes one ``OutputSet`` of all its output paths before it runs anything: each is
checked against the scenario and spec files it reads (``inputs``) and against the directories
the application reads every run from (``kss747.inputs.program_files``): no output may be, or
point to, a file in one of them. The outputs are then rendered (``write``) and put in place
together (``commit``). Refusals and write failures are ``OutputError``s.

``write_file`` writes one file at once, by the same rule without the inputs. (The flight cache
writes its entries by the cache rule of ``sigma2.files``, not this one: it follows no link.)
"""
from __future__ import annotations

import contextlib
from collections.abc import Iterable, Iterator, Mapping
from pathlib import Path

from kss747.errors import OutputError
from sigma2 import outputs
from sigma2.errors import SourceError


@contextlib.contextmanager
def _output_errors() -> Iterator[None]:
    """sigma2's refusals and write failures (``SourceError``) as ``OutputError``s."""
    try:
        yield
    except SourceError as exc:
        raise OutputError(str(exc)) from None


class CommandOutputs(outputs.OutputSet):
    """``sigma2.outputs.OutputSet`` raising ``OutputError``s (``protected``: e.g.
    ``kss747.inputs.program_files()``)."""

    def __init__(self, paths: Mapping[str, str | Path | None],
                 inputs: Iterable[str | Path] = (), protected: Iterable[tuple[str, str]] = ()):
        with _output_errors():
            super().__init__({k: None if p is None else str(p) for k, p in paths.items()},
                             [str(i) for i in inputs], protected)

    def write(self, path: str | Path, data: str | bytes) -> None:
        with _output_errors():
            super().write(str(path), data)

    def commit(self) -> None:
        with _output_errors():
            super().commit()


def check_writable(path: str | Path) -> None:
    """Refuse ``path`` (OutputError) if ``write_file`` could not write it."""
    with _output_errors():
        outputs.check_output(str(path))


def write_file(path: str | Path, data: str | bytes) -> None:
    """Write ``data`` to exactly ``path`` now (``sigma2.outputs.write_output``); OutputError if
    it cannot be, with the old file (if any) left as it was."""
    with _output_errors():
        outputs.write_output(str(path), data)

