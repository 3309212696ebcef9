"""The derived bounds of ``kss747 compare`` (the theory: ``kss747.compare``'s docstring):
``gains`` linearises the as-programmed model about rest, ``bounds`` adds the trajectory's
first-order terms, ``looky_error_lsb`` measures the sine/cosine routine's error."""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Mapping

import numpy as np

from kss747 import harness, looky
from kss747 import reference as ref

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
    return {n: (float(ref.signed_words(w)) * ref.LSB if n in ref.ANALOG_INPUTS else w)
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


def _extras(g: Gains, run: ref.ModelRun, bound: Mapping[str, float]) -> dict[str, float]:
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


def bounds(run: ref.ModelRun, constants: Mapping[str, float], looky_lsb: float) -> dict[str, float]:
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


@functools.lru_cache(maxsize=1)
def looky_error_lsb() -> float:
    """LOOKY's largest error against the exact sine / cosine (LSB), measured by running both
    routines of the image on the machine for all 65,536 arguments (``kss747.looky``)."""
    args = ref.signed_words(np.arange(65536)).astype(float) * ref.LSB * np.pi
    worst = 0.0
    for got, fn in zip(looky.result_words(harness.build_image()), (np.sin, np.cos)):
        worst = max(worst, float(np.max(np.abs(ref.signed_words(got) - fn(args) * 32768))))
    return worst
