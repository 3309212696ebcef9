"""``kss747 view``: a saved flight (``kss747 fly --out F.npz``) as one self-contained HTML page.

The page shows the motion base in 3-D (base and platform joints, the six legs coloured by the
stroke they use, the base's and the cab's axes), animated frame by frame (play, pause, scrub,
speed), beside the time histories of aircraft and simulator per axis and of the legs against
their stroke ends, with the limit violations (``platform.check_limits``) marked on every time
line; achieved motion beside the commanded where the file holds it.

``flightfile`` reads and checks the file, ``channels`` says what is shown, ``packing`` packs
the series (every frame, float32), ``page`` assembles the page from ``assets/`` (its template,
style and scripts: package data; nothing is fetched when it is opened).
"""
from __future__ import annotations

from .flightfile import SavedFlight, read_flight
from .page import page_data, page_html

__all__ = ["SavedFlight", "page_data", "page_html", "read_flight"]
