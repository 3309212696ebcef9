"""The Objective Motion Cueing Test (kss747.omct): the fit, the cues it reads, the measured
as-written response against its analytic prediction, the achieved response against section
12's theory of the base, and the command."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest
from click.testing import CliRunner

from kss747 import cues, lead_lag, omct, omct_analytic
from kss747.cli import cli
from kss747.frame import FRAME_S


def test_frequencies_are_the_standards_twelve():
    """ICAO 9625 Attachment F: 0.1 to 15.85 rad/s, five per decade."""
    w = np.array(omct.FREQUENCIES)
    assert len(w) == 12 and w[0] == pytest.approx(0.1) and w[-1] == pytest.approx(15.849, 1e-4)
    assert np.allclose(np.diff(np.log10(w)), 0.2)


def test_fit_recovers_the_fundamental_under_trend_and_harmonics():
    """``fit``: a sine with a quadratic trend and a large 2nd harmonic on a window of two whole
    periods gives back the fundamental's phasor exactly (without the harmonic and trend terms
    in the fit it would not)."""
    w = 0.3
    t = np.arange(int(round(2 * 2 * math.pi / w / FRAME_S))) * FRAME_S + 100.0
    y = (0.7 * np.cos(w * t) - 0.2 * np.sin(w * t) + 0.5 * np.cos(2 * w * t + 1)
         + 0.3 - 0.01 * t + 2e-4 * t**2)
    h, resid = omct.fit(y, t, w)
    assert h == pytest.approx(0.7 + 0.2j, abs=1e-9)
    assert resid < 1e-9
    plain = 2 / len(t) * np.sum(y * np.exp(-1j * w * t))        # a bare DFT bin is biased
    assert abs(plain - (0.7 + 0.2j)) > 1e-3


def test_central_difference_kernel_is_the_one_the_cab_rates_have():
    """cues.cab forms rates by central differences; their response to a sampled sine is
    sin(wT)/(wT) of the true rate (0.90 at 15.85 rad/s), what ``central_difference`` says."""
    w = omct.FREQUENCIES[-1]
    t = np.arange(2000) * FRAME_S
    theta = 0.01 * np.sin(w * t)
    zero = np.zeros_like(t)
    rates = cues.cab({"MXMDD": zero, "MYMDD": zero, "MZMDD": zero, "MYAWSM": zero,
                      "MPITCHSM": theta, "MROLLSM": zero}).rates
    got, _ = omct.fit(rates[10:-10, 1], t[10:-10], w)
    true = 0.01 * w * (1 + 0j)                                  # d/dt sin = w cos: phasor w
    assert got / true == pytest.approx(cues.central_difference(np.array([w]))[0], rel=1e-9)
    assert cues.central_difference(np.array([w]))[0] == pytest.approx(0.90, abs=0.01)


def test_cues_refuse_what_they_cannot_form():
    from kss747.scenarios import History
    h = History(t=np.zeros(1), si={}, discretes={}, aircraft={}, meta={"scenario": "x.csv"})
    with pytest.raises(cues.CueError, match="x.csv: no aircraft cues"):
        cues.aircraft(h)
    with pytest.raises(cues.CueError, match="MXMDD"):
        cues.cab({"MYAWSM": np.zeros(3)})


def _largest_angle(test: omct.Test, result: omct.OmctResult) -> np.ndarray:
    """Per frequency: the largest angle of the run (rad), the aircraft's attitude amplitude or
    the cab's angle amplitude as the prediction has it."""
    out = []
    for w in result.frequencies:
        p = result.plans[(test.motion, w)]
        r = omct_analytic.cab_responses(test.motion, w)
        cab = max(abs(r[k][0]) / w for k in "pqr") * p.amplitude
        out.append(max(cab, p.amplitude if test.motion in ("pitch", "roll", "yaw") else 0.0))
    return np.array(out)


@pytest.mark.parametrize("scale", [0.1, 1.0])
def test_measured_as_written_omct_is_the_analytic_prediction(scale):
    """The as-written model is linear between its limits: its measured OMCT (the motions
    flown through kinematics.derive_frames, the cab's cues fitted) equals the python-control
    prediction from the report's transfer functions and Table 2 (kss747.omct_analytic, 20 Hz
    rectangular integration) for all ten tests at the twelve frequencies.

    Tolerance, derived: the model's nonlinear terms are the sines, cosines and tangents of
    angles of at most a (the aircraft's attitude or the cab's angle); at the fundamental their
    cubic terms change a signal by at most a^2/2 relative, and a chain has at most four of them
    (the input sin(theta), the Euler rates, the inertial transformation, the cab's R^T), so
    |H_measured - H_predicted| <= 2 a^2 S, S the magnitude of the terms that make the output
    (``size=True``: the x'' and g theta_m of pitch -> surge nearly cancel at 6-10 rad/s), plus
    1e-5 S for the fit: what the quadratic trend leaves of the 20 s and 200 s washout
    transients (below 1e-6 in the exactly linear yaw and heave chains). At scale 1 (a up to
    0.1 rad, the cab's tilt for 1 m/s^2) that is up to 2 %; at scale 0.1 it is 100 times
    less, which is what shows the match is not a coincidence of amplitude."""
    result = omct.measure_responses(scale=scale, models=("as_written",))
    w = np.array(result.frequencies)
    for n, test in omct.TESTS.items():
        measured = result.responses[n]["as_written"].h
        predicted = omct_analytic.response(test, w)
        size = np.abs(omct_analytic.response(test, w, size=True))
        allowed = (2 * _largest_angle(test, result) ** 2 + 1e-5) * size
        error = np.abs(measured - predicted)
        assert np.all(error <= allowed), (n, test.name, error / size, allowed / size)


