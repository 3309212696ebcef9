"""What a lower JSBSim rate would change: every flown scenario at 120 Hz and at 20 x N Hz.

    python tools/bench/aircraft_rate.py [--steps 3] [--names takeoff,touchdown]

Flies each scenario's 120 Hz record (``flown.fly_raw``) twice, at the model's 120 Hz and with
``model.DT`` = 1/(20 N) s and N steps a frame (the sampling rule unchanged: frame means of the
N steps), and compares the 20 Hz histories: per program input and aircraft cue the RMS and
peak of the 120 Hz flight, the RMS and peak of the difference, and the lower rate's own peak;
and the ground phases (the times on_ground changes, the first frame at rest). A study tool:
the product flies at 120 Hz (docs/scenarios.md#aircraft-speed).
"""
from __future__ import annotations

import argparse

import numpy as np

from kss747.aircraft import SECONDS, flown, model, recorder
from kss747.aircraft.sampling import history
from kss747.scenarios import History

SHOWN = ("UBD", "VBDM", "WBD", "VPR", "VHR", "VRR", "VPRD", "VHRD", "VRRD", "VSNPB",
         "VSNRB", "fx_station", "fy_station", "fz_station")


def fly_at(steps: int, name: str) -> History:
    """Scenario ``name`` flown at 20 x ``steps`` Hz (the module constants set for the flight)."""
    saved = model.DT, model.STEPS_PER_FRAME, recorder.STEPS_PER_FRAME
    model.DT, model.STEPS_PER_FRAME, recorder.STEPS_PER_FRAME = 1 / (20 * steps), steps, steps
    try:
        raw, meta = flown.fly_raw(name, SECONDS[name])
        return history(raw.frames(), meta)
    finally:
        model.DT, model.STEPS_PER_FRAME, recorder.STEPS_PER_FRAME = saved


def phases(h: History) -> str:
    ground = h.discretes["on_ground"]
    changes = np.flatnonzero(np.diff(ground.astype(int))) + 1
    rest = np.flatnonzero(h.discretes["ground_speed_zero"] & (h.t > 0))
    return (f"ground changes at {[round(float(h.t[i]), 2) for i in changes]} s, at rest from "
            f"{round(float(h.t[rest[0]]), 2) if len(rest) else '-'} s")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=3, help="model steps per 50 ms frame")
    ap.add_argument("--names", default=",".join(SECONDS))
    args = ap.parse_args()
    rate = 20 * args.steps
    for name in args.names.split(","):
        a, b = fly_at(recorder.STEPS_PER_FRAME, name), fly_at(args.steps, name)
        print(f"{name}: 120 Hz {phases(a)}; {rate} Hz {phases(b)}")
        print(f"  {'':11s} {'rms':>10s} {'d rms':>10s} {'d/rms':>7s} {'peak':>10s} "
              f"{'d peak':>10s} {f'peak@{rate}':>10s}")
        for k in SHOWN:
            x = a.si[k] if k in a.si else a.aircraft[k]
            y = b.si[k] if k in b.si else b.aircraft[k]
            rms, d = np.sqrt(np.mean(x ** 2)), y - x
            d_rms = np.sqrt(np.mean(d ** 2))
            print(f"  {k:11s} {rms:10.4g} {d_rms:10.3g} {d_rms / rms:7.1%} "
                  f"{np.max(np.abs(x)):10.4g} {np.max(np.abs(d)):10.3g} "
                  f"{np.max(np.abs(y)):10.4g}", flush=True)


if __name__ == "__main__":
    main()
