"""A flight as columns with units: ``kss747 fly --out`` (NPZ) and ``--csv``
(``kss747.harness`` re-exports these)."""
from __future__ import annotations

import io
import json

import numpy as np

from kss747 import checks
from kss747 import variables as V
from kss747.flight import Flight
from kss747.frame import FRAME_S
from sigma2.timing import DEFAULT_TIMING


def columns(flight: Flight) -> dict[str, tuple[str, np.ndarray]]:
    """Every saved column, name -> (unit, float64[F]): ``t``; the scenario's inputs as
    ``in_<SYMBOL>`` (SI, before quantisation); the discretes (0/1); every output and state by
    symbol (SI, from the recorded words); the legs ``leg1``..``leg6`` (m, the float transform
    of the commands); what the base achieves (``Achieved.columns``)."""
    checks.instance(flight, Flight, "flight")
    out = {"t": ("s", flight.t)}
    for s, x in flight.inputs_si.items():
        out[f"in_{s}"] = (V.variable(s).unit, np.asarray(x, float))
    for name, x in flight.discretes.items():
        out[name] = ("1", x.astype(float))
    for s in V.RECORDED:
        out[s] = (V.variable(s).unit, flight.si[s])
    for i in range(6):
        out[f"leg{i + 1}"] = ("m", flight.legs[:, i])
    return out | flight.achieved.columns()


def metadata(flight: Flight) -> dict:
    """The run as plain JSON data: scenario and its meta, interpreter, units, scales,
    saturated frames, timing model."""
    checks.instance(flight, Flight, "flight")
    return {
        "program": "KSS B-747 main motion simulation (MAINMN1 + MAINMN2, 1975) on sigma2",
        "scenario": flight.scenario,
        "scenario_meta": {k: _plain(v) for k, v in flight.meta.items()},
        "frames": flight.frames, "frame_s": FRAME_S, "interpreter": flight.interpreter,
        "units": {name: unit for name, (unit, _) in columns(flight).items()},
        "scales": {s: V.variable(s).scale for s in (*V.INPUTS, *V.RECORDED)},
        "saturated_frames": {s: f.tolist() for s, f in flight.saturated_frames().items()},
        "timing_model": DEFAULT_TIMING.describe(),
    }


def _plain(value):
    if isinstance(value, np.generic):
        return value.item()
    plain = (str, int, float, bool, type(None), list, dict)
    return value if isinstance(value, plain) else str(value)


def npz_bytes(flight: Flight) -> bytes:
    """The flight as an NPZ archive: every ``columns`` entry, the raw recorded words as
    ``words_<SYMBOL>`` (uint16), ``input_addresses`` / ``input_words`` (what was written before
    each frame) and ``meta`` (a JSON string, ``metadata``)."""
    arrays = {name: x for name, (_, x) in columns(flight).items()}
    arrays.update({f"words_{s}": w for s, w in flight.words.items()})
    arrays["input_addresses"], arrays["input_words"] = flight.input_words
    arrays["meta"] = np.array(json.dumps(metadata(flight)))
    buffer = io.BytesIO()
    np.savez_compressed(buffer, **arrays)
    return buffer.getvalue()


def csv_text(flight: Flight) -> str:
    """The flight as CSV: a ``# kss747 fly`` line with ``metadata`` as JSON, a ``# units`` line,
    the header of ``columns`` names, one row per frame (floats written exactly, repr)."""
    cols = columns(flight)
    lines = ["# kss747 fly " + json.dumps(metadata(flight)),
             "# units," + ",".join(unit for unit, _ in cols.values()), ",".join(cols)]
    table = np.stack([x for _, x in cols.values()], axis=1)
    lines += [",".join(map(repr, row.tolist())) for row in table]
    return "\n".join(lines) + "\n"