def test_continuous_prediction_departs_at_high_frequency_only():
    """The report's transfer functions in s against the 20 Hz integration: alike at
    0.1 rad/s (below 1e-2), apart by the frame's phase at 15.85 rad/s (the rectangular rule
    leads by about one frame, wT = 45 deg, in the pitch rate)."""
    t1 = omct.TESTS[1]
    w = np.array([0.1, omct.FREQUENCIES[-1]])
    d = omct_analytic.response(t1, w)
    c = omct_analytic.response(t1, w, "continuous")
    assert abs(d[0] / c[0] - 1) < 1e-2
    lead = math.degrees(np.angle(d[1] / c[1]))
    assert 40 < lead < 50


def test_achieved_omct_is_section_12s_theory_of_the_base():
    """The achieved motion (docs/cues.md#omct-achieved) in the frequency domain: the cab motion the
    base makes of MOTOUT's words, over the commanded one, is the lead L(z) and the held lag
    (lead_lag.cab_response) within 1 % and 1 deg from 0.25 to 15.85 rad/s, in the pitch and roll
    rates and the surge specific force: up to 1.20 times the commanded at 6.3 rad/s (the
    backward-difference lead over the lag and the hold), 68 deg behind it at 15.85 rad/s in the
    rates."""
    w = (0.251, 1.0, 3.981, 6.31, 15.849)
    r = omct.measure_responses((1, 2, 4), frequencies=w, models=("emulated", "achieved"))
    for n, kind in ((1, "rate"), (2, "rate"), (4, "force")):
        ratio = r.responses[n]["achieved"].h / r.responses[n]["emulated"].h
        d = ratio / lead_lag.cab_response(w, kind)
        assert np.all(np.abs(np.abs(d) - 1) < 0.01), (n, np.abs(d))
        assert np.all(np.abs(np.degrees(np.angle(d))) < 1.0), (n, np.degrees(np.angle(d)))
    assert abs(lead_lag.cab_response(6.31, "rate")[0]) == pytest.approx(1.20, abs=0.01)
    assert math.degrees(np.angle(lead_lag.cab_response(15.849, "rate")[0])) == pytest.approx(
        -67.8, abs=0.5)


@pytest.fixture(scope="module")
def pitch_json():
    out = CliRunner().invoke(cli, ["omct", "--test", "1", "--json"])
    assert out.exit_code == 0, out.output
    return json.loads(out.output)


def test_omct_json_holds_the_four_models_of_a_test(pitch_json):
    t = pitch_json["tests"]["1"]
    assert t["name"] == "pitch" and t["input"] == "aircraft q (rad/s)"
    assert t["output"] == "cab q (rad/s)" and len(t["frequencies_rad_s"]) == 12
    for model in omct.MODELS:
        assert len(t[model]["gain"]) == len(t[model]["phase_deg"]) == 12
    emu, prog = (np.array(t[m]["gain"]) for m in ("emulated", "as_programmed"))
    assert np.all(np.abs(emu / prog - 1) < 0.01)     # the 5 deg pitch: quantisation < 1 %
    k = t["frequencies_rad_s"].index(1.0)
    assert 0.7 < t["emulated"]["gain"][k] < 0.9        # 6 s high-pass + tilt at 1 rad/s
    assert abs(t["achieved"]["gain"][k] / t["emulated"]["gain"][k] - 1) < 0.01
    assert t["achieved"]["gain"][-1] > 1.1 * t["emulated"]["gain"][-1]   # the lead's peak


@pytest.mark.parametrize("args, status, message", [
    (["omct", "--test", "11"], 2, "11"),
    (["omct", "--scale", "0"], 2, "scale"),
    (["omct", "--test", "1", "--plot", "/nonexistent/dir"], 1, "no such directory"),
])
def test_omct_refuses_bad_options(args, status, message):
    out = CliRunner().invoke(cli, args)
    assert out.exit_code == status and message in out.output
    assert "Traceback" not in out.output


def test_readme_excerpt_is_the_commands_output(tmp_path):
    """docs/cues.md#omct: the excerpt of ``kss747 omct --test 2`` is what the command prints,
    and ``--plot DIR`` writes the figure."""
    from pathlib import Path
    readme = (Path(__file__).resolve().parents[2] / "docs" / "cues.md").read_text(encoding="utf-8")
    start = readme.index("test 2: roll: aircraft p (rad/s)")
    excerpt = readme[start:readme.index("```", start)].rstrip("\n")
    out = CliRunner().invoke(cli, ["omct", "--test", "2", "--plot", str(tmp_path)])
    assert out.exit_code == 0, out.output
    assert excerpt in out.output
    assert (tmp_path / "omct-test-2.png").stat().st_size > 10_000
