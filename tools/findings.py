"""Print the measurements of docs/DEVIATIONS.md "Three findings" (``kss747.findings``) and,
with ``--plot``, draw docs/compare-washout-stop.png (``kss747 compare``'s emulator vs
as-programmed panels of an hour of aileron-step: where they part at the washout's stop).

    python tools/findings.py [--plot]        (about 10 s; --plot: about 4 min more)
"""
import sys

from kss747 import catalog, compare, compare_report, findings


def main() -> None:
    print("lateral cue of aileron-step over 1-6 s (mean, min m/s^2):")
    for label, (mean, low) in findings.lateral_cue().items():
        print(f"  {label:42s} {mean:+.3f} {low:+.3f}")
    print("washout stop after an hour of aileron-step:")
    for key, value in findings.dead_zone().items():
        print(f"  {key:28s} {value:.4g}")
    print("return-to-ground:")
    for key, value in findings.return_to_ground_attitudes().items():
        print(f"  {key:32s} {value:+.4g}")
    if "--plot" in sys.argv:
        c = compare.compare_scenario(catalog.get("aileron-step"), 3600.0)
        compare_report.plot_comparison(c, "docs/compare-washout-stop.png",
                                       symbols=["MPITCHSM", "MROLLSM", "MPITCHC", "MROLLC"])
        print("written docs/compare-washout-stop.png")


if __name__ == "__main__":
    main()
