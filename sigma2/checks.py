"""Argument checks at the public edges of ``sigma2`` (``Machine``, ``sigma2.asm``, timing).

One rule per kind of value, each raising ``ArgumentTypeError`` (a wrong type; also a
``TypeError``) or ``ArgumentError`` (a right type, a wrong value; also a ``ValueError``) with a
message naming the argument and what it may be:

- an int is a Python ``int`` or a numpy integer, never a ``bool`` or a float (``2.0`` too);
- a word is an int 0..65535 (0..FFFF): a negative int is refused, not taken as two's
  complement (write ``value & 0xFFFF``; ``isa.signed`` reads a word back as signed);
- an address is an int 0..size-1; a count an int low..high;
- a register is named as the assembler names it: Z P L T X B E A, X1, X2 or a digit 0-7, in
  either case;
- an indicator is 0, 1, ``True`` or ``False``;
- a sequence of words is a list, tuple, range or 1-D integer numpy array of words;
- a counts vector is N_COUNTERS ints 0..MAX_BUDGET in ``state.Counter`` order (an array of
  them: an integer array [..., N_COUNTERS], no count below 0);
- a path is a ``str`` or ``os.PathLike`` naming a file (no NUL character);
- a real is an int or float (Python or numpy), not a bool; a time is a finite real >= 0.
"""
from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence

import numpy as np

from sigma2 import isa
from sigma2.errors import ArgumentError, ArgumentTypeError
from sigma2.intrule import integer, is_int
from sigma2.intrule import show as _show
from sigma2.state import MAX_BUDGET, N_COUNTERS, Counter

WORD_MAX = isa.WORD_MASK
WORDS_RANGE = "an int 0..65535 (0..FFFF)"


def word(value, what: str) -> int:
    """``value`` as a 16-bit word: an int 0..65535."""
    if not is_int(value):
        raise ArgumentTypeError(f"{what} must be {WORDS_RANGE}, not {_show(value)}")
    if not 0 <= value <= WORD_MAX:
        raise ArgumentError(f"{what} must be {WORDS_RANGE}, not {value}")
    return int(value)


def address(value, what: str, size: int = WORD_MAX + 1) -> int:
    """``value`` as an address 0..size-1."""
    if not is_int(value):
        raise ArgumentTypeError(f"{what} must be an int address, not {_show(value)}")
    if not 0 <= value < size:
        raise ArgumentError(f"{what} {value} is not an address 0..{size - 1:04X}")
    return int(value)


def register(value, what: str = "register") -> int:
    """The number of the register named ``value`` (see the module docstring)."""
    name = text(value, what)
    try:
        return isa.register_number(name.upper())
    except ValueError:
        raise ArgumentError(f"no {what} {name!r} (registers: Z P L T X B E A, X1, X2, 0-7)"
                            ) from None


def indicator(value, what: str) -> int:
    """``value`` as an indicator bit: 0, 1, True or False."""
    if value.__class__ is int and 0 <= value <= 1:     # first: the interpreter sets these
        return value
    if not isinstance(value, (int, np.integer, np.bool_)):
        raise ArgumentTypeError(f"{what} must be 0 or 1, not {_show(value)}")
    if value not in (0, 1):
        raise ArgumentError(f"{what} must be 0 or 1, not {value}")
    return int(value)


def flag(value, what: str) -> bool:
    """``value`` as a yes/no switch: a ``bool``."""
    if not isinstance(value, (bool, np.bool_)):
        raise ArgumentTypeError(f"{what} must be True or False, not {_show(value)}")
    return bool(value)


def text(value, what: str) -> str:
    """``value`` as a ``str``."""
    if not isinstance(value, str):
        raise ArgumentTypeError(f"{what} must be a str, not {_show(value)}")
    return value


