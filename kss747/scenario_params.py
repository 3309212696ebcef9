"""A scenario's parameters (``Scenario.parameters``): each one's name, default, meaning and
values, checked the same way from Python (``checked_values``) and from the command line (``--param
NAME=VALUE``: ``from_text``, by the number rule of ``sigma2.text``), and a scenario configured
with them (``configure``; ``Scenario.configure`` makes it, ``Scenario.values`` holds them).

An integer parameter takes ASCII digits only (no sign, no ``1_0``, no other scripts' digits);
a word parameter one of its words, as written; blanks around the name or the value are allowed.
Every refusal is a ``ParameterError`` naming the scenario, the parameter and what it takes.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

from kss747 import checks
from kss747.errors import ParameterError
from sigma2 import text
from sigma2.text import shown


@dataclass(frozen=True)
class Parameter:
    """One parameter of a scenario: ``name``, ``default``, what it ``means`` (with its unit),
    and its values: the integers ``low``..``high``, or one of the words ``choices``."""

    name: str
    default: int | str
    means: str
    low: int = 0
    high: int = 0
    choices: tuple[str, ...] = ()

    @property
    def takes(self) -> str:
        """Its values as ``fly --list`` and the messages give them: ``1..7``, ``milspec |
        tustin``."""
        return " | ".join(self.choices) if self.choices else f"{self.low}..{self.high}"

    def check(self, value, scenario: str):
        """``value`` given from Python, checked (``kss747.checks``: an int is no bool or float,
        a word a str); a ``Kss747ArgumentError`` (a ``ParameterError`` for a word that is none
        of the choices) or ``Kss747ArgumentTypeError`` naming ``scenario``."""
        what = f"{scenario} {self.name}"
        if not self.choices:
            return checks.integer(value, what, self.low, self.high)
        checks.text(value, what)
        if value not in self.choices:
            raise ParameterError(f"{what} must be one of {', '.join(self.choices)}, not "
                                 f"{shown(value)}")
        return value

    def parse(self, value: str, scenario: str):
        """The value of the command-line text ``value``; a ``ParameterError`` if it is none."""
        what, value = f"{scenario} {self.name}", value.strip(text.BLANKS)
        if self.choices:
            return self.check(value, scenario)
        if not text.is_integer(value):
            raise ParameterError(f"{what}: {shown(value)} is not a decimal number (digits 0-9)")
        digits = value.lstrip("0") or "0"
        if len(digits) > len(str(self.high)) or not self.low <= int(digits) <= self.high:
            raise ParameterError(f"{what} must be {self.takes}, not {shown(value)}")
        return int(digits)


def checked_values(scenario: str, parameters: tuple[Parameter, ...], **values) -> tuple:
    """The ``values`` of ``scenario``'s ``parameters`` (keywords, each declared), checked
    (``Parameter.check``), in the parameters' order."""
    return tuple(p.check(values[p.name], scenario) for p in parameters)


def _no_such(scenario, name: str) -> ParameterError:
    where = repr(text.printable(scenario.name))          # (a file's path: all of it)
    if not scenario.parameters:
        return ParameterError(f"scenario {where} has no parameters (given {shown(name)}; "
                              "kss747 fly --list shows which have)")
    return ParameterError(f"scenario {where} has no parameter {shown(name)} (its parameters: "
                          f"{', '.join(p.name for p in scenario.parameters)})")


def configure(scenario, given: Mapping[str, object]):
    """``scenario`` (a ``kss747.scenarios.Scenario``) with the parameters ``given`` (name ->
    value; the others keep the values it has), or ``scenario`` itself if none is given; a
    ``ParameterError`` for a parameter it does not have, the checks of ``Parameter.check`` for
    a value."""
    given = checks.mapping(given, "scenario parameters", "of name -> value")
    if not given:
        return scenario
    declared = {p.name for p in scenario.parameters}
    for name in given:
        checks.text(name, "a scenario parameter's name")
        if name not in declared:
            raise _no_such(scenario, name)
    return scenario.configure(**{**dict(scenario.values), **given})


def from_text(scenario, assignments) -> dict[str, object]:
    """The parameters of ``scenario`` that the command-line ``assignments`` (``NAME=VALUE``
    texts) give, name -> value (``Parameter.parse``); a ``ParameterError`` for a text that is
    no ``NAME=VALUE``, a name ``scenario`` does not have or given twice, or a bad value."""
    declared = {p.name: p for p in scenario.parameters}
    out: dict[str, object] = {}
    for assignment in assignments:
        name, equals, value = assignment.partition("=")
        name = name.strip(text.BLANKS)
        if not equals or not name:
            raise ParameterError(f"{shown(assignment)} is not NAME=VALUE")
        if name not in declared:
            raise _no_such(scenario, name)
        if name in out:
            raise ParameterError(f"{scenario.name} {name} given twice")
        out[name] = declared[name].parse(value, scenario.name)
    return out


def listing(scenario) -> list[str]:
    """``scenario``'s parameters as ``kss747 fly --list`` shows them, one line each:
    ``--param NAME=DEFAULT  VALUES: meaning``."""
    width = max((len(f"{p.name}={p.default}") for p in scenario.parameters), default=0)
    return [f"--param {f'{p.name}={p.default}':{width}s}  {p.takes}: {p.means}"
            for p in scenario.parameters]


def recorded(meta: Mapping[str, object]) -> dict[str, object]:
    """The parameters a history's ``meta`` records (``meta["params"]``, as a flown history's
    does), or {} (a kinematic scenario's, a file's)."""
    params = meta.get("params")
    return dict(params) if isinstance(params, Mapping) else {}


def assigned(values: Mapping[str, object]) -> str:
    """``values`` as ``severity=6, seed=3, model=milspec`` (summaries and headings)."""
    return ", ".join(f"{name}={value}" for name, value in values.items())


def titled(name: str, params: Mapping[str, object]) -> str:
    """A flight's heading: the scenario ``name`` with its ``params`` if it has any
    (``turbulence (severity=6, seed=3, model=milspec)``)."""
    return f"{name} ({assigned(params)})" if params else name
