"""The public kss747 API refuses bad arguments with one error family
(docs/reliability.md#api-arguments).

Rule (docs/harness.md#fly, ``kss747.checks``): the rules of ``sigma2.checks`` (an int
or a number is never a bool or a str, a path is a str or ``os.PathLike`` without NUL, a switch
is a bool, ...), raising ``Kss747ArgumentTypeError`` (a wrong type; also a ``TypeError``) or
``Kss747ArgumentError`` (a wrong value; also a ``ValueError``), both ``Kss747Error``s and
``sigma2.errors`` argument errors. The hypothesis test feeds arbitrary Python values to every
public entry point and demands a result or an error of the documented families (``Kss747Error``;
``Sigma2Error`` for what the machine reports), never another exception, never a hang.
"""
import functools
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from kss747 import (
    aircraft,
    catalog,
    compare,
    harness,
    kinematic_scenarios,
    scenario_files,
    scenarios,
    sweep,
    timing_report,
)
from kss747 import platform as pf
from kss747 import variables as V
from kss747.errors import Kss747ArgumentError, Kss747ArgumentTypeError, Kss747Error
from sigma2.errors import ArgumentError, ArgumentTypeError, Sigma2Error
from sigma2.timing import DEFAULT_TIMING

FRAMES_2 = 0.1                    # s: two 50 ms frames
REST_2 = catalog.get("rest").history(FRAMES_2)


# ------------------------------------------------------------------ the family itself
def test_the_kss747_argument_errors_are_in_both_families():
    """One mechanism: a kss747 argument error is a Kss747Error, a sigma2 argument error and
    the matching builtin, so either package's handler (and ``except ValueError``) catches it."""
    assert issubclass(Kss747ArgumentError, Kss747Error)
    assert issubclass(Kss747ArgumentError, ArgumentError)
    assert issubclass(Kss747ArgumentError, ValueError)
    assert issubclass(Kss747ArgumentTypeError, Kss747Error)
    assert issubclass(Kss747ArgumentTypeError, ArgumentTypeError)
    assert issubclass(Kss747ArgumentTypeError, TypeError)


# ------------------------------------------------------------------ the reproducers
@pytest.mark.parametrize("call", [harness.fly, harness.input_words])
def test_a_scenario_that_is_no_scenario_nor_name(call):
    """fly(5, 1.0) / input_words(5, ...) raised AttributeError ('int' has no 'history')."""
    with pytest.raises(Kss747ArgumentTypeError, match=r"scenario must be a str, not 5 \(int\)"):
        call(5, 1.0)


@pytest.mark.parametrize("seconds", ["1", True, None, [1.0]])
def test_seconds_must_be_a_number(seconds):
    """seconds="1" and True were taken as 1 s; a bool or a str is no number (sigma2.checks)."""
    with pytest.raises(Kss747ArgumentTypeError, match="seconds must be a number of seconds"):
        harness.input_words("rest", seconds)


def test_seconds_too_large_for_a_float_is_out_of_range():
    """10**400 raised OverflowError from float(); it is a duration out of range."""
    with pytest.raises(scenarios.ScenarioError, match="at most 3600 s, got inf"):
        harness.input_words("rest", 10**400)


@pytest.mark.parametrize("name", ["fast", "saturate", "profile"])
def test_fly_switches_must_be_bools(name):
    """saturate=5 / profile=5 were taken as truth values (fast= was refused deep in run_frames,
    after the scenario was derived)."""
    with pytest.raises(Kss747ArgumentTypeError, match=f"{name} must be True or False"):
        harness.fly("rest", FRAMES_2, **{name: 5})


def test_fly_progress_and_image_are_checked_before_the_run():
    """progress=5 raised TypeError after the first chunk; image=5 AttributeError."""
    with pytest.raises(Kss747ArgumentTypeError, match="progress must be callable"):
        harness.fly("rest", FRAMES_2, progress=5)
    with pytest.raises(Kss747ArgumentTypeError, match="image must be a KssImage, not 5"):
        harness.fly("rest", FRAMES_2, image=5)


