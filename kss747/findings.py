"""Three measured findings (docs/DEVIATIONS.md#findings), each from the three models.

- ``lateral_cue``: the wrong-way lateral cue of ``aileron-step`` (the cab's specific force y,
  ``harness.cab_specific_force``, over 1-6 s, while the aircraft rolls): the program (emulator),
  the report's equations as written (``washout``), and the as-written model with one program
  choice at a time (KY1, KR12, the half-scale roll cue) or without the +g phi_hp compensation;
  and the as-written cue split into the cab's tilt (gravity through the simulator angles) and
  its translation (MYMDD: the washed-out lateral acceleration, compensation included).
- ``dead_zone``: the rotational washout theta_m' = theta_i' - theta_m / 200 s (MPITCHMD =
  MPITCHSD - KP24 MPITCHSM, Part 2 lines 220-226; roll: MROLLMD, KR23, lines 260-266) computes
  KP24 MPITCHSM with MUL, whose high half is floored: below 2^15 / w(KP24) words of MPITCHSM
  the product is 0 and a positive angle stops washing out (a negative one gets one LSB of rate
  more, -1, and washes through zero onto the positive stop). After an hour of aileron-step the
  emulator's pitch and roll angles, and so MPITCHC and MROLLC, sit on that stop; the float
  model washes them to 0.
- ``return_to_ground_attitudes``: the button (Part 2 lines 142-156) clears the Euler rates and
  angles (MPITCHMD.., MPITCHSD.., MPITCHSM/L..) and holds them at zero while pressed, but not the
  body-axis filters (MPITCHM, MROLLM: the high-passed angles; BPITCHM, BROLLM: the tilts). After
  the release those filters wash their stored angles out through the body rates SPITCHDM,
  SROLLDM, which the Euler loop integrates again: the cab takes up the opposite attitude with
  the aircraft at rest, which the 200 s rotational washout then removes (one LSB faster in the
  emulator for a negative angle: ``dead_zone``'s floor).
"""
from __future__ import annotations

import dataclasses

import numpy as np

from kss747 import catalog, compare, dec_constants, departures, harness, washout
from kss747 import reference as ref
from kss747 import variables as V
from kss747.frame import FRAME_S

DEG = 180 / np.pi
ROLL_WINDOW = (1.0, 6.0)
"""s: aileron-step's roll (aileron from 1 s, neutral at 6 s)."""


def _cue(si, window) -> tuple[float, float]:
    fy = harness.cab_specific_force(si)[:, 1]
    t = np.arange(len(fy)) * FRAME_S
    w = (t >= window[0] - 1e-9) & (t <= window[1] + 1e-9)
    return float(fy[w].mean()), float(fy[w].min())


def lateral_cue(seconds: float = 60.0) -> dict[str, tuple[float, float]]:
    """(mean, min) m/s^2 of the cab's lateral specific force over ``ROLL_WINDOW`` per model."""
    words = compare.scenario_words(catalog.get("aileron-step"), seconds)
    si, flags = compare.written_inputs(words)
    image = harness.build_image()
    every = departures.program_choices(dec_constants.table2_constants(image.memory, image.symbols))
    written = washout.run_as_written(si, flags)
    out = {"program (emulator)": _cue(harness.fly("aileron-step", seconds).si, ROLL_WINDOW),
           "as written": _cue(written, ROLL_WINDOW)}
    for label, field, value in (("as written, KY1 alone", "y_error_gain", None),
                                ("as written, KR12 alone", "phi_lp_gain", None),
                                ("as written, half-scale roll cue alone", "roll_hp_share", None),
                                ("as written, every program choice", None, None),
                                ("as written, no +g phi_hp compensation", "y_error_gain", 0.0)):
        if field is None:
            choices = every
        else:
            v = getattr(every, field) if value is None else value
            choices = dataclasses.replace(washout.REPORT, **{field: v})
        out[label] = _cue(washout.run_as_written(si, flags, choices), ROLL_WINDOW)
    still = dict(written, MXMDD=np.zeros_like(written["MXMDD"]),
                 MYMDD=np.zeros_like(written["MYMDD"]), MZMDD=np.zeros_like(written["MZMDD"]))
    out["as written: the tilt alone"] = _cue(still, ROLL_WINDOW)
    tilt, whole = (harness.cab_specific_force(x)[:, 1] for x in (still, written))
    t = np.arange(len(tilt)) * FRAME_S
    w = (t >= ROLL_WINDOW[0]) & (t <= ROLL_WINDOW[1])
    shift = whole - tilt
    out["as written: the translation alone"] = (float(shift[w].mean()), float(shift[w].min()))
    return out


