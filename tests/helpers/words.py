"""Hypothesis strategies of machine words, edge values first."""
from __future__ import annotations

from hypothesis import strategies as st

EDGE = st.sampled_from([0, 1, 0x7FFF, 0x8000, 0xFFFF, 0x10C0, 0x00C0, 0x0042, 0x1042, 0x2C00,
                        0x7F76, 0x5020, 0x4BFF, 0x67FE, 0x20BF, 0x23FF])


WORD = st.one_of(st.integers(0, 0xFFFF), EDGE,
                 st.integers(0, 0xFFF).map(lambda v: 0x7000 | v),     # COPY
                 st.integers(0, 0x3FF).map(lambda v: 0x2000 | v),     # shifts
                 st.integers(0, 0xFF))                                # WD codes
