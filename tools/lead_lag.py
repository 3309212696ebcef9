"""Print Section 12 checked (``kss747.lead_lag``): per named scenario (60 s) and pose axis,
over the linear frames, how closely the achieved motion follows the uncompensated x_m (half a
frame late), the derived tolerance, and the fitted gain and delay, with and without the lead
terms (mm and mrad; axes whose x_m varies less than 1 mm or 0.1 mrad are left out).

    python tools/lead_lag.py
"""
from __future__ import annotations

from kss747 import catalog, compare, harness
from kss747 import lead_lag as LL


def main() -> None:
    looky = compare.looky_error_lsb()
    sup_f, sup_g = LL.sup_gains()
    print(f"sup|F| = {sup_f:.5f} s^2, sup|G| = {sup_g:.4f}")
    print("| scenario | axis | x_m RMS | error RMS | tolerance | without lead | command - x_ref "
          "| gain, delay | without lead: gain, delay |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name in catalog.scenario_names():
        flight = harness.fly(name, 60.0)
        linear = int(LL.linear_frames(flight.achieved.limits, flight.discretes["freeze"]).sum())
        for axis, r in LL.check_against_theory(flight, looky).items():
            unit = 1e3
            if r.signal < (1e-3 if axis in "xyz" else 1e-4):
                continue
            print(f"| `{name}` ({linear} frames) | {axis} | {r.signal * unit:.1f} | "
                  f"{r.error * unit:.3f} | {r.tolerance * unit:.3f} | {r.lag_error * unit:.2f} | "
                  f"{r.command_error * unit:.2f} | {r.gain:.3f}, {r.delay * 1e3:.1f} ms | "
                  f"{r.lag_gain:.3f}, {r.lag_delay * 1e3:.1f} ms |")


if __name__ == "__main__":
    main()
