"""The OMCT as tables, JSON and Bode plots (``kss747 omct``), with the analytic prediction, the
quantisation report and the gain and phase distortion at 1 rad/s.

Quantisation: the emulator and the as-programmed model read the same input words and compute
the same statements; they differ only where the machine drops bits. So the emulated response
over the as-programmed one, at the same amplitude, is what the fixed point does to the response:
a gain ratio away from 1 or a phase difference is quantisation (or a dead band, where small
signals are floored away). ``QUANT_FLAG`` marks where it exceeds 1 % or 1 deg.

Fidelity at 1 rad/s (Sinacori, as revised by Schroeder, NASA/TP-1999-208766; Hosman and Advani
2016): the gain and the phase distortion of each direct channel at 1 rad/s (an OMCT frequency).
The boundary values of the fidelity regions and of the OMCT criterion could not be read here, so
no region is assigned (``FIDELITY_BOUNDARIES``); the two numbers are given to be placed on them.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from kss747 import omct, omct_analytic, plots
from kss747.omct import TESTS, OmctResult

QUANT_FLAG = (0.01, 1.0)
"""Relative gain change and phase change (deg), emulated vs as-programmed, that is reported."""
FIDELITY_BOUNDARIES = None
"""Not sourced: the Sinacori/Schroeder regions and the Hosman-Advani criterion (module doc)."""
DENSE = np.logspace(-1.2, math.log10(30.0), 200)
"""rad/s: where the analytic curves of a Bode plot are drawn."""


def _gain_unit(test: omct.Test) -> str:
    """The gain's unit: the output cue's over the input cue's."""
    units = {"rate": "rad/s", "force": "m/s^2"}
    out, inp = units[test.output[0]], units[test.input[0]]
    return "1" if out == inp else f"({out})/({inp})"


def amplitude_text(test: omct.Test, scale: float) -> str:
    size, limit = omct.AMPLITUDES[test.motion]
    if limit is None:
        return f"{scale * size:g} m/s^2 of {test.motion} acceleration"
    return (f"{math.degrees(scale * size):g} deg of {test.motion}, at most "
            f"{scale * limit:g} rad/s^2 (A = min(a, limit / omega^2))")


def _quantisation(result: OmctResult, n: int) -> tuple[np.ndarray, np.ndarray]:
    """(relative gain change, phase change deg) of the emulated response over the
    as-programmed one at each frequency."""
    r = result.responses[n]
    ratio = r["emulated"].h / r["as_programmed"].h
    return np.abs(ratio) - 1, np.degrees(np.angle(ratio))


def _flags(result: OmctResult, n: int) -> np.ndarray:
    dg, dp = _quantisation(result, n)
    return (np.abs(dg) > QUANT_FLAG[0]) | (np.abs(dp) > QUANT_FLAG[1])


def prediction(test: omct.Test, omega, domain: str = "discrete") -> np.ndarray:
    return omct_analytic.response(test, np.asarray(omega, float), domain)


def fidelity(result: OmctResult) -> dict:
    """Gain and phase distortion (deg) at 1 rad/s of each direct channel (tests 1-6) and model."""
    w = np.array(result.frequencies)
    k = int(np.argmin(np.abs(w - 1.0)))
    out = {}
    for n in (n for n in result.responses if n <= 6):
        out[TESTS[n].name] = {m: {"gain": float(abs(r.h[k])),
                                  "phase_distortion_deg": float(np.degrees(np.angle(r.h[k])))}
                              for m, r in result.responses[n].items()}
    return {"omega_rad_s": float(w[k]), "channels": out,
            "regions": "not assigned: the boundary values of the Sinacori/Schroeder fidelity "
                       "regions (NASA/TP-1999-208766) and of the Hosman-Advani OMCT criterion "
                       "could not be sourced"}


