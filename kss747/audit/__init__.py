"""The fixed-point audit of a flight: headroom, overflow and quantisation of every variable and
listing line (``kss747 audit``; docs/fixed-point-audit.md).

``audit(scenario, seconds)`` flies the scenario with the per-address profile
(``harness.fly(profile=True)``: the compiled engines, interpreter and translated code, count
``Machine.events`` as the reference interpreter does) and returns an ``Audit``:

- ``headroom``: every variable's largest share of full scale (``headroom.py``);
- ``overflow``: every address that set OV, at its listing line, classified (``overflow.py``);
- ``quantisation``: emulator minus as-programmed per variable, classified (``quantisation.py``).

``report.py`` prints it, as text, as JSON and as the annotated Appendix B listing.
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from kss747 import compare, harness, scenario_params
from kss747.audit import headroom as hr
from kss747.audit import lines as ln
from kss747.audit import overflow as ov
from kss747.audit import quantisation as qn
from kss747.audit.headroom import Headroom
from kss747.audit.overflow import Overflow
from kss747.audit.quantisation import Quantisation
from kss747.errors import Kss747Error

__all__ = ["Audit", "AuditError", "Headroom", "Overflow", "Quantisation", "audit", "of_flight"]


class AuditError(Kss747Error):
    """A flight that cannot be audited (flown without the per-address profile)."""


@dataclass(frozen=True)
class Audit:
    """One flight's audit (module docstring); ``totals``: OV events by kind
    (``overflow.totals``); ``params``: the scenario's parameters, if any."""

    scenario: str
    frames: int
    interpreter: str
    headroom: Mapping[str, Headroom]
    overflow: tuple[Overflow, ...]
    quantisation: Mapping[str, Quantisation]
    totals: Mapping[str, int]
    params: Mapping[str, object] = field(default_factory=dict)

    @property
    def value_overflows(self) -> tuple[Overflow, ...]:
        """The addresses whose OV was a value overflow (the headline)."""
        return tuple(o for o in self.overflow if o.kind == "value")


def of_flight(flight: harness.Flight, image: harness.KssImage | None = None) -> Audit:
    """The audit of a flight flown with ``profile=True`` on ``image`` (default
    ``build_image()``; the image it flew: its memory classifies the words)."""
    if flight.events is None:
        raise AuditError("the flight was flown without the per-address profile "
                         "(harness.fly(..., profile=True))")
    image = image or harness.build_image()
    lines = ln.program_lines(image)
    inputs = compare.words_by_symbol(flight.input_words[1])
    found = ov.overflows(flight.events, image.memory, lines)
    return Audit(flight.scenario, flight.frames, flight.interpreter,
                 hr.headroom({**inputs, **flight.words}), tuple(found),
                 qn.by_variable(flight.scenario, inputs, flight.words, image, lines),
                 ov.totals(found), scenario_params.recorded(flight.meta))


def audit(scenario, seconds: float, image: harness.KssImage | None = None) -> Audit:
    """Fly ``scenario`` (a ``Scenario``, a catalog name or a scenario file) for ``seconds``
    with the per-address profile on ``image`` (default ``build_image()``) and audit it."""
    flight = harness.fly(scenario, seconds, profile=True, image=image)
    return of_flight(flight, image)
