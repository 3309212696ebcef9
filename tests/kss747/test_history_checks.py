"""``harness.fly`` of a scenario whose History is wrong (docs/reliability.md#api-arguments, Python
API): meta=[1, 2] raised TypeError / AttributeError, NaN times flew, a history longer than asked
flew all of it. Rule (``scenarios.check_history``): a History is checked whole before anything runs
and a wrong one raises ``Kss747ArgumentTypeError`` (a wrong type) or ``Kss747ArgumentError`` (a
wrong value), naming the part; ``encode`` and ``input_words`` apply the same check."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kss747 import catalog, harness
from kss747 import scenarios as S
from kss747.errors import Kss747ArgumentError, Kss747ArgumentTypeError, Kss747Error

GOOD = catalog.get("aileron-step").history(0.2)            # 4 frames
N = GOOD.frames


def changed(**parts) -> S.History:
    return dataclasses.replace(GOOD, **parts)


def si_with(**columns) -> dict:
    return {**GOOD.si, **columns}


BAD = {  # name: (history, error, message)
    "meta a list": (changed(meta=[1, 2]), Kss747ArgumentTypeError, "meta must be a dict"),
    "meta key not str": (changed(meta={1: "x"}), Kss747ArgumentTypeError,
                         "a key of meta must be a str"),
    "NaN time": (changed(t=np.array([0, 0.05, np.nan, 0.15])), Kss747ArgumentError,
                 r"t must be the frame times .*t\[2\] is nan"),
    "t backwards": (changed(t=GOOD.t[::-1]), Kss747ArgumentError, r"t\[0\] is 0.15"),
    "t off by a frame": (changed(t=GOOD.t + 0.05), Kss747ArgumentError, r"t\[0\] is 0.05"),
    "t 2-D": (changed(t=GOOD.t.reshape(2, 2)), Kss747ArgumentError, "t must have 1 dimension"),
    "t strings": (changed(t=["0", "0.05"]), Kss747ArgumentTypeError, "t must be numbers"),
    "t None": (changed(t=None), Kss747ArgumentTypeError, "t must be numbers"),
    "longer than asked": (dataclasses.replace(catalog.get("aileron-step").history(0.3)),
                          Kss747ArgumentError, "has 6 frames, 4 asked for"),
    "si a list": (changed(si=[1]), Kss747ArgumentTypeError, "si must be a dict"),
    "si missing a symbol": (changed(si={k: v for k, v in GOOD.si.items() if k != "VHR"}),
                            Kss747ArgumentError, "si has no VHR"),
    "si unknown symbol": (changed(si=si_with(XYZ=np.zeros(N))), Kss747ArgumentError,
                          "si has an unknown key 'XYZ'"),
    "si key not str": (changed(si={**GOOD.si, 5: np.zeros(N)}), Kss747ArgumentTypeError,
                       "si: a key must be a str"),
    "si strings": (changed(si=si_with(VHR=np.array(["a"] * N))), Kss747ArgumentTypeError,
                   r"si\['VHR'\] must be numbers"),
    "si 2-D": (changed(si=si_with(VHR=np.zeros((N, 2)))), Kss747ArgumentError,
               r"si\['VHR'\] must have 1 dimension"),
    "si short": (changed(si=si_with(VHR=np.zeros(N - 1))), Kss747ArgumentError,
                 r"si\['VHR'\] holds 3 values, not 4"),
    "si complex": (changed(si=si_with(VHR=np.zeros(N, complex))), Kss747ArgumentTypeError,
                   "must be numbers"),
    "discretes missing": (changed(discretes={}), Kss747ArgumentError, "discretes has no"),
    "discrete 2": (changed(discretes={**GOOD.discretes, "freeze": np.full(N, 2)}),
                   Kss747ArgumentError, "must hold 0 or 1"),
    "discrete float": (changed(discretes={**GOOD.discretes, "freeze": np.full(N, 0.5)}),
                       Kss747ArgumentTypeError, "must be bools"),
    "aircraft long": (changed(aircraft={**GOOD.aircraft, "phi": np.zeros(N + 1)}),
                      Kss747ArgumentError, r"aircraft\['phi'\] holds 5 values"),
    "aircraft None": (changed(aircraft=None), Kss747ArgumentTypeError, "aircraft must be a dict"),
    "rows short": (changed(rows=(1, 2)), Kss747ArgumentError, "rows hold 2 line numbers"),
    "rows floats": (changed(rows=(1.5,) * N), Kss747ArgumentTypeError, "rows must hold integers"),
    "no frames": (S.History(np.zeros(0), {k: np.zeros(0) for k in S.INPUT_SYMBOLS},
                            {k: np.zeros(0, bool) for k in S.DISCRETES}),
                  Kss747ArgumentError, "it is empty|has 0 frames"),
    "not a History": ({"t": GOOD.t}, Kss747ArgumentTypeError, "must be a History"),
}


@pytest.fixture
def no_run(monkeypatch):
    """Fail if the frame protocol is reached: the checks come before anything runs."""
    def ran(*args, **kwargs):
        raise AssertionError("the machine ran")
    monkeypatch.setattr(harness, "fly_words", ran)


@pytest.mark.parametrize("case", BAD)
def test_a_wrong_history_is_refused_before_anything_runs(no_run, case):
    history, error, message = BAD[case]
    scenario = S.Scenario("mine", "a user's", lambda seconds: history)
    with pytest.raises(error, match=message) as info:
        harness.fly(scenario, 0.2)
    assert "scenario 'mine'" in str(info.value) or case == "not a History"
    with pytest.raises(error, match=message):
        harness.input_words(scenario, 0.2)
    if case != "longer than asked":
        with pytest.raises(error, match=message):
            harness.encode(history)


@pytest.mark.parametrize("scenario, message", [
    (S.Scenario(5, "", lambda s: GOOD), "the scenario's name must be a str"),
    (S.Scenario("x", "", 5), "the scenario's history must be callable")])
def test_a_wrong_scenario_is_refused(no_run, scenario, message):
    with pytest.raises(Kss747ArgumentTypeError, match=message):
        harness.fly(scenario, 0.2)


def test_a_right_history_flies_as_the_catalog_one():
    mine = S.Scenario("mine", "", lambda seconds: dataclasses.replace(
        GOOD, t=list(GOOD.t), rows=(), discretes={k: v.astype(int) for k, v in
                                                  GOOD.discretes.items()}))
    a, b = harness.fly(mine, 0.2), harness.fly("aileron-step", 0.2)
    assert all(np.array_equal(a.words[k], b.words[k]) for k in a.words)


VALUES = st.one_of(st.none(), st.integers(-3, 3), st.floats(), st.text(max_size=3),
                   st.lists(st.floats(), max_size=6), st.just(np.zeros(N)), st.just(GOOD.t),
                   st.just(np.zeros((N, 2))), st.just(np.array(["x"] * N)),
                   st.dictionaries(st.sampled_from([*S.INPUT_SYMBOLS[:2], *S.DISCRETES[:2], 5]),
                                   st.just(np.zeros(N)), max_size=3))


@settings(max_examples=200, deadline=None)
@given(field=st.sampled_from([f.name for f in dataclasses.fields(S.History)]), value=VALUES)
def test_any_wrong_part_is_a_kss747_error_or_flies(field, value):
    """hypothesis: one part of a good History replaced by anything: it flies (as the part
    allows) or raises a Kss747Error; never another exception."""
    scenario = S.Scenario("mine", "", lambda seconds: dataclasses.replace(GOOD, **{field: value}))
    try:
        flight = harness.fly(scenario, 0.2)
    except Kss747Error:
        return
    assert flight.frames == N
