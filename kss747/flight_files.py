"""A flight's columns (``kss747.flight.columns``) as files: ``kss747 fly --out`` (NPZ) and
``--csv`` (``kss747.harness`` re-exports these)."""
from __future__ import annotations

import io
import json

import numpy as np

from kss747.flight import Flight, columns, metadata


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
