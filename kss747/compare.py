"""Regression of the emulated 1975 program against the as-programmed and as-written models.

Bounds are derived, not tuned. The machine computes the same statements as
``kss747.reference`` but drops bits at named places (``reference.Node``): the floored high half
of every MUL and every M/S word read (one-sided, (-1, 0] LSB), ``SARS 1`` (floored), DIV
(truncated toward zero, |e| < 1 LSB) and the sine/cosine routine (LOOKY's measured error). The
difference emulator - model of a variable v is, to first order, the sum over those places i of
their errors filtered by the impulse response h_vi from i to v. ``gains`` linearises the model
about rest (every signal 0) - one frame with a unit error at each place and each state, i.e.
the state-space matrices A, B, C, D of the program's own coefficients - and sums h_vi over
the length of the run (an error at frame k reaches frame n only through h[n - k]):
``l1`` = sum |h| (worst-case gain) and ``dc`` = sum h (the gain to a constant bias; a high-pass
filter's 1/KR2 ~ 72). A one-sided error of 1 LSB contributes ``(|dc| + l1) / 2``, a symmetric one
of e LSB ``e * l1``.

About rest the products of two signals vanish (sin 0 = 0), so ``bounds`` adds, per product node
of the run, the first-order term the trajectory brings: ``|c| (B_a max|b - b0| + B_b max|a - a0|)``
(operand bounds B from the first step, operand values a, b along the run, rest values a0, b0),
likewise for DIV and for sine / cosine (``pi B_arg max|f'(pi arg) - f'(pi arg0)|``), filtered
with ``l1``. That is the bound to first order in the trajectory; iterating it would compound
worst-case maxima around the Euler-angle loop (200 s washout) into nonsense. Not covered
(reported, not bounded): words that wrap (a model value outside the word), and the 21-frame
hold's frozen filter (its linearisation is the running filter's).
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Mapping

import numpy as np

from kss747 import (
    checks,
    cues,
    dec_constants,
    harness,
    notebook,
    perception,
    scenario_params,
    variables,
    washout,
)
from kss747 import reference as ref
from kss747.compare_bounds import bounds, looky_error_lsb
from kss747.scenarios import Scenario, check_seconds
from sigma2.errors import Sigma2Error


# ------------------------------------------------------------------ the machine
def emulator_words(recorded: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The machine's side of a comparison from recorded words (symbol -> uint16 per frame, as
    ``harness.Flight.words``): every variable of ``reference.VARIABLES`` recorded, as signed
    words per frame, and the L/S words of the integrators (``reference.ACCUMULATORS``) as
    unsigned ones."""
    lows = [ls for _, ls in ref.ACCUMULATORS]
    out = {n: ref.signed_words(recorded[n]) for n in ref.VARIABLES if n in recorded}
    return out | {n: np.asarray(recorded[n]).astype(np.int64) for n in lows}


def emulate(words: Mapping[str, np.ndarray], image=None) -> dict[str, np.ndarray]:
    """Fly the linked image on any input words (symbol -> uint16 per frame, as
    ``reference.run_as_programmed`` reads them; no range check: the wrap demonstration writes
    words the harness refuses) with the harness's frame protocol (``harness.fly_words``);
    ``emulator_words`` of every recorded word (``variables.RECORDED``)."""
    image = image or harness.build_image()
    ref.input_fractions(words)                                  # all there, one length
    columns = np.stack([np.asarray(words[n], dtype=np.uint16) for n in variables.INPUTS],
                       axis=1)
    inputs = harness.symbol_addresses(variables.INPUTS, image)
    record = harness.symbol_addresses(variables.RECORDED, image)
    try:
        _, run = harness.fly_words(inputs, columns, record, image=image)
    except Sigma2Error as exc:
        raise CompareError(str(exc)) from None
    return emulator_words(dict(zip(variables.RECORDED, run.recorded.T)))


class CompareError(ref.Kss747Error):
    """A comparison that cannot be made (a runaway frame, an unknown scenario)."""


# ------------------------------------------------------------------ one scenario
@dataclass(frozen=True)
class Row:
    """One variable of one scenario: emulator - as-programmed (max, RMS in LSB of its word;
    max in SI), its derived bound (LSB), and max |as-programmed - as-written| in SI."""

    symbol: str
    role: str
    max_lsb: float
    rms_lsb: float
    bound_lsb: float
    max_si: float
    unit: str
    within: bool
    written_max_si: float | None
    wrapped: bool

    def as_json(self) -> dict:
        return {"max_lsb": self.max_lsb, "rms_lsb": self.rms_lsb, "bound_lsb": self.bound_lsb,
                "max_si": self.max_si, "unit": self.unit, "within": self.within,
                "written_max_si": self.written_max_si}


@notebook.summarised(notebook.comparison_summary)
@dataclass(frozen=True)
class ScenarioComparison:
    """Everything one scenario's comparison computed (rows by symbol, and the three runs);
    of a scenario with the aircraft's channels, the perceived motion and the cue errors of the
    cab's achieved motion and, prefixed ``cmd_``, of the commanded one (``cues.cue_errors``)."""

    name: str
    t: np.ndarray
    rows: dict[str, Row]
    emulator: dict[str, np.ndarray]       # signed words per frame
    programmed: ref.ModelRun                   # fraction units
    written: dict[str, np.ndarray]        # SI
    perceived: object = None              # kss747.perception.Assessment of the flight, or None
    cue_errors: Mapping[str, float] = field(default_factory=dict)   # cues.cue_errors
    params: Mapping[str, object] = field(default_factory=dict)   # the scenario's, if any

    @property
    def ok(self) -> bool:
        return all(r.within for r in self.rows.values())

    def si(self, symbol: str, which: str) -> np.ndarray:
        """A variable in SI: ``which`` = emulator | programmed | written."""
        if which == "written":
            return self.written[symbol]
        lsb = word_lsb(symbol)
        if which == "emulator":
            return self.emulator[symbol] * lsb
        return self.programmed.si(symbol)