def test_encode_takes_a_history():
    with pytest.raises(Kss747ArgumentTypeError, match="history must be a History, not 5"):
        harness.encode(5)


def test_a_history_built_in_python_is_checked_whole():
    """A History with a missing input or a column of another length raised KeyError / numpy's
    ValueError from np.stack; one that is shorter than t flew len(t) frames off its words."""
    h = REST_2
    with pytest.raises(Kss747ArgumentError, match="the history: si has no MFXWB"):
        harness.encode(scenarios.History(h.t, {}, h.discretes))
    with pytest.raises(Kss747ArgumentError, match=r"si\['MFXWB'\] holds 3 values, not 2"):
        harness.encode(scenarios.History(h.t, {**h.si, "MFXWB": np.zeros(3)}, h.discretes))
    with pytest.raises(Kss747ArgumentTypeError,
                       match=r"the history: si\['MFXWB'\] must be numbers"):
        harness.encode(scenarios.History(h.t, {**h.si, "MFXWB": [[1, 2], [3]]}, h.discretes))
    short = scenarios.Scenario("short", "", lambda seconds: scenarios.History(
        h.t[:1], h.si, h.discretes))
    with pytest.raises(Kss747ArgumentError, match="scenario 'short' has 1 frame, 2 asked for"):
        harness.fly(short, FRAMES_2)


def test_link_sources_and_source_files_take_paths():
    with pytest.raises(Kss747ArgumentTypeError, match="files must be a list of paths"):
        harness.link_sources(5)
    with pytest.raises(Kss747ArgumentTypeError, match=r"files\[0\] must be a path"):
        harness.link_sources([None])
    with pytest.raises(Kss747ArgumentTypeError, match="asm_dir must be a path"):
        harness.source_files(5)


@pytest.mark.parametrize("value, error", [(5, Kss747ArgumentTypeError),
                                          (None, Kss747ArgumentTypeError),
                                          ("a\0b.csv", Kss747ArgumentError)])
def test_catalog_get_names_a_scenario_by_str(value, error):
    """catalog.get(5) / (None) raised AttributeError ('.lower'), a NUL ValueError from open."""
    with pytest.raises(error):
        catalog.get(value)


@pytest.mark.parametrize("call", [scenario_files.read_history, scenario_files.file_scenario])
def test_scenario_files_are_paths(call):
    """read_history(5) raised TypeError from open(), a NUL in the path ValueError."""
    with pytest.raises(Kss747ArgumentTypeError, match="scenario file must be a path"):
        call(5)
    with pytest.raises(Kss747ArgumentError, match="holds a NUL character"):
        call("a\0.csv")


def test_variables_take_symbols_as_str():
    """variable([]) raised TypeError (unhashable); address("X", 5) TypeError."""
    with pytest.raises(Kss747ArgumentTypeError, match="symbol must be a str"):
        V.variable([])
    with pytest.raises(Kss747ArgumentTypeError, match="symbols must be a dict"):
        V.address("MXC", 5)
    with pytest.raises(Kss747ArgumentTypeError, match=r"symbols\['MXC'\] must be an int"):
        V.address("MXC", {"MXC": "a"})


def test_to_words_takes_numbers_and_a_limit_triple():
    """to_words("MFXWB", "a") raised ValueError from numpy; limit=5 TypeError."""
    with pytest.raises(Kss747ArgumentTypeError, match="MFXWB values must be numbers"):
        V.to_words("MFXWB", "a")
    with pytest.raises(Kss747ArgumentTypeError, match=r"limit must be None or \(low, high"):
        V.to_words("MFXWB", [0.0], limit=5)
    with pytest.raises(Kss747ArgumentTypeError, match="saturate must be True or False"):
        V.to_words("MFXWB", [0.0], saturate="yes")


@pytest.mark.parametrize("words, error", [([70000], Kss747ArgumentError),
                                          ([-1], Kss747ArgumentError),
                                          ([1.5], Kss747ArgumentTypeError),
                                          ("a", Kss747ArgumentTypeError)])
