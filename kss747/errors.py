"""Typed errors of the kss747 application. Library code raises these; only ``kss747.cli`` turns
them into messages and exit codes (as ``sigma2.cli`` does for ``sigma2.Sigma2Error``)."""
from __future__ import annotations

from typing import Any

from sigma2 import errors as sigma2_errors


class Kss747Error(Exception):
    """Base of every error the kss747 package raises on bad input or a failed run."""


class Kss747ArgumentError(Kss747Error, sigma2_errors.ArgumentError):
    """A kss747 call got an argument of the right type but a wrong value (also a ``ValueError``
    and a ``sigma2.errors.ArgumentError``: the rules are ``sigma2.checks``', see
    ``kss747.checks``)."""


class Kss747ArgumentTypeError(Kss747Error, sigma2_errors.ArgumentTypeError):
    """A kss747 call got an argument of the wrong type (also a ``TypeError`` and a
    ``sigma2.errors.ArgumentTypeError``)."""


class ParameterError(Kss747ArgumentError):
    """A scenario parameter that the scenario does not have, is given twice, or has a value it
    does not take (``kss747.scenario_params``; ``kss747 fly --param``: a usage error)."""


class ImageBuildError(Kss747Error):
    """The KSS image could not be assembled or linked: ``errors`` holds every located message
    (``file:line:column: message``) the assembler or linker reported."""

    def __init__(self, what: str, errors: list):
        self.errors = [str(e) for e in errors]
        super().__init__(f"{what}:\n" + "\n".join(self.errors))


class PlatformError(Kss747Error):
    """Base of the motion-base errors (``kss747.platform``)."""


class PoseShapeError(PlatformError, ValueError):
    """An input array has the wrong shape or holds non-finite values."""


class GeometryError(PlatformError):
    """A geometry (or limits) file cannot be read, or describes an impossible motion base."""


class ConvergenceError(PlatformError):
    """Forward kinematics did not converge; ``frames`` lists the failing frame indices and
    ``result`` is the ``ForwardResult`` (with ``converged`` flags) when there is one."""

    def __init__(self, message: str, frames: Any, result: Any = None):
        super().__init__(message)
        self.frames = frames
        self.result = result


class FlightFileError(Kss747Error):
    """A saved flight (``kss747 fly --out``) cannot be read: not a flight file, damaged, or an
    array missing or of the wrong shape (``kss747.view.flightfile``)."""


class OutputError(Kss747Error):
    """An output file is refused (bad path, unknown format) or cannot be written."""


class PlotError(OutputError):
    """A plot is refused (unknown image format, bad path) or cannot be written."""


class TimingReportError(Kss747Error):
    """The counters, profile or options given to the timing report do not fit together
    (``kss747.timing_report``)."""


class SpecError(Kss747Error):
    """A sweep spec that cannot be read or is wrong: one message naming the file and key."""


class SweepError(Kss747Error):
    """A sweep that cannot run: no Dask, no scheduler at the address (or something else
    there), no Dask worker, no Parquet writer."""


class TableError(Kss747Error):
    """A sweep table that is not one: a CSV text ``kss747.sweep.read_csv`` cannot read (the
    message names its line and column), or a ``Table`` whose cells do not fit its columns."""


class SweepInterrupted(KeyboardInterrupt):
    """Ctrl-C stopped a sweep: its worker processes are ended, and ``result`` is the
    ``kss747.sweep.Result`` of the runs that finished (the others have ``status``
    ``interrupted``). A ``KeyboardInterrupt``, so code that stops on Ctrl-C still does."""

    def __init__(self, result: Any):
        super().__init__(f"{result.finished} of {len(result.table.rows)} runs finished")
        self.result = result


class AircraftError(Kss747Error):
    """The flight model could not be loaded, trimmed or flown as asked."""


class MissingExtraError(Kss747Error, ImportError):
    """An optional dependency a call needs is not installed (``pandas`` for
    ``Flight.to_dataframe``): the message names the extra to install."""