def omct_json(result: OmctResult) -> dict:
    """``{"tests": {"<n>": {"name", "input", "output", "frequencies_rad_s", "emulated":
    {"gain", "phase_deg"}, "achieved": {...}, "as_programmed": {...}, "as_written": {...},
    ...}}, ...}``."""
    tests = {}
    w = np.array(result.frequencies)
    for n, per in result.responses.items():
        t = TESTS[n]
        entry = {"name": t.name, "input": t.describe("input"), "output": t.describe("output"),
                 "gain_unit": _gain_unit(t), "amplitude": amplitude_text(t, result.scale),
                 "frequencies_rad_s": [float(x) for x in w]}
        for model, r in per.items():
            entry[model] = {"gain": r.gain.tolist(), "phase_deg": r.phase_deg.tolist(),
                            "fit_residual": [x if math.isfinite(x) else None
                                             for x in r.residual.tolist()]}
        h = prediction(t, w)
        entry["as_written_predicted"] = {"gain": np.abs(h).tolist(),
                                         "phase_deg": np.degrees(np.angle(h)).tolist()}
        if "emulated" in per and "as_programmed" in per:
            dg, dp = _quantisation(result, n)
            entry["quantisation"] = {"gain_change": dg.tolist(), "phase_change_deg": dp.tolist()}
        tests[str(n)] = entry
    return {"amplitude_scale": result.scale, "tests": tests, "fidelity_1rad_s": fidelity(result),
            "source": "ICAO 9625 ed. 3 Amendment 3 Attachment F (frequencies); amplitudes ours "
                      "(kss747.omct.AMPLITUDES: the standard's table could not be sourced)"}


def _cell(r, k: int) -> str:
    return f"{r.gain[k]:9.4g} {r.phase_deg[k]:7.1f}"


def omct_table(result: OmctResult, n: int) -> str:
    """One test as text: per frequency the gain and phase of each model and of the analytic
    as-written prediction, and the quantisation change (emulated / as-programmed)."""
    t = TESTS[n]
    per = result.responses[n]
    w = np.array(result.frequencies)
    h = prediction(t, w)
    lines = [f"test {n}: {t.name}: {t.describe('input')} -> {t.describe('output')}, gain in "
             f"{_gain_unit(t)}",
             f"  input: {amplitude_text(t, result.scale)}",
             "  omega  " + "".join(f"{m.replace('_', '-'):>18s}" for m in per)
             + f"{'predicted':>18s}" + ("     quantisation" if "as_programmed" in per
                                          and "emulated" in per else ""),
             "  rad/s  " + "        gain   phase" * (len(per) + 1)
             + ("   gain%   deg" if "as_programmed" in per and "emulated" in per else "")]
    quant = "as_programmed" in per and "emulated" in per
    dg, dp = _quantisation(result, n) if quant else (None, None)
    for k, om in enumerate(w):
        row = f"  {om:6.3f} " + " ".join(_cell(per[m], k) for m in per)
        row += f" {abs(h[k]):9.4g} {math.degrees(np.angle(h[k])):7.1f}"
        if quant:
            mark = " *" if _flags(result, n)[k] else ""
            row += f"  {100 * dg[k]:+6.2f} {dp[k]:+5.2f}{mark}"
        lines.append(row)
    if quant:
        bad = w[_flags(result, n)]
        lines.append("  quantisation: " + ("within 1 % and 1 deg at every frequency" if not
                     len(bad) else "changes the response at " + ", ".join(f"{x:.3f}"
                                                                          for x in bad)
                     + " rad/s (*)"))
    return "\n".join(lines)


def omct_text(result: OmctResult) -> str:
    """Every test's table, then the fidelity numbers at 1 rad/s."""
    parts = [omct_table(result, n) for n in result.responses]
    fid = fidelity(result)
    if fid["channels"]:
        lines = [f"gain and phase distortion at {fid['omega_rad_s']:g} rad/s (Sinacori/Schroeder "
                 "fidelity, Hosman-Advani criterion; the boundaries could not be sourced, so no "
                 "region is assigned):"]
        for name, per in fid["channels"].items():
            lines.append(f"  {name:<7s}" + "".join(
                f"  {m.replace('_', '-')} {v['gain']:.3g} {v['phase_distortion_deg']:+.1f} deg"
                for m, v in per.items()))
        parts.append("\n".join(lines))
    return "\n\n".join(parts)


def plot_paths(directory: str, tests) -> dict[int, str]:
    """DIR/omct-test-N.png for each test."""
    return {n: str(Path(directory) / f"omct-test-{n}.png") for n in tests}


def bode_plots(result: OmctResult, paths: dict[int, str], write=None) -> None:
    """A Bode plot per test (``kss747.plots.plot_bode``): the four models, the analytic
    as-written response at 20 Hz and the report's continuous transfer functions; each file
    by ``write(path, data)`` if given (a command's ``OutputSet.write``)."""
    w = np.array(result.frequencies)
    for n, path in paths.items():
        t = TESTS[n]
        curves = {m: r.h for m, r in result.responses[n].items()}
        curves["prediction"] = prediction(t, DENSE)
        curves["continuous"] = prediction(t, DENSE, "continuous")
        plots.plot_bode(path, w, curves, f"OMCT test {n}: {t.name} ({t.describe('input')} -> "
                        f"{t.describe('output')})", _gain_unit(t), DENSE, write=write)