def test_to_si_takes_words(words, error):
    """to_si of 70000 / -1 raised numpy's OverflowError, of 1.5 read it as word 1 (sigma2.checks:
    a word is an int 0..65535)."""
    with pytest.raises(error):
        V.to_si("MXC", words)


def test_platform_functions_check_their_other_arguments():
    """geometry=5 raised AttributeError; forward's tol / max_iter / strict were not checked
    (max_iter=10**9 would iterate for as long as it is told)."""
    with pytest.raises(Kss747ArgumentTypeError, match="geometry must be a Geometry"):
        pf.leg_lengths(np.zeros(6), 5)
    with pytest.raises(Kss747ArgumentTypeError, match="geometry must be a Geometry"):
        pf.check_limits(np.zeros((2, 6)), geometry=5)
    with pytest.raises(Kss747ArgumentTypeError, match="limits must be a AxisLimits"):
        pf.check_limits(np.zeros((2, 6)), limits=5)
    with pytest.raises(Kss747ArgumentTypeError, match="t0 must be a number"):
        pf.check_limits(np.zeros((2, 6)), t0="0")
    lengths = pf.leg_lengths(np.zeros(6))
    with pytest.raises(Kss747ArgumentError, match="max_iter must be 1..1000"):
        pf.forward(lengths, max_iter=10**9)
    with pytest.raises(pf.PoseShapeError, match="tol"):
        pf.forward(lengths, tol=math.nan)
    with pytest.raises(Kss747ArgumentTypeError, match="strict must be True or False"):
        pf.forward(lengths, strict=None)
    with pytest.raises(Kss747ArgumentTypeError, match="geometry file must be a path"):
        pf.load_geometry(5)


def test_aircraft_arguments():
    """aircraft.fly([], 1) raised TypeError (unhashable); seconds=True flew 1 s; turbulence's
    model [] TypeError."""
    with pytest.raises(Kss747ArgumentTypeError, match="flown scenario must be a str"):
        aircraft.fly([], 1.0)
    with pytest.raises(Kss747ArgumentTypeError, match="seconds must be a number"):
        aircraft.fly("takeoff", True)
    with pytest.raises(Kss747ArgumentTypeError, match="use_cache must be True or False"):
        aircraft.fly("takeoff", 1.0, use_cache=None)
    with pytest.raises(Kss747ArgumentTypeError, match="turbulence model must be a str"):
        aircraft.turbulence(model=[])
    with pytest.raises(Kss747ArgumentError, match="turbulence severity must be 1..7, not 9"):
        aircraft.turbulence(9)
    with pytest.raises(Kss747ArgumentError, match="turbulence seed must be 0..2147483647"):
        aircraft.turbulence(seed=2**40)


def test_flight_outputs_and_discretes():
    """columns(5) / csv_text(None) raised AttributeError; discrete_words([], ...) TypeError."""
    for call in (harness.columns, harness.metadata, harness.npz_bytes, harness.csv_text):
        with pytest.raises(Kss747ArgumentTypeError, match="flight must be a Flight"):
            call(5)
    with pytest.raises(Kss747ArgumentTypeError, match="discrete must be a str"):
        V.discrete_words([], [True])
    with pytest.raises(Kss747ArgumentTypeError, match="freeze flags must be bools"):
        V.discrete_words("freeze", ["a"])             # was read as True
    with pytest.raises(Kss747ArgumentTypeError, match="freeze flags must be bools"):
        V.discrete_words("freeze", "abc")             # was IndexError
    with pytest.raises(Kss747ArgumentError, match="freeze flags must be 1-dimensional"):
        V.discrete_words("freeze", np.ones((2, 2), dtype=bool))
    with pytest.raises(Kss747ArgumentError, match="freeze flags must hold 0 or 1 only"):
        V.discrete_words("freeze", [0, 2])


