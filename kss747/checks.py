"""Argument checks at the public edges of ``kss747``: the rules of ``sigma2.checks`` (an int
is never a bool or a float, a path is a str or ``os.PathLike`` without NUL, ...), each raising
the kss747 twin of its error - ``Kss747ArgumentTypeError`` for a wrong type,
``Kss747ArgumentError`` for a wrong value - so that a bad argument is a ``Kss747Error`` (and
still a ``TypeError`` / ``ValueError`` and a ``sigma2.errors.ArgumentError`` family member)."""
from __future__ import annotations

import functools

import numpy as np

from kss747.errors import Kss747ArgumentError, Kss747ArgumentTypeError
from sigma2 import checks as rules
from sigma2.errors import ArgumentError, ArgumentTypeError

__all__ = ["callable_", "finite_frames", "flag", "flags", "instance", "integer", "integers",
           "mapping", "optional", "path", "real", "reals", "sequence", "text", "word_array"]


def _kss747(check):
    """``check`` (a ``sigma2.checks`` rule) raising the kss747 twins of its errors."""
    @functools.wraps(check)
    def checked(*args, **kwargs):
        try:
            return check(*args, **kwargs)
        except ArgumentTypeError as exc:
            raise Kss747ArgumentTypeError(str(exc)) from None
        except ArgumentError as exc:
            raise Kss747ArgumentError(str(exc)) from None
    return checked


(callable_, flag, flags, instance, integer, integers, mapping, path, real, reals, sequence, text,
 word_array) = map(_kss747, (rules.callable_, rules.flag, rules.flags, rules.instance,
                             rules.integer, rules.integers, rules.mapping, rules.path,
                             rules.real, rules.reals, rules.sequence, rules.text,
                             rules.word_array))


def optional(value, check, *args):
    """None, or ``value`` checked by ``check(value, *args)``."""
    return None if value is None else check(value, *args)


def finite_frames(values, what: str, columns: int = 6):
    """``values`` as finite float64 [frames, ``columns``] (poses, leg lengths), at least one
    frame."""
    array = reals(values, what, 2)
    if array.shape[1:] != (columns,) or not len(array):
        raise Kss747ArgumentError(f"{what} must be numbers [frames, {columns}], not shape "
                                  f"{array.shape}")
    if not np.isfinite(array).all():
        raise Kss747ArgumentError(f"{what} must be finite (frame "
                                  f"{int(np.flatnonzero(~np.isfinite(array).all(axis=1))[0])})")
    return array