def path(value, what: str) -> str:
    """``value`` (a ``str`` or ``os.PathLike``) as a path string."""
    if isinstance(value, os.PathLike):
        value = os.fspath(value)
    if not isinstance(value, str):
        raise ArgumentTypeError(f"{what} must be a path (str or os.PathLike), not {_show(value)}")
    if not value:
        raise ArgumentError(f"{what} must name a file, not ''")
    if "\0" in value:
        raise ArgumentError(f"{what} {value!r} holds a NUL character")
    return value


def callable_(value, what: str):
    """``value`` if it can be called."""
    if not callable(value):
        raise ArgumentTypeError(f"{what} must be callable, not {_show(value)}")
    return value


def instance(value, kind: type, what: str):
    """``value`` if it is a ``kind``."""
    if not isinstance(value, kind):
        raise ArgumentTypeError(f"{what} must be a {kind.__name__}, not {_show(value)}")
    return value


def sequence(value, what: str, of: str) -> Sequence:
    """``value`` as a sequence (list, tuple, range, ...) - not a str or bytes, whose items
    would be characters or bytes."""
    if isinstance(value, (str, bytes, bytearray)) or not isinstance(value, Sequence):
        raise ArgumentTypeError(f"{what} must be a list of {of}, not {_show(value)}")
    try:
        len(value)
    except OverflowError:                    # range(10**20)
        raise ArgumentError(f"{what} holds more {of} than any memory") from None
    return value


def mapping(value, what: str, of: str) -> Mapping:
    """``value`` if it is a mapping (a dict, ...); ``of`` says what it maps."""
    if not isinstance(value, Mapping):
        raise ArgumentTypeError(f"{what} must be a dict {of}, not {_show(value)}")
    return value


def integers(values, what: str, ndim: int | None) -> np.ndarray:
    """``values`` (an array or nested lists of ints, ``ndim`` dimensions; None: any) as an
    integer array (not yet range-checked)."""
    shape = "an array" if ndim is None else f"a {ndim}-D array"
    try:
        array = np.asarray(values)
    except (ValueError, TypeError, OverflowError):         # ragged nesting, odd objects
        raise ArgumentTypeError(f"{what} must be {shape} of ints, not {_show(values)}") from None
    if array.size == 0:
        array = array.astype(np.int64)
    if array.dtype == bool or not np.issubdtype(array.dtype, np.integer):
        raise ArgumentTypeError(f"{what} must hold integers, not {array.dtype}")
    if ndim is not None and array.ndim != ndim:
        raise ArgumentError(f"{what} must have {ndim} dimension{'s' * (ndim > 1)}, "
                            f"not shape {array.shape}")
    return array


def word_array(values, what: str) -> np.ndarray:
    """``values`` (an int, or an array or nested lists of ints, any shape and length) as uint16
    words, each 0..65535."""
    array = integers(values, what, None)
    if array.dtype == np.uint16:            # words already (the machine's own): nothing to check
        return array.copy()
    bad = np.flatnonzero((array < 0) | (array > WORD_MAX))
    if len(bad):
        raise ArgumentError(f"{what} must hold words, {WORDS_RANGE}, not "
                            f"{array.reshape(-1)[bad[0]]}")
    return array.astype(np.uint16)


def flags(values, what: str) -> np.ndarray:
    """``values`` (a 1-D array or list of bools, or of the ints 0 and 1) as bool[n]."""
    try:
        array = np.asarray(values)
    except (ValueError, TypeError, OverflowError):          # ragged nesting, odd objects
        array = np.array(None)
    if array.size == 0:
        array = array.astype(bool)
    if array.dtype.kind not in "biu":
        raise ArgumentTypeError(f"{what} must be bools (or 0 and 1), not {_show(values)}")
    if array.ndim != 1:
        raise ArgumentError(f"{what} must be 1-dimensional, not shape {array.shape}")
    if array.dtype.kind != "b" and np.any((array != 0) & (array != 1)):
        raise ArgumentError(f"{what} must hold 0 or 1 only")
    return array.astype(bool)