def word_lsb(symbol: str) -> float:
    """SI per word step (kss747.variables: S / 32768 for a fraction, 1 for a count or flag)."""
    return variables.VARIABLES[symbol].lsb


def written_inputs(words: Mapping[str, np.ndarray]) -> tuple[dict, dict]:
    """The as-written model's inputs from the machine's input words: SI values of the analog
    words (kss747.variables scales) and the discretes as the programs test them."""
    si = {n: ref.signed_words(words[n]) * variables.VARIABLES[n].lsb for n in ref.ANALOG_INPUTS}
    flags = {
        "on_ground": ref.signed_words(words["VBOG"]) < 0,
        "freeze": (np.asarray(words["ACTFLG04"]) & 0x0880) != 0,
        "return_to_ground": (np.asarray(words["DISOP075"]) & 0x0008) == 0,
        "ground_speed_zero": np.asarray(words["VVXBP"]) == 0,
    }
    return si, flags


def compare_words(name: str, words: Mapping[str, np.ndarray], image=None,
                  emulator: Mapping[str, np.ndarray] | None = None) -> ScenarioComparison:
    """Emulator, as-programmed and as-written on the same input words; one Row per variable
    (an L/S word's Row: its pair M/S + L/S / 65536 in LSB of the M/S word, the M/S bound).
    ``emulator``: the machine's words on these inputs (``emulator_words`` of a flight), else
    ``emulate(words, image)``."""
    image = image or harness.build_image()
    k = dec_constants.program_constants(image.memory, image.symbols)
    programmed = ref.run_as_programmed(words, k)
    emulator = emulate(words, image) if emulator is None else emulator
    written = washout.run_as_written(*written_inputs(words))
    bound = bounds(programmed, k, looky_error_lsb())
    rows = {}
    for n in ref.VARIABLES:
        if n not in emulator or n not in variables.VARIABLES:
            continue
        var = variables.VARIABLES[n]
        model = programmed.values[n] if n in ref.CONTROL else programmed.lsb(n)
        diff = emulator[n] - model
        b = 0.0 if n in ref.CONTROL else bound[n]
        wrapped = n not in ref.CONTROL and bool(np.any((model > 32767 + b) |
                                                         (model < -32768 - b)))
        mx = float(np.max(np.abs(diff))) if len(diff) else 0.0
        w = None
        if n in written:
            w = float(np.max(np.abs(model * var.lsb - written[n]))) if len(diff) else 0.0
        rows[n] = Row(n, var.role, mx, float(np.sqrt(np.mean(diff**2))) if len(diff) else 0.0,
                      b, mx * var.lsb, var.unit, (mx <= b) and not wrapped, w, wrapped)
    for ms, ls in ref.ACCUMULATORS:          # the pair (M/S + L/S / 65536), in M/S-word LSB
        m = rows[ms]
        diff = emulator[ms] + emulator[ls] / 65536.0 - programmed.lsb(ms)
        mx = float(np.max(np.abs(diff))) if len(diff) else 0.0
        rows[ls] = Row(ls, m.role, mx, float(np.sqrt(np.mean(diff**2))) if len(diff) else 0.0,
                       m.bound_lsb, mx * word_lsb(ms), m.unit, mx <= m.bound_lsb and not m.wrapped,
                       None, m.wrapped)
    return ScenarioComparison(name, programmed.t, rows, emulator, programmed, written)


def words_by_symbol(words: np.ndarray) -> dict[str, np.ndarray]:
    """Input words as the harness writes them (``harness.input_words``, ``Flight.input_words``:
    uint16[F, n], the columns ``variables.INPUTS`` in order) -> symbol -> uint16 per frame."""
    return {n: words[:, i] for i, n in enumerate(variables.INPUTS)}


def scenario_words(scenario, seconds: float) -> dict[str, np.ndarray]:
    """The input words of ``scenario`` for ``seconds`` (symbol -> uint16 per frame): exactly
    what the harness writes before each frame (``harness.input_words``, range-checked)."""
    return words_by_symbol(harness.input_words(scenario, seconds)[1])


def compare_scenario(scenario, seconds: float) -> ScenarioComparison:
    """``compare_words`` on a scenario's flight (``harness.fly``, input words range-checked):
    its input words and the words it recorded. A runaway frame or a machine fault is a
    ``CompareError``. ``scenario``: a ``Scenario``."""
    checks.instance(scenario, Scenario, "scenario")
    check_seconds(seconds)           # before the Sigma2Error net below: its own typed error
    try:
        flight = harness.fly(scenario, seconds)
    except Sigma2Error as exc:
        raise CompareError(str(exc)) from None
    c = replace(compare_words(scenario.name, words_by_symbol(flight.input_words[1]),
                              emulator=emulator_words(flight.words)),
                params=scenario_params.recorded(flight.meta))
    try:                                 # the cues, where the history has the aircraft's
        return replace(c, perceived=perception.assess(flight), cue_errors=cues.cue_errors(flight))
    except cues.CueError:
        return c
