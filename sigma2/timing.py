"""The cycle model of docs/isa.md#timing (version 1) [A: timing].

Execution counts, per instruction, its memory cycles (fetch + operand reads/writes + 1 per
indirect reference, from ``isa.CLASSES``), and separately the MULs, DIVs and shift positions.
The model turns those counts into time, so that T and the extras are parameters of the report,
not of the run.
"""
from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from sigma2 import checks, isa
from sigma2.errors import ArgumentError
from sigma2.state import N_COUNTERS, Counter, Counts


@dataclass(frozen=True)
class TimingModel:
    """Times in microseconds: memory cycle T, MUL and DIV extras, shift time per position;
    each a finite number >= 0 (else ``ArgumentError`` / ``ArgumentTypeError``)."""

    cycle_us: float = isa.CYCLE_US
    mul_extra_us: float = isa.MUL_EXTRA_US
    div_extra_us: float = isa.DIV_EXTRA_US
    shift_us_per_count: float = isa.SHIFT_US_PER_COUNT

    def __post_init__(self) -> None:
        for name in ("cycle_us", "mul_extra_us", "div_extra_us", "shift_us_per_count"):
            object.__setattr__(self, name, checks.time(getattr(self, name), name))

    def costs(self) -> np.ndarray:
        """float64[N_COUNTERS]: the time of one unit of each counter (``state.Counter`` order;
        an instruction costs nothing beyond its cycles and extras). The model is linear."""
        cost = np.zeros(N_COUNTERS)
        cost[[Counter.CYCLES, Counter.MUL, Counter.DIV, Counter.SHIFT]] = (
            self.cycle_us, self.mul_extra_us, self.div_extra_us, self.shift_us_per_count)
        return cost

    def microseconds(self, counts):
        """Time of a counts vector (N_COUNTERS ints in ``state.Counter`` order) or a ``Counts``
        (a float), or of every vector of an int array [..., N_COUNTERS] (float64[...])."""
        if isinstance(counts, Counts):
            counts = [getattr(counts, f.name) for f in fields(Counts)]
        if isinstance(counts, np.ndarray) and counts.ndim > 1:
            return checks.count_array(counts, "counts").astype(np.float64) @ self.costs()
        return float(checks.counts(counts, "counts").astype(np.float64) @ self.costs())

    def describe(self) -> str:
        """One line naming the model, for every report that uses it."""
        return (f"Sigma 2 timing model v1 [A]: T = {self.cycle_us} us per memory cycle, "
                f"MUL +{self.mul_extra_us} us, DIV +{self.div_extra_us} us, "
                f"shift +{self.shift_us_per_count} us per position")


DEFAULT_TIMING = TimingModel()


def instruction_cycles(decoded: isa.Decoded) -> int:
    """Memory cycles of one decoded instruction: the class figure plus 1 if indirect."""
    cls = isa.CLASSES[decoded.op]
    indirect = cls.kind in isa.ADDRESSED_KINDS and decoded.i
    return cls.cycles + (isa.INDIRECT_CYCLES if indirect else 0)


def range_microseconds(profile, first: int, last: int,
                       model: TimingModel = DEFAULT_TIMING) -> float:
    """Time spent executing instructions at addresses ``first..last`` (inclusive), from a
    ``Machine.profile`` (int64[memory_words, N_COUNTERS])."""
    checks.instance(profile, np.ndarray, "profile")
    if profile.ndim != 2 or profile.shape[1] != N_COUNTERS:
        raise ArgumentError(f"profile must have shape (memory_words, {N_COUNTERS}), "
                            f"not {profile.shape}")
    first = checks.address(first, "first", len(profile))
    last = checks.address(last, "last", len(profile))
    if last < first:
        raise ArgumentError(f"last {last:04X} is before first {first:04X}")
    checks.instance(model, TimingModel, "model")
    return model.microseconds(profile[first:last + 1].sum(axis=0))
