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

import functools
import math
from dataclasses import dataclass, field, replace
from typing import Mapping

import numpy as np

from kss747 import checks, notebook, scenario_params
from kss747 import reference as ref
from kss747.scenarios import Scenario, check_seconds

DELTA = 1e-7
"""Size of the linearisation's perturbation (fraction units; the model is exact, so the
second-order terms are ~1e-7 of the gains)."""
FAST_FRAMES = 1500
"""Frames summed term by term (75 s: every mode but the 20 s and 200 s rotational washouts has
decayed to < 2e-4); the rest is the exact signed tail C (I - A)^-1 A^n B, whose terms are those
real washout poles alone and so of one sign."""
REST_WORDS = {n: 0 for n in ref.INPUT_WORDS} | {
    "VCSAB": 0x7FFF, "VCSB": 0x7FFF, "VCSPB": 0x7FFF, "VVXBP": 1, "DISOP075": 0x0008}
"""Input words at rest: in the air (VBOG 0, so every wind-to-body node is active), level, still,
moving, no freeze, no return to ground; cosines 7FFF."""


CHECK_EVERY = 20
"""Frames between the stored partial sums of |h| and h (a run of n frames uses the first
checkpoint at or after n: its bound covers every frame of the run)."""


@dataclass(frozen=True)
class Gains:
    """Gains from each quantisation node (``cols``) to each variable or node (``rows``), as
    partial sums over the first ``CHECK_EVERY * (j + 1)`` frames of the impulse response."""

    rows: tuple[str, ...]
    cols: tuple[str, ...]
    l1: np.ndarray           # (checkpoints, rows, cols): sum_{n < N_j} |h[n]|
    dc: np.ndarray           # (checkpoints, rows, cols): sum_{n < N_j} h[n]
    tail: np.ndarray         # (rows, cols): the signed sum of every h[n] after the last
    tail_l1: np.ndarray      # ... and its absolute value
    rest: Mapping[str, float]
    nodes: Mapping[str, ref.Node]

    def at(self, frames: int) -> tuple[np.ndarray, np.ndarray]:
        """(l1, dc) over a run of ``frames`` frames (beyond the checkpoints: the whole tail)."""
        j = -(-frames // CHECK_EVERY) - 1
        if j < len(self.l1):
            return self.l1[max(j, 0)], self.dc[max(j, 0)]
        return self.l1[-1] + self.tail_l1, self.dc[-1] + self.tail

    def bound(self, frames: int, errors: Mapping[str, tuple[float, float]]) -> np.ndarray:
        """Per row, over a run of ``frames``: the sum over nodes of their error sizes (one-sided
        s, symmetric e; LSB) through the gains: s (|dc| + l1) / 2 + e l1."""
        l1, dc = self.at(frames)
        one = np.array([errors.get(c, (0.0, 0.0))[0] for c in self.cols])
        sym = np.array([errors.get(c, (0.0, 0.0))[1] for c in self.cols])
        return 0.5 * (np.abs(dc) + l1) @ one + l1 @ sym


def _rest_inputs() -> dict:
    return {n: (float(ref.signed(w)) * ref.LSB if n in ref.ANALOG_INPUTS else w)
            for n, w in REST_WORDS.items()}


def _linearise(k: Mapping[str, float]):
    """One frame about rest with a DELTA at every state and node: (A, B, C, D), the nodes, the
    rows, the rest values."""
    u = _rest_inputs()
    q0 = ref.Quant(k, record=False)
    s0 = ref.new_state(q0)
    ref.frame(q0, s0, u)
    nodes = dict(q0.nodes)
    cols = tuple(nodes)
    n_full = len(ref.FULL)
    n_state = n_full + len(ref.WORDS)
    width = n_state + len(cols)
    eye = np.eye(width) * DELTA
    q = ref.Quant(k, inject={c: eye[n_state + i] for i, c in enumerate(cols)}, record=False)
    s = ref.new_state(q)
    for j, n in enumerate(ref.FULL):
        s[n] = eye[j]
    for j, n in enumerate(ref.WORDS):
        q.v[n] = eye[n_full + j]
    ref.frame(q, s, u)
    operands = {o for nd in nodes.values() for o in nd.ops}
    rows = tuple(n for n in ref.VARIABLES if n not in ref.CONTROL) + tuple(
        o for o in cols if o in operands and o not in ref.VARIABLES)
    rest = {n: float(q0.v[n]) for n in q0.v if np.ndim(q0.v[n]) == 0}
    x = np.array([s[n] for n in ref.FULL] + [q.v[n] for n in ref.WORDS]) / DELTA
    y = np.array([np.broadcast_to(q.v[n] - rest.get(n, 0.0), (width,)) for n in rows]) / DELTA
    return (x[:, :n_state], x[:, n_state:], y[:, :n_state], y[:, n_state:]), nodes, rows, rest


@functools.lru_cache(maxsize=4)
def _gains(constants: tuple) -> Gains:
    (a, b, c, d), nodes, rows, rest = _linearise(dict(constants))
    l1, dc = np.abs(d), d.copy()
    l1s, dcs = [], []
    m = b
    for n in range(1, FAST_FRAMES + 1):
        if n % CHECK_EVERY == 0:
            l1s.append(l1.copy())
            dcs.append(dc.copy())
        h = c @ m
        l1 += np.abs(h)
        dc += h
        m = a @ m
    tail = c @ np.linalg.solve(np.eye(len(a)) - a, m) + (dc - dcs[-1])
    return Gains(rows, tuple(nodes), np.array(l1s), np.array(dcs), tail,
                 np.abs(tail - (dc - dcs[-1])) + (l1 - l1s[-1]), rest, nodes)


def gains(constants: Mapping[str, float]) -> Gains:
    """The linearised program's gains for a constants set (cached per process)."""
    return _gains(tuple(sorted(constants.items())))


KIND_ERRORS = {"floor": (1.0, 0.0), "trunc": (0.0, 1.0)}
"""Error sizes (one-sided, symmetric) in LSB per node kind; "looky" is measured per image."""


def _extras(g: Gains, run: ref.Run, bound: Mapping[str, float]) -> dict[str, float]:
    """Per active product / DIV / trig node of ``run``: the first-order error (LSB) its
    operands' bounds bring along the trajectory beyond the linearisation about rest."""
    out = {}
    for name, tr in run.trace.items():
        nd = g.nodes.get(name)
        if nd is None or name not in run.active:
            continue
        b = [bound.get(o, 0.0) for o in nd.ops]
        r = [g.rest.get(o, 0.0) for o in nd.ops]
        if nd.kind == "floor" and len(nd.ops) == 2:
            x, y = tr[:, 0], tr[:, 1]
            e = abs(nd.coef) * (b[0] * np.max(np.abs(y - r[1])) + b[1] * np.max(np.abs(x - r[0])))
        elif nd.kind == "trunc":
            x, y, z = tr[:, 0], tr[:, 1], tr[:, 2]
            e = (b[0] * np.max(np.abs(y / z - r[1] / r[2]))
                 + b[1] * np.max(np.abs(x / z - r[0] / r[2]))
                 + b[2] * np.max(np.abs(x * y / z**2 - r[0] * r[1] / r[2]**2)))
        elif nd.kind == "looky":
            deriv = ref.TRIG["cos" if nd.fn == "sin" else "sin"]     # |f'| up to the sign
            e = math.pi * b[0] * np.max(np.abs(deriv(np.pi * tr[:, 0]) - deriv(np.pi * r[0])))
        else:
            continue
        out[name] = float(e)
    return out


def bounds(run: ref.Run, constants: Mapping[str, float], looky_lsb: float) -> dict[str, float]:
    """The derived bound (LSB of its word) of |emulator - as-programmed| for every variable of
    ``run``, given LOOKY's measured maximum error ``looky_lsb`` (LSB)."""
    g = gains(constants)
    own = {}
    for c, nd in g.nodes.items():
        if c in run.active:
            own[c] = (0.0, looky_lsb) if nd.kind == "looky" else KIND_ERRORS[nd.kind]
    frames = len(run.t)
    base = g.bound(frames, own)
    extra = _extras(g, run, dict(zip(g.rows, base)))
    total = base + g.bound(frames, {c: (0.0, e) for c, e in extra.items()})
    return {r: float(b) for r, b in zip(g.rows, total) if r in ref.VARIABLES}


# ------------------------------------------------------------------ the machine and LOOKY
def emulator_words(recorded: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The machine's side of a comparison from recorded words (symbol -> uint16 per frame, as
    ``harness.Flight.words``): every variable of ``reference.VARIABLES`` recorded, as signed
    words per frame, and the L/S words of the integrators (``reference.ACCUMULATORS``) as
    unsigned ones."""
    lows = [ls for _, ls in ref.ACCUMULATORS]
    out = {n: ref.signed(recorded[n]) for n in ref.VARIABLES if n in recorded}
    return out | {n: np.asarray(recorded[n]).astype(np.int64) for n in lows}


def emulate(words: Mapping[str, np.ndarray], image=None) -> dict[str, np.ndarray]:
    """Fly the linked image on any input words (symbol -> uint16 per frame, as
    ``reference.run`` reads them; no range check: the wrap demonstration writes words the
    harness refuses) with the harness's frame protocol (``harness.fly_words``);
    ``emulator_words`` of every recorded word (``variables.RECORDED``)."""
    from kss747 import harness, variables
    from sigma2.errors import Sigma2Error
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


@functools.lru_cache(maxsize=1)
def looky_error_lsb() -> float:
    """LOOKY's largest error against the exact sine / cosine (LSB), measured by running both
    routines of the image on the machine for all 65,536 arguments (``kss747.looky``)."""
    from kss747 import harness, looky
    args = ref.signed(np.arange(65536)).astype(float) * ref.LSB * np.pi
    worst = 0.0
    for got, fn in zip(looky.results(harness.build_image()), (np.sin, np.cos)):
        worst = max(worst, float(np.max(np.abs(ref.signed(got) - fn(args) * 32768))))
    return worst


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
    programmed: ref.Run                   # fraction units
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
        scale = _scale(symbol)
        if which == "emulator":
            return self.emulator[symbol] * scale
        return self.programmed.si(symbol)


def _scale(symbol: str) -> float:
    """SI per word step (kss747.variables: S / 32768 for a fraction, 1 for a count or flag)."""
    from kss747 import variables
    return variables.VARIABLES[symbol].lsb


def written_inputs(words: Mapping[str, np.ndarray]) -> tuple[dict, dict]:
    """The as-written model's inputs from the machine's input words: SI values of the analog
    words (kss747.variables scales) and the discretes as the programs test them."""
    from kss747 import variables
    si = {n: ref.signed(words[n]) * variables.VARIABLES[n].lsb for n in ref.ANALOG_INPUTS}
    flags = {
        "on_ground": ref.signed(words["VBOG"]) < 0,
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
    from kss747 import harness, variables, washout
    image = image or harness.build_image()
    k = ref.program_constants(image.memory, image.symbols)
    programmed = ref.run(words, k)
    emulator = emulate(words, image) if emulator is None else emulator
    written = washout.run(*written_inputs(words))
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
                       m.bound_lsb, mx * _scale(ms), m.unit, mx <= m.bound_lsb and not m.wrapped,
                       None, m.wrapped)
    return ScenarioComparison(name, programmed.t, rows, emulator, programmed, written)


def words_by_symbol(words: np.ndarray) -> dict[str, np.ndarray]:
    """Input words as the harness writes them (``harness.input_words``, ``Flight.input_words``:
    uint16[F, n], the columns ``variables.INPUTS`` in order) -> symbol -> uint16 per frame."""
    from kss747 import variables
    return {n: words[:, i] for i, n in enumerate(variables.INPUTS)}


def scenario_words(scenario, seconds: float) -> dict[str, np.ndarray]:
    """The input words of ``scenario`` for ``seconds`` (symbol -> uint16 per frame): exactly
    what the harness writes before each frame (``harness.input_words``, range-checked)."""
    from kss747 import harness
    return words_by_symbol(harness.input_words(scenario, seconds)[1])


def compare_scenario(scenario, seconds: float) -> ScenarioComparison:
    """``compare_words`` on a scenario's flight (``harness.fly``, input words range-checked):
    its input words and the words it recorded. A runaway frame or a machine fault is a
    ``CompareError``. ``scenario``: a ``Scenario``."""
    checks.instance(scenario, Scenario, "scenario")
    check_seconds(seconds)           # before the Sigma2Error net below: its own typed error
    from kss747 import harness
    from sigma2.errors import Sigma2Error
    try:
        flight = harness.fly(scenario, seconds)
    except Sigma2Error as exc:
        raise CompareError(str(exc)) from None
    from kss747 import cues, perception
    c = replace(compare_words(scenario.name, words_by_symbol(flight.input_words[1]),
                              emulator=emulator_words(flight.words)),
                params=scenario_params.recorded(flight.meta))
    try:                                 # the cues, where the history has the aircraft's
        return replace(c, perceived=perception.assess(flight), cue_errors=cues.cue_errors(flight))
    except cues.CueError:
        return c


# ------------------------------------------------------------------ reports
DEFAULT_SECONDS = 60.0
"""Default length of every scenario of ``kss747 compare`` (s)."""


def compare_all(names, seconds: float = DEFAULT_SECONDS) -> dict[str, ScenarioComparison]:
    """``compare_scenario`` for each named scenario (``kss747.catalog``), in order."""
    from kss747 import catalog
    return {n: compare_scenario(catalog.get(n), seconds) for n in names}


def as_json(results: Mapping[str, ScenarioComparison]) -> dict:
    """``{"ok", "scenarios": {NAME: {"outputs": {SYMBOL: {...}}, "states": {...},
    "perceived_motion": {...} or None, "cue_errors": {...} or None}}, "params": {NAME:
    {PARAMETER: value}}}`` (``perception.Assessment.as_json``, ``cues.cue_errors``; ``params``:
    each scenario's, {} if it has none)."""
    scenarios = {}
    for name, c in results.items():
        groups = {"outputs": {}, "states": {}}
        for n, r in c.rows.items():
            groups["outputs" if r.role == "output" else "states"][n] = r.as_json()
        groups["perceived_motion"] = c.perceived.as_json() if c.perceived else None
        groups["cue_errors"] = dict(c.cue_errors) or None
        scenarios[name] = groups
    return {"ok": all(c.ok for c in results.values()), "scenarios": scenarios,
            "params": {name: dict(c.params) for name, c in results.items()}}


def _g(x: float | None) -> str:
    return "-" if x is None else f"{x:.3g}"


def table(c: ScenarioComparison) -> str:
    """One scenario as text: a line per variable, outputs first."""
    head = (f"{'symbol':<9} {'role':<6} {'max LSB':>8} {'rms LSB':>8} {'bound':>8} "
            f"{'max SI':>10} {'unit':<8} {'prog-writ SI':>12}  within")
    lines = [f"scenario {scenario_params.titled(c.name, c.params)}: {len(c.t)} frames, "
             f"{'all within their bounds' if c.ok else 'NOT all within their bounds'}", head]
    rows = sorted(c.rows.values(), key=lambda r: r.role != "output")
    for r in rows:
        mark = "yes" if r.within else ("WRAPPED" if r.wrapped else "NO")
        lines.append(f"{r.symbol:<9} {r.role:<6} {r.max_lsb:8.2f} {r.rms_lsb:8.2f} "
                     f"{r.bound_lsb:8.2f} {r.max_si:10.3g} {r.unit:<8} "
                     f"{_g(r.written_max_si):>12}  {mark}")
    if c.cue_errors:
        from kss747.cues import CUES
        lines += ["", "cue errors, |cab - aircraft| RMS / peak (specific force m/s^2, rates "
                  "rad/s):"]
        for prefix, what in (("", "achieved "), ("cmd_", "commanded")):
            lines.append(f"  {what} " + "  ".join(
                f"{stem} {c.cue_errors[f'{prefix}{stem}_rms_{unit}']:.3g}/"
                f"{c.cue_errors[f'{prefix}{stem}_peak_{unit}']:.3g}"
                for stem, _, unit in CUES))
    if c.perceived is not None:
        from kss747 import perception
        lines += ["", perception.table(c.perceived, c.name)]
    return "\n".join(lines)


def worst(c: ScenarioComparison, count: int = 3) -> list[Row]:
    """The worst cases to plot: the output using the largest share of its bound, then the
    words with the largest differences in LSB (L/S rows are drawn as their M/S words)."""
    rows = [r for r in c.rows.values() if r.bound_lsb > 0 and r.symbol in ref.VARIABLES]
    out = [max((r for r in rows if r.role == "output"), key=lambda r: r.max_lsb / r.bound_lsb)]
    out += [r for r in sorted(rows, key=lambda r: r.max_lsb, reverse=True) if r not in out]
    return out[:count]


def plot(c: ScenarioComparison, path=None, count: int = 3, symbols=None, *, write=None,
         window=None):
    """The worst ``count`` variables of ``c`` (or the named ``symbols``): emulator,
    as-programmed, as-written in SI, and emulator - as-programmed in LSB against its bound,
    within ``window`` (t0, t1) s if given (``kss747.plots.plot_compare``: the Figure, written
    to ``path`` if given, by ``write`` if given)."""
    from kss747 import plots
    panels = []
    for r in (worst(c, count) if symbols is None else [c.rows[n] for n in symbols]):
        model = c.programmed.lsb(r.symbol)
        panels.append(plots.ComparePanel(
            r.symbol, r.unit, c.si(r.symbol, "emulator"), c.si(r.symbol, "programmed"),
            c.written.get(r.symbol), c.emulator[r.symbol] - model, r.bound_lsb))
    return plots.plot_compare(path, c.t, panels, f"kss747 compare: scenario "
                              f"{scenario_params.titled(c.name, c.params)}", write=write,
                              window=window)


# ------------------------------------------------------------------ deviations
def program_choices(constants: Mapping[str, float]):
    """The program's departures from the report as ``washout.Choices``, every coefficient from
    the constants it multiplies by and the scales of the words it combines (kss747.variables):
    an SI coefficient is S_out / S_in * (constant word * 2**(SALD - 1))."""
    from kss747 import washout
    s = {n: _scale(n) * 32768 for n in ("BXDD", "BPITCHM", "BPITCHDD", "UBCD", "BROLLDD",
                                          "VBCD", "BYDD", "BROLLM", "MXDD", "MPITCHM", "MYDD",
                                          "MROLLM")}
    tilt = washout.parameters()
    k = constants
    return washout.Choices(
        g_x=s["BXDD"] / s["BPITCHM"],                                   # P1 483: + BPITCHM
        g_pitch_tilt=s["UBCD"] / (s["BPITCHDD"] * tilt["theta_lp"]["tau"] ** 2 * k["KP13"] / 2),
        g_roll_tilt=s["VBCD"] / (s["BROLLDD"] * tilt["phi_lp"]["tau"] ** 2 * k["KR13"] / 2),
        g_y=s["BYDD"] * k["KR28"] * 2,                                  # P1 584-585: SALD 2
        phi_lp_gain=s["BYDD"] / s["BROLLM"] * k["KR12"],                # P1 588-589: SALD 1
        x_error_gain=s["MXDD"] / s["MPITCHM"] * k["KX1"] / 2,           # P1 300-303
        y_error_gain=s["MYDD"] / s["MROLLM"] * k["KY1"] / 2,            # P1 307-310
        roll_hp_share=_scale("SROLLDD") / _scale("MROLLDD"),            # P2 47-63
        zb_in_xy=False,                                                 # P2 367-427
        hold_frames=1 - int(k[ref.HOLD_WORD]),                          # P1 141-155
        hold_at_start=True,                                             # LTCNDT DATA 0
        ground_speed_zero=True)                                         # P1 54-59


DEPARTURES = (
    ("roll_hp_share", "half-scale roll cue: p_hp enters p_s and p_s dot halved (P2 47-63)",
     ("roll_hp_share",)),
    ("x_error_gain", "KX1: x''_b2 = -1.2 theta_hp instead of -g theta_hp (P1 300-303, 380)",
     ("x_error_gain",)),
    ("y_error_gain", "KY1: y''_b2 = +1.2 phi_hp instead of +g phi_hp (P1 307-310, 381)",
     ("y_error_gain",)),
    ("phi_lp_gain", "KR12 halved: +5.0 phi_lp instead of +g phi_lp in (6.7) (P1 367, 588)",
     ("phi_lp_gain",)),
    ("g_10", "g = 10 in the tilt coordination: BXDD - BPITCHM, KP13, KR13, KR28",
     ("g_x", "g_pitch_tilt", "g_roll_tilt", "g_y")),
    ("zb_in_xy", "z''_b dropped from (7.1) and (7.2) (Appendix A note, P2 367-427)",
     ("zb_in_xy",)),
    ("hold", "hold of 1 + 20 frames, also at start-up on the ground (P1 141-155, 372-374)",
     ("hold_frames", "hold_at_start")),
    ("ground_speed_zero", "zero ground speed zeroes u', v', w' on the ground (P1 54-59)",
     ("ground_speed_zero",)),
)
"""Each departure of the program from the report: key, description, the ``washout.Choices``
fields that carry it."""
RESIDUALS = (
    ("order", "integration order and coupling timing: as programmed (Table 2 constants) - "
              "as written with every departure above"),
    ("constants", "constant quantisation: as programmed with the DEC words - with Table 2"),
    ("total", "all of it: as programmed - as written (the table's prog-writ column)"),
)
COMMANDS = ref.OUTPUTS[:6]


def departures(scenarios, seconds: float = DEFAULT_SECONDS) -> dict[str, dict[str, tuple]]:
    """Per departure (DEPARTURES, then RESIDUALS), per command: (max |effect| in SI over the
    ``scenarios`` (each a ``Scenario`` or a catalog name), the scenario where it is largest).
    A departure's effect is the as-written model with that one program choice minus the
    as-written model."""
    import dataclasses

    from kss747 import catalog, harness, washout
    image = harness.build_image()
    k = ref.program_constants(image.memory, image.symbols)
    k2 = ref.table2_constants(image.memory, image.symbols)
    every = program_choices(k2)
    out = {key: {c: (0.0, "") for c in COMMANDS}
           for key in [d[0] for d in DEPARTURES] + [r[0] for r in RESIDUALS]}

    def note(key, name, a, b):
        for c in COMMANDS:
            e = float(np.max(np.abs(a[c] - b[c]))) if len(a[c]) else 0.0
            if e > out[key][c][0]:
                out[key][c] = (e, name)

    for scenario in scenarios:
        scenario = scenario if isinstance(scenario, Scenario) else catalog.get(scenario)
        name = scenario.name
        words = scenario_words(scenario, seconds)
        si, flags = written_inputs(words)
        report = washout.run(si, flags)
        for key, _, fields in DEPARTURES:
            one = dataclasses.replace(washout.REPORT,
                                      **{f: getattr(every, f) for f in fields})
            note(key, name, washout.run(si, flags, one), report)
        p1, p2 = (ref.run(words, c) for c in (k, k2))
        si1, si2 = ({c: p.si(c) for c in COMMANDS} for p in (p1, p2))
        note("order", name, si2, washout.run(si, flags, every))
        note("constants", name, si1, si2)
        note("total", name, si1, report)
    return out


def departures_markdown(effects: Mapping[str, dict[str, tuple]]) -> str:
    """The departures table of docs/DEVIATIONS.md: max effect per command (scenario)."""
    from kss747 import variables
    text = {d[0]: d[1] for d in DEPARTURES} | {r[0]: r[1] for r in RESIDUALS}
    head = "| departure | " + " | ".join(
        f"{c} ({variables.VARIABLES[c].unit})" for c in COMMANDS) + " |"
    lines = [head, "|" + "---|" * (len(COMMANDS) + 1)]
    for key, row in effects.items():
        cells = [f"{v:.3g} ({s})" if v else "0" for v, s in (row[c] for c in COMMANDS)]
        lines.append(f"| {text[key]} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


# ------------------------------------------------------------------ the wrap a user trips over
WRAP_PEAK_G = 1.2
"""F_x/W the wrap demonstration ramps to (g): inside MFXWB's word (1.748 g) but beyond the
1.02 g that LOOP1's rescale (MUL KXU1, SALD 3: UWD = 1.715 MFXWB) can hold."""


def wrap_words(seconds: float = 20.0) -> dict[str, np.ndarray]:
    """Input words of the wrap demonstration: in the air, level, 1 g lift, F_x/W ramping from 0
    to WRAP_PEAK_G over the first half and held. Written as words directly: the harness's own
    check (kss747.variables.program_limits) refuses this input."""
    from kss747 import variables
    frames = int(round(seconds / 0.05))
    t = np.arange(frames) * 0.05
    fx = WRAP_PEAK_G * np.clip(t / (seconds / 2), 0.0, 1.0)
    words = {n: np.zeros(frames, dtype=np.uint16) for n in ref.INPUT_WORDS}
    for n in ("VCSAB", "VCSB", "VCSPB"):
        words[n][:] = 0x7FFF
    words["VVXBP"][:] = 1
    words["DISOP075"][:] = 0x0008
    words["MFXWB"] = variables.to_words("MFXWB", fx)[0]
    words["MFZWB"] = variables.to_words("MFZWB", np.full(frames, -1.0))[0]
    return words


def wrap_demo(seconds: float = 20.0) -> ScenarioComparison:
    """``compare_words`` on ``wrap_words``: where F_x/W passes 1.02 g the emulated UWD wraps
    from +10 m/s^2 to -10 m/s^2 and every longitudinal cue downstream follows it."""
    return compare_words(f"wrap: F_x/W ramp to {WRAP_PEAK_G} g", wrap_words(seconds))
