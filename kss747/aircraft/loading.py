"""Weight, c.g. and inertia of the flown 747: a 1970s 747-200B's loadings on JSBSim's B747.

JSBSim's ``aircraft/B747`` flies at its file's 551,098 lb (523,816 lb "empty" plus 27,282 lb of
fuel; its tanks hold at most 54,564 lb) and has no point masses, and ``inertia/empty-weight-lbs``
takes no new value at run time. Our variant ``B747-kss`` (``kss747/aircraft/data``, written by
``kss747.aircraft.variant``) adds two ballast point masses whose weights each scenario sets
before the initial condition (``inertia/pointmass-weight-lbs[i]``), and rebases the file's
inertia for them:

- Weights (public figures): the 747-100 took off at up to 735,000-750,000 lb and the 747-200B
  at up to 775,000-833,000 lb (later certifications), operating empty about 384,000 lb
  (allaboutweigh.com "How much does a Boeing 747 weigh"; antlersps.com "Boeing 747:
  understanding its empty and loaded weight"); the maximum landing weight of the 747-100/200 is
  564,000 lb, the weight of the landing case of Heffley & Jewell, "Aircraft handling qualities
  data", NASA CR-2144, 1972 (the 747 data of Etkin & Reid's Appendix E, heli-air.net "Data for
  the Boeing 747-100": its landing case is lighter because less fuel is aboard).
- Inertia: the B747 file's own inertia (Ixx 1.82e7, Iyy 3.31e7, Izz 4.97e7, Ixz 9.7e5 slug ft^2)
  is Heffley & Jewell's at their cruise weight ``HJ_WEIGHT_LB`` = 636,636 lb, though the file
  flies at 551,098 lb. What differs between a 747's loadings is mostly fuel, in the wings near
  the c.g. lengthwise but spread spanwise: it adds roll and yaw inertia and little pitch
  inertia. So the ballast is a lateral pair at y = +-k_x (Heffley & Jewell's roll radius of
  gyration, 30.3 ft) and the base inertia is the file's less that pair's share at 636,636 lb:
  Ixx is Heffley & Jewell's scaled by W / 636,636 at every weight, Iyy theirs at every weight,
  Izz theirs plus the pair's (W - 636,636 lb) k_x^2, Ixz the file's. The c.g. stays at the
  file's (x 1327, y 0, z -24 in). (Holding the radii of gyration in pitch too, Iyy 11 % lower
  at the landing weight, let the nose wheel fall onto the runway at 1 rad/s^2, which wraps the
  program's pitch-acceleration sum SPITCHDD.)
"""
from __future__ import annotations

import math
from dataclasses import dataclass

FILE_WEIGHT_LB = 551_098.0
"""lb: JSBSim's B747 as its file loads it (523,816 lb empty + 5 tanks x 5,456.4 lb)."""
HJ_WEIGHT_LB = 636_636.0
"""lb: the weight at which the B747 file's inertia is Heffley & Jewell's (NASA CR-2144)."""
HJ_INERTIA = {"ixx": 1.82e7, "iyy": 3.31e7, "izz": 4.97e7, "ixz": -9.7e5}
"""slug ft^2: the B747 file's inertia, Heffley & Jewell's at ``HJ_WEIGHT_LB`` (Ixz as the file
writes it, with ``negated_crossproduct_inertia``)."""
CG_IN = (1327.0, 0.0, -24.0)
"""in: the file's c.g. (structural frame: x aft, y right, z up)."""
G_FTS2 = 32.17405
"""ft/s^2: lb -> slug (JSBSim's conversion)."""
BALLAST = ("ballast-left", "ballast-right")
"""The variant's point masses, in file order (``inertia/pointmass-weight-lbs[i]``)."""


def _radius_ft(axis: str) -> float:
    """ft: Heffley & Jewell's radius of gyration about ``axis``."""
    return math.sqrt(HJ_INERTIA[axis] / (HJ_WEIGHT_LB / G_FTS2))


def ballast_locations() -> list[tuple[float, float, float]]:
    """in: where each of ``BALLAST`` sits."""
    x, y, z = CG_IN
    a = _radius_ft("ixx") * 12.0
    return [(x, y - a, z), (x, y + a, z)]


def inertia(gross_lb: float) -> dict[str, float]:
    """slug ft^2 at ``gross_lb``: Heffley & Jewell's plus the ballast pair's (W - 636,636 lb)
    k_x^2 in Ixx and Izz (the tanks, at the c.g., add under 0.1 %; JSBSim's own figure is in
    each history's meta)."""
    extra = (gross_lb - HJ_WEIGHT_LB) / G_FTS2 * _radius_ft("ixx") ** 2
    return {"ixx": HJ_INERTIA["ixx"] + extra, "iyy": HJ_INERTIA["iyy"],
            "izz": HJ_INERTIA["izz"] + extra, "ixz": HJ_INERTIA["ixz"]}


def base_inertia() -> dict[str, float]:
    """slug ft^2: the variant's empty-weight inertia (``inertia`` at the file's weight)."""
    return inertia(FILE_WEIGHT_LB)


@dataclass(frozen=True)
class Loading:
    """A flown scenario's gross weight (lb) and why."""

    gross_lb: float
    why: str

    def ballast(self) -> list[float]:
        """lb on each of ``BALLAST``: the weight above the file's, half on each."""
        extra = self.gross_lb - FILE_WEIGHT_LB
        if extra < 0:
            raise ValueError(f"{self.gross_lb} lb is below the model's {FILE_WEIGHT_LB} lb")
        return [extra / 2.0] * 2


TAKEOFF = Loading(750_000.0, "a 747-100's 735,000-750,000 lb maximum take-off weight, "
                  "a 747-200B below its 775,000 lb")
CRUISE = Loading(HJ_WEIGHT_LB, "Heffley & Jewell's cruise weight, whose inertia the file holds")
LANDING = Loading(564_000.0, "the 747-100/200 maximum landing weight")
