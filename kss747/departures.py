"""The departures of the program from the report and their effect on the six commands
(``kss747 compare --departures``, docs/DEVIATIONS.md), and the wrap a user trips over
(``wrap_demo``)."""
from __future__ import annotations

import dataclasses
from typing import Mapping

import numpy as np

from kss747 import catalog, dec_constants, harness, variables, washout
from kss747 import reference as ref
from kss747.compare import (
    ScenarioComparison,
    compare_words,
    scenario_words,
    word_lsb,
    written_inputs,
)
from kss747.compare_report import DEFAULT_SECONDS
from kss747.scenarios import Scenario


def program_choices(constants: Mapping[str, float]):
    """The program's departures from the report as ``washout.Choices``, every coefficient from
    the constants it multiplies by and the scales of the words it combines (kss747.variables):
    an SI coefficient is S_out / S_in * (constant word * 2**(SALD - 1))."""
    s = {n: word_lsb(n) * 32768 for n in ("BXDD", "BPITCHM", "BPITCHDD", "UBCD", "BROLLDD",
                                          "VBCD", "BYDD", "BROLLM", "MXDD", "MPITCHM", "MYDD",
                                          "MROLLM")}
    tilt = washout.filter_parameters()
    k = constants
    return washout.Choices(
        g_x=s["BXDD"] / s["BPITCHM"],                                   # P1 483: + BPITCHM
        g_pitch_tilt=s["UBCD"] / (s["BPITCHDD"] * tilt["theta_lp"]["tau"] ** 2 * k["KP13"] / 2),
        g_roll_tilt=s["VBCD"] / (s["BROLLDD"] * tilt["phi_lp"]["tau"] ** 2 * k["KR13"] / 2),
        g_y=s["BYDD"] * k["KR28"] * 2,                                  # P1 584-585: SALD 2
        phi_lp_gain=s["BYDD"] / s["BROLLM"] * k["KR12"],                # P1 588-589: SALD 1
        x_error_gain=s["MXDD"] / s["MPITCHM"] * k["KX1"] / 2,           # P1 300-303
        y_error_gain=s["MYDD"] / s["MROLLM"] * k["KY1"] / 2,            # P1 307-310
        roll_hp_share=word_lsb("SROLLDD") / word_lsb("MROLLDD"),            # P2 47-63
        zb_in_xy=False,                                                 # P2 367-427
        hold_frames=1 - int(k[dec_constants.HOLD_WORD]),                          # P1 141-155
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

    image = harness.build_image()
    k = dec_constants.program_constants(image.memory, image.symbols)
    k2 = dec_constants.table2_constants(image.memory, image.symbols)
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
        report = washout.run_as_written(si, flags)
        for key, _, fields in DEPARTURES:
            one = dataclasses.replace(washout.REPORT,
                                      **{f: getattr(every, f) for f in fields})
            note(key, name, washout.run_as_written(si, flags, one), report)
        p1, p2 = (ref.run_as_programmed(words, c) for c in (k, k2))
        si1, si2 = ({c: p.si(c) for c in COMMANDS} for p in (p1, p2))
        note("order", name, si2, washout.run_as_written(si, flags, every))
        note("constants", name, si1, si2)
        note("total", name, si1, report)
    return out


def departures_markdown(effects: Mapping[str, dict[str, tuple]]) -> str:
    """The departures table of docs/DEVIATIONS.md: max effect per command (scenario)."""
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
