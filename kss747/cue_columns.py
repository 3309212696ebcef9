"""Cue-quality columns of a sweep table (the spec's ``[cues]`` table, docs/sweeps.md).

``perceived = true`` (or a vestibular set's name, ``kss747.perception.sets()``) adds, per
perceived channel p q r fx fy fz, the RMS of simulator - aircraft (``perc_<axis>_rms``), the
time the simulator's perceived cue is above threshold (``perc_<axis>_above_s``) and the time of
false cues (``perc_<axis>_false_s``), and the number of false cues (``false_cues``).

``omct = { tests = [1, 7], frequencies = [1.0] }`` adds the emulated OMCT gain and phase of
each test at each frequency (rad/s) of the cab motion the pilot gets (the achieved one, as
every cue measure of a flight: ``kss747.cues.flight_cab``), measured on the run's image, so
that its patched Table 2 constants show in the cue criterion: ``omct<N>_gain_<w>``,
``omct<N>_phase_deg_<w>``. The
run's input scalings belong to its scenario and do not apply to the OMCT motions.
"""
from __future__ import annotations

from typing import Any, Callable

from kss747 import omct, perception

OMCT_RANGE = (0.01, 20.0)
"""rad/s: the frequencies a sweep's OMCT columns may name (the fit takes the 2nd and 3rd
harmonics below the 62.8 rad/s Nyquist frequency)."""
KEYS = ("perceived", "omct")


def parse(value: Any, fail: Callable[[str, str], None], key: str = "cues") -> tuple:
    """The ``[cues]`` table as hashable options (``(set name or "", ((test, omega), ...))``);
    ``fail(key, problem)`` for anything wrong."""
    if value is None:
        return ("", ())
    if not isinstance(value, dict):
        fail(key, f"expected a table, got {value!r}")
    for k in value:
        if k not in KEYS:
            fail(f"{key}.{k}", f"unknown key (known: {', '.join(KEYS)})")
    p = value.get("perceived", False)
    if p is True:
        p = perception.DEFAULT_SET
    elif p is False:
        p = ""
    elif p not in perception.sets():
        fail(f"{key}.perceived", f"expected true, false or a vestibular set "
                                 f"({', '.join(perception.sets())}), got {p!r}")
    pairs: tuple = ()
    if "omct" in value:
        o = value["omct"]
        if not isinstance(o, dict) or set(o) - {"tests", "frequencies"} or len(o) != 2:
            fail(f"{key}.omct", "expected { tests = [...], frequencies = [...] }")
        tests = _list(o["tests"], f"{key}.omct.tests", fail)
        freqs = _list(o["frequencies"], f"{key}.omct.frequencies", fail)
        for i, n in enumerate(tests):
            if isinstance(n, bool) or not isinstance(n, int) or n not in omct.TESTS:
                fail(f"{key}.omct.tests[{i}]", f"expected a test number 1-10, got {n!r}")
        for i, w in enumerate(freqs):
            if isinstance(w, bool) or not isinstance(w, (int, float)) or not (
                    OMCT_RANGE[0] <= w <= OMCT_RANGE[1]):
                fail(f"{key}.omct.frequencies[{i}]", f"expected rad/s in [{OMCT_RANGE[0]}, "
                                                     f"{OMCT_RANGE[1]}], got {w!r}")
        pairs = tuple((int(n), float(w)) for n in dict.fromkeys(tests)
                      for w in dict.fromkeys(freqs))
    return (p, pairs)


def _list(value, key: str, fail) -> list:
    value = value if isinstance(value, list) else [value]
    if not value:
        fail(key, "an empty list")
    return value


def column_names(options: tuple) -> list[str]:
    """The columns ``options`` add, in order."""
    p, pairs = options
    cols = []
    if p:
        cols += [f"perc_{a}_{k}" for a in perception.AXES for k in ("rms", "above_s", "false_s")]
        cols.append("false_cues")
    for n, w in pairs:
        cols += [f"omct{n}_gain_{w:g}", f"omct{n}_phase_deg_{w:g}"]
    return cols


def values(flight, options: tuple, image) -> dict[str, float]:
    """The cells of ``names(options)`` for one flown run on ``image``."""
    p, pairs = options
    row: dict[str, float] = {}
    if p:
        j = perception.assess(flight, p).as_json()
        for a, v in j["axes"].items():
            row.update({f"perc_{a}_rms": v["difference_rms"],
                        f"perc_{a}_above_s": v["simulator_above_s"],
                        f"perc_{a}_false_s": v["false_cue_s"]})
        row["false_cues"] = len(j["false_cues"])
    for n, w in pairs:
        h = omct.emulated_response(n, w, image)
        row[f"omct{n}_gain_{w:g}"] = abs(h)
        row[f"omct{n}_phase_deg_{w:g}"] = omct.phase_deg(h)
    return row