def test_compare_timing_report_and_sweep_entry_points():
    """compare_scenario("rest", ...) raised AttributeError (.name), from_flight(5, ...)
    AttributeError, load_spec("a\\0") ValueError from open."""
    with pytest.raises(Kss747ArgumentTypeError, match="scenario must be a Scenario"):
        compare.compare_scenario("rest", 1.0)
    with pytest.raises(Kss747ArgumentTypeError, match="seconds must be a number"):
        compare.compare_scenario(catalog.get("rest"), "1")
    with pytest.raises(Kss747ArgumentTypeError, match="flight must be a Flight"):
        timing_report.from_flight(5, DEFAULT_TIMING)
    with pytest.raises(Kss747ArgumentTypeError, match="model must be a TimingModel"):
        timing_report.from_flight(flight(), 5)
    with pytest.raises(Kss747ArgumentTypeError, match="spec must be a path"):
        sweep.load_spec(5)
    with pytest.raises(Kss747ArgumentError, match="holds a NUL character"):
        sweep.load_spec("a\0")


# ------------------------------------------------------------------ arbitrary values
@functools.lru_cache(maxsize=1)
def flight() -> harness.Flight:
    """A flight long enough for the timing report (16 bands of Table 3: 0.8 s)."""
    return harness.fly("rest", 0.8, profile=True)


def _long_run(value) -> bool:
    """A valid duration longer than a few frames (the test stays bounded)."""
    try:
        return 0.3 < float(value) <= scenarios.MAX_SECONDS
    except (TypeError, ValueError, OverflowError):
        return False


ANYTHING = st.one_of(
    st.none(), st.booleans(), st.integers(), st.integers(-2**70, 2**70),
    st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=12),
    st.binary(max_size=8), st.lists(st.integers(-5, 70000), max_size=4),
    st.lists(st.floats(), max_size=3), st.dictionaries(st.text(max_size=3), st.integers(),
                                                       max_size=2),
    st.tuples(st.floats(), st.floats(), st.text(max_size=3)),
    hnp.arrays(st.sampled_from([np.float64, np.int64, np.uint16, np.bool_]),
               hnp.array_shapes(max_dims=2, max_side=7)),
    st.just("a\0b"), st.just(np.nan), st.just(10**400), st.just(object()))
SECONDS = st.integers(0, 3).flatmap(lambda i: st.sampled_from([0.05, FRAMES_2, 0.2]) if i < 3
                                    else ANYTHING.filter(lambda v: not _long_run(v)))
KINEMATIC = st.sampled_from(sorted(kinematic_scenarios.KINEMATIC))


def _either(*good):
    """A valid value (three times in four) or an arbitrary one: every argument can be wrong,
    and calls with all of them right still reach the deep paths."""
    valid = st.one_of(*good)           # (one_of would flatten ANYTHING's own branches)
    return st.integers(0, 3).flatmap(lambda i: valid if i < 3 else ANYTHING)


POSES = _either(hnp.arrays(np.float64, st.sampled_from([(6,), (2, 6), (3, 6)]),
                          elements=st.floats(-0.3, 0.3)))
COLUMNS = st.one_of(st.just(REST_2.si["MFXWB"]), ANYTHING)
HISTORIES = st.builds(
    scenarios.History, _either(st.just(REST_2.t)),
    _either(st.just(REST_2.si), st.builds(lambda k, v: {**REST_2.si, k: v},
                                          st.sampled_from(sorted(REST_2.si)), COLUMNS)),
    _either(st.just(REST_2.discretes), st.builds(lambda k, v: {**REST_2.discretes, k: v},
                                                 st.sampled_from(scenarios.DISCRETES),
                                                 COLUMNS)))
USER_SCENARIOS = st.builds(lambda h: scenarios.Scenario("user", "", lambda seconds: h),
                           _either(HISTORIES))


