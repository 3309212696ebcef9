"""docs/fly.md#vrrd-scale: VRRD's interface scale is an explicit assumption, runnable both ways.

Rule: at the listing's 4 rad/s^2 the cab's roll-acceleration sum SROLLDD is about half the
aircraft's p dot (the half-scale roll cue); at the summation section's 2 rad/s^2 it agrees with
it (Fig. 1c: "the rotational accelerations agree very well"). The sweep's input scaling
``scale = { VRRD = 2 }`` and ``fig1.flight(2)`` are the same run.
"""
import inspect

import numpy as np
import pytest

from kss747 import catalog, fig1, harness, sweep
from kss747 import variables as V
from kss747.scenarios import Scenario


@pytest.fixture(scope="module")
def flights():
    return {scale: fig1.flight(scale) for scale in fig1.SCALES}


def test_the_scale_is_the_documented_assumption():
    assert V.VARIABLES["VRRD"].scale == V.VRRD_SCALE == 4.0
    assert V.VRRD_SCALE_ALTERNATIVE == 2.0
    source = inspect.getsource(V)
    doc = source.split("VRRD_SCALE = 4.0", 1)[1].split("\nVRRD_SCALE_ALTERNATIVE = ", 1)[0]
    for evidence in ("208-212", "344", "summation section", "Fig. 1c", "VRRD = 2"):
        assert evidence in doc, evidence


def test_fig1c_agrees_only_at_two_rad_s2(flights):
    at4, at2 = (fig1.agreement(flights[s]) for s in fig1.SCALES)
    assert 0.4 < at4["slope"] < 0.55 and at4["correlation"] > 0.95
    assert 0.9 < at2["slope"] < 1.05 and at2["correlation"] > 0.95


def test_the_sweep_scaling_is_the_same_run(flights):
    base = catalog.get("aileron-step")
    scaled = sweep.scaled_history(base.history(fig1.SECONDS), {"VRRD": 2.0})
    f = harness.fly(Scenario("aileron-step", "", lambda s: scaled), fig1.SECONDS)
    two, four = flights[2.0].si, flights[4.0].si
    assert f.si.keys() == two.keys()
    assert all(np.array_equal(f.si[k], two[k]) for k in two)
    assert not np.array_equal(four["SROLLDD"], two["SROLLDD"])
