"""Headroom: how close each word of ``kss747.variables`` comes to its full scale in a flight.

A word's share of full scale is |signed word| / 32768 (a B0 fraction: 1 is the scale S of
``kss747.variables``). For a double-precision pair the high (M/S) word's entry is that word and
the low (L/S) word's entry is the pair, |M * 65536 + L| / 2**31 (the low word alone is unsigned
and has no headroom of its own). ``frames_near`` counts the frames at or above ``NEAR`` of full
scale. Counts, flags and bit words are listed with their kind but are no scaled values. The
sines and cosines (unit 1, scale 1: the inputs VCSAB .. VSNRB, LOOKY's results) are bounded by
their own full scale, +1 being 7FFF by design: they are listed but never the ``worst``.
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from kss747 import variables as V

NEAR = 0.9
"""The margin of ``frames_near``: frames whose word is at least this share of full scale."""
SCALED = ("fraction", "low")
"""The kinds whose headroom is a share of a scale (ranked, and the sweep's worst)."""


@dataclass(frozen=True)
class Headroom:
    """One variable: ``max_fraction`` of full scale, at ``frame`` (the first frame that reaches
    it; value ``max_si`` in ``unit``), ``frames_near`` (at or above ``NEAR``); ``kind`` and, for a
    double-precision word, the other word of its pair."""

    symbol: str
    kind: str
    role: str
    max_fraction: float
    frames_near: int
    frame: int
    max_si: float
    unit: str
    pair: str = ""

    def as_json(self) -> dict:
        return {"max_fraction": self.max_fraction, "frames_near": self.frames_near,
                "frame": self.frame, "max_si": self.max_si, "unit": self.unit,
                "kind": self.kind, "role": self.role, "pair": self.pair or None}


def _lows() -> dict[str, str]:
    """High word -> low word of every double-precision pair."""
    return {v.pair: v.symbol for v in V.VARIABLES.values() if v.kind == "low"}


def headroom(words: Mapping[str, np.ndarray]) -> dict[str, Headroom]:
    """``Headroom`` of every variable of ``words`` (symbol -> uint16 per frame: the recorded
    words and the input words of a flight), closest to full scale first (scaled kinds first)."""
    lows = _lows()
    out = []
    for symbol, w in words.items():
        v = V.variable(symbol)
        if v.kind == "low":
            value = V.signed_words(words[v.pair]) * 65536 + np.asarray(w, dtype=np.int64)
            share = np.abs(value) / 2.0**31
            si = value * v.lsb
        else:
            share = np.abs(V.signed_words(w)) / V.WORD_STEPS
            si = V.to_si(symbol, w)
        k = int(np.argmax(share)) if len(share) else 0
        out.append(Headroom(symbol, v.kind, v.role, float(share[k]) if len(share) else 0.0,
                            int(np.sum(share >= NEAR)), k, float(si[k]) if len(si) else 0.0,
                            v.unit, v.pair or lows.get(symbol, "")))
    out.sort(key=lambda h: (h.kind not in SCALED, -h.max_fraction, h.symbol))
    return {h.symbol: h for h in out}


def bounded_by_scale(symbol: str) -> bool:
    """A sine or cosine word (unit 1, scale 1): its full scale is its own bound."""
    v = V.variable(symbol)
    return v.kind == "fraction" and v.unit == "1" and v.scale == 1.0


def tightest(rooms: Mapping[str, Headroom]) -> Headroom | None:
    """The scaled word closest to full scale (sines and cosines aside), or None."""
    scaled = [h for h in rooms.values() if h.kind in SCALED and not bounded_by_scale(h.symbol)]
    return max(scaled, key=lambda h: h.max_fraction) if scaled else None