def _calls():
    """(entry point, positional args, keyword args) with each argument valid or arbitrary."""
    geometry = _either(st.none(), st.just(pf.default_geometry()))
    return st.one_of(
        st.tuples(st.just(harness.fly),
                  st.tuples(_either(KINEMATIC, USER_SCENARIOS), SECONDS),
                  st.fixed_dictionaries({}, optional={
                      "fast": _either(st.booleans()), "saturate": _either(st.booleans()),
                      "profile": _either(st.booleans()),
                      "progress": _either(st.none(), st.just(lambda n: None)),
                      "image": _either(st.none())})),
        st.tuples(st.just(harness.input_words), st.tuples(_either(KINEMATIC), SECONDS),
                  st.fixed_dictionaries({}, optional={"saturate": _either(st.booleans())})),
        st.tuples(st.just(harness.encode), st.tuples(_either(HISTORIES),
                                                     _either(st.booleans())),
                  st.just({})),
        st.tuples(st.just(catalog.get), st.tuples(_either(KINEMATIC)), st.just({})),
        st.tuples(st.just(V.variable), st.tuples(_either(st.sampled_from(list(V.VARIABLES)))),
                  st.just({})),
        st.tuples(st.just(V.to_words), st.tuples(_either(st.sampled_from(V.INPUTS)),
                                                 _either(st.lists(st.floats(-3, 3)))),
                  st.fixed_dictionaries({}, optional={"saturate": _either(st.booleans()),
                                                      "limit": ANYTHING})),
        st.tuples(st.just(V.to_si), st.tuples(_either(st.sampled_from(list(V.VARIABLES))),
                                              _either(st.lists(st.integers(0, 65535)))),
                  st.just({})),
        st.tuples(st.just(V.address), st.tuples(_either(st.just("MXC")),
                                                _either(st.just({"MXC": 0x800}))),
                  st.just({})),
        st.tuples(st.just(scenario_files.read_history), st.tuples(ANYTHING), st.just({})),
        st.tuples(st.just(pf.leg_lengths), st.tuples(POSES, geometry), st.just({})),
        st.tuples(st.just(pf.forward), st.tuples(_either(st.just(pf.leg_lengths(np.zeros(6))))),
                  st.fixed_dictionaries({}, optional={
                      "guess": _either(st.none(), POSES), "geometry": geometry,
                      "tol": _either(st.floats(1e-12, 1e-6)),
                      "max_iter": _either(st.integers(1, 40)),
                      "strict": _either(st.booleans())})),
        st.tuples(st.just(pf.check_limits), st.tuples(POSES),
                  st.fixed_dictionaries({}, optional={
                      "dt": _either(st.floats(0.01, 1)), "geometry": geometry,
                      "limits": _either(st.none()), "t0": _either(st.floats(-10, 10))})),
        st.tuples(st.just(aircraft.turbulence), st.tuples(), st.fixed_dictionaries(
            {}, optional={"severity": _either(st.integers(1, 7)),
                          "seed": _either(st.integers(0, 99)),
                          "model": _either(st.sampled_from(["milspec", "tustin"]))})),
        st.tuples(st.just(aircraft.fly), st.tuples(ANYTHING, SECONDS), st.just({})),
        st.tuples(st.just(compare.compare_scenario), st.tuples(ANYTHING, SECONDS),
                  st.just({})),
        st.tuples(st.just(timing_report.from_flight),
                  st.tuples(_either(st.builds(flight)), _either(st.just(DEFAULT_TIMING)),
                            _either(st.sampled_from(list(timing_report.QUANTISATION)))),
                  st.just({})),
        st.tuples(st.just(sweep.load_spec), st.tuples(ANYTHING), st.just({})),
        st.tuples(st.sampled_from([harness.columns, harness.metadata, harness.npz_bytes,
                                   harness.csv_text]), st.tuples(_either(st.builds(flight))),
                  st.just({})),
        st.tuples(st.just(V.discrete_words), st.tuples(
            _either(st.sampled_from(list(V.DISCRETE_WORDS))), _either(st.lists(st.booleans()))),
                  st.just({})),
    )


@settings(max_examples=400, deadline=None, suppress_health_check=list(HealthCheck))
@given(_calls())
def test_any_argument_gives_a_result_or_a_documented_error(call):
    """Every public kss747 entry point, fed arbitrary Python values in every argument (durations
    kept to a few frames so the test is bounded): a result, or a Kss747Error / Sigma2Error."""
    function, args, kwargs = call
    try:
        function(*args, **kwargs)
    except (Kss747Error, Sigma2Error):
        pass