def reals(values, what: str, ndim: int | None = None) -> np.ndarray:
    """``values`` (numbers: an array or nested lists, ``ndim`` dimensions; None: any) as
    float64 (NaN and inf kept: the caller says what they mean)."""
    try:
        array = np.asarray(values)
        if array.dtype.kind not in "iuf":
            raise TypeError(array.dtype)
    except (ValueError, TypeError, OverflowError):
        raise ArgumentTypeError(f"{what} must be numbers, not {_show(values)}") from None
    if ndim is not None and array.ndim != ndim:
        raise ArgumentError(f"{what} must have {ndim} dimension{'s' * (ndim > 1)}, "
                            f"not shape {array.shape}")
    return array.astype(np.float64)


def _vector(values, what: str, of: str):
    """``values`` if it is a 1-D integer numpy array or a sequence (its items unchecked)."""
    if not isinstance(values, np.ndarray):
        return sequence(values, what, of)
    if values.ndim != 1:
        raise ArgumentError(f"{what} must be 1-dimensional, not shape {values.shape}")
    if values.dtype == bool or not np.issubdtype(values.dtype, np.integer):
        raise ArgumentTypeError(f"{what} must hold ints, not {values.dtype} values")
    return values


def words(values, what: str, length: int | None = None) -> np.ndarray:
    """``values`` (a sequence or 1-D integer numpy array of at most 65536 words) as uint16[n];
    ``length``, if given, is the number of words required."""
    values = _vector(values, what, "words")
    if length is not None and len(values) != length:
        raise ArgumentError(f"{what} must hold {length} words, not {len(values)}")
    if len(values) > WORD_MAX + 1:
        raise ArgumentError(f"{what} holds {len(values)} words, more than a memory of "
                            f"{WORD_MAX + 1} words")
    if isinstance(values, np.ndarray):
        bad = np.flatnonzero((values < 0) | (values > WORD_MAX))
        if len(bad):
            raise ArgumentError(f"{what}[{bad[0]}] must be {WORDS_RANGE}, "
                                f"not {values[bad[0]]}")
        return values.astype(np.uint16)
    return np.array([word(v, f"{what}[{i}]") for i, v in enumerate(values)], dtype=np.uint16)


def counts(values, what: str) -> np.ndarray:
    """``values`` (a sequence or 1-D integer array) as a counts vector int64[N_COUNTERS]."""
    values = _vector(values, what, "counters")
    if len(values) != N_COUNTERS:
        raise ArgumentError(f"{what} must hold {N_COUNTERS} counters, not {len(values)}")
    return np.array([integer(v, f"{what} {c.name}", 0, MAX_BUDGET)
                     for c, v in zip(Counter, values)], dtype=np.int64)


def count_array(values: np.ndarray, what: str) -> np.ndarray:
    """An integer array [..., N_COUNTERS] of counts vectors (every count >= 0), unchanged."""
    if values.dtype == bool or not np.issubdtype(values.dtype, np.integer):
        raise ArgumentTypeError(f"{what} must hold ints, not {values.dtype} values")
    if values.shape[-1] != N_COUNTERS:
        raise ArgumentError(f"{what} must hold {N_COUNTERS} counters per vector, not shape "
                            f"{values.shape}")
    if values.size and values.min() < 0:
        raise ArgumentError(f"{what} holds a negative count ({values.min()})")
    return values


def real(value, what: str, kind: str = "a number") -> float:
    """``value`` (an int or float, Python or numpy, not a bool) as a float; an int too large
    for a float is ``inf``. ``kind`` names what it may be in the message."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer,
                                                                      np.floating)):
        raise ArgumentTypeError(f"{what} must be {kind}, not {_show(value)}")
    try:
        return float(value)
    except OverflowError:
        return math.inf if value > 0 else -math.inf


def time(value, what: str) -> float:
    """``value`` as a time: a finite real number >= 0."""
    number = real(value, what, "a number of microseconds")
    if not math.isfinite(number) or number < 0:
        raise ArgumentError(f"{what} must be finite and >= 0, not {value}")
    return number
