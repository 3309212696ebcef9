"""The figures of docs/scenarios.md#the-aircraft-kss747aircraft: the ranges table and the flown
scenarios table.

    python tools/flown_figures.py     (each scenario flown afresh, no cache)
"""
import numpy as np

from kss747.aircraft import SECONDS, flown
from kss747.aircraft.model import KT

D = 180 / np.pi
ORDER = ("takeoff", "roll", "turn", "touchdown", "turbulence")


def main() -> None:
    h = {n: flown.fly_fresh(n, s) for n, s in SECONDS.items()}
    for sym in h["roll"].si:
        print(sym, *(f"{np.abs(h[n].si[sym]).max():.3g}" for n in ORDER))
    t = h["takeoff"]
    a, og = t.aircraft, t.discretes["on_ground"]
    k = np.flatnonzero(np.diff(og.astype(int)))[0] + 1
    roll = (t.t > 5) & (t.t < 30)
    print(f"takeoff: theta0 {a['theta'][0] * D:.2f} deg; ground roll F/W max "
          f"{t.si['MFXWB'][og].max():.3f} g, mean 5-30 s {t.si['MFXWB'][roll].mean():.3f} g; "
          f"rotation at {t.t[np.argmax(a['vcas'] > 150 * KT)]:.2f} s; lift-off {t.t[k]:.2f} s "
          f"at {a['vcas'][k] / KT:.1f} kt; at {t.t[-1]:.0f} s: {a['h_agl'][-1]:.0f} m, "
          f"{a['theta'][-1] * D:.1f} deg, {a['hdot'][-1]:.1f} m/s; {a['weight_lb'][0]:.0f} lb")
    r = h["roll"]
    a, tt = r.aircraft, r.t
    steady = a["p"][(tt >= 4) & (tt < 6)]
    k = np.flatnonzero((tt >= 2) & (a["p"] > 0.9 * steady.mean()))[0]
    print(f"roll: trimmed {r.meta['trimmed']}; p {steady.min() * D:.2f}-{steady.max() * D:.2f} "
          f"deg/s, 90 % {tt[k] - 2:.2f} s after the step; bank peak {a['phi'].max() * D:.1f}, "
          f"{a['phi'][-1] * D:.1f} deg at the end")
    u = h["turn"]
    a, held = u.aircraft, u.t >= 15
    print(f"turn: phi from 15 s {a['phi'][held].min() * D:.1f}-{a['phi'][held].max() * D:.1f} "
          f"deg; |beta| < {np.abs(a['beta']).max() * D:.2f} deg")
    d = h["touchdown"]
    a = d.aircraft
    k = int(np.argmax(d.discretes["on_ground"]))
    rest = np.flatnonzero(d.discretes["ground_speed_zero"])[0]
    print(f"touchdown: trimmed {d.meta['trimmed']}; touchdown {d.t[k]:.2f} s, sink "
          f"{-a['hdot'][k - 1]:.2f} m/s, {a['vcas'][k] / KT:.0f} kt, pitch {a['theta'][k] * D:.1f}"
          f" deg, {a['weight_lb'][k]:.0f} lb; at rest {d.t[rest]:.2f} s")
    b = h["turbulence"]
    a = b.aircraft
    rms = [np.sqrt(np.mean(b.si[s] ** 2)) for s in ("UBD", "VBDM", "WBD")]
    print(f"turbulence: RMS UBD {rms[0]:.3f}, VBDM {rms[1]:.3f}, WBD {rms[2]:.3f} m/s^2; "
          f"throttle std {a['throttle'].std():.4f}; theta {a['theta'].min() * D:.1f}.."
          f"{a['theta'].max() * D:.1f} deg; |phi| < {np.abs(a['phi']).max() * D:.1f} deg; "
          f"{a['vcas'].min() / KT:.0f}..{a['vcas'].max() / KT:.0f} kt")


if __name__ == "__main__":
    main()