def dead_zone_words(constant: str = "KP24") -> int:
    """The largest positive angle word whose washout product is 0: MUL leaves in E the high half
    of the 32-bit product, 0 while angle word x constant word < 2^16."""
    image = harness.build_image()
    k = dec_constants.program_constants(image.memory, image.symbols)
    word = round(k[constant] * V.WORD_STEPS)
    return (2 * V.WORD_STEPS - 1) // word


def dead_zone(seconds: float = 3600.0) -> dict[str, float]:
    """After ``seconds`` of aileron-step: the stop (deg), the emulator's and the as-written
    model's pitch and roll angles and commands (deg), and from when the emulator's angle words
    stay on the stop (s)."""
    words = dead_zone_words()
    f = harness.fly("aileron-step", seconds)
    inputs = compare.scenario_words(catalog.get("aileron-step"), seconds)
    w = washout.run_as_written(*compare.written_inputs(inputs))
    out = {"stop_words": float(words), "stop_deg": words * V.VARIABLES["MPITCHSM"].lsb * DEG}
    for name in ("MPITCHSM", "MROLLSM", "MPITCHC", "MROLLC"):
        out[f"{name}_emulator_deg"] = float(f.si[name][-1] * DEG)
        out[f"{name}_written_deg"] = float(w[name][-1] * DEG)
    for name in ("MPITCHSM", "MROLLSM"):
        x = np.round(f.si[name] / V.VARIABLES[name].lsb).astype(int)
        moving = np.flatnonzero(x != x[-1])
        out[f"{name}_end_words"] = float(x[-1])
        out[f"{name}_stopped_from_s"] = float((moving[-1] + 1) * FRAME_S if len(moving) else 0)
    return out


RTG_STATES = ("MPITCHSM", "MROLLSM", "MPITCHM", "MROLLM", "BPITCHM", "BROLLM")


def return_to_ground_attitudes(seconds: float = 120.0, at: float = 60.0) -> dict[str, float]:
    """return-to-ground: at the button's release the Euler angles and the body filters' angles
    (deg); the cab's pitch and roll command at ``at`` s and at the end per model (deg)."""
    name = "return-to-ground"
    h = catalog.get(name).history(seconds)
    release = int(np.flatnonzero(h.discretes["return_to_ground"])[-1]) + 1
    f = harness.fly(name, seconds)
    words = compare.scenario_words(catalog.get(name), seconds)
    image = harness.build_image()
    p = ref.run_as_programmed(words, dec_constants.program_constants(image.memory, image.symbols))
    w = washout.run_as_written(*compare.written_inputs(words))
    k = int(round(at / FRAME_S))
    out = {"release_s": release * FRAME_S}
    out.update({f"{s}_at_release_deg": float(f.si[s][release] * DEG) for s in RTG_STATES})
    for c in ("MPITCHC", "MROLLC"):
        for label, x in (("emulator", f.si[c]), ("float", p.si(c)), ("written", w[c])):
            out[f"{c}_{label}_at_{at:g}s_deg"] = float(x[k] * DEG)
            out[f"{c}_{label}_end_deg"] = float(x[-1] * DEG)
    return out
