"""Print MOTOUT's accuracy on every named scenario (60 s each): the emulated actuator words
against the float64 transform of the same commands (``kss747.motout_accuracy``), measured
maximum and derived bound, in word steps (2**-15 m) and mm, and the bound over the stroke.

    python tools/motout_accuracy.py
"""
from __future__ import annotations

import numpy as np

from kss747 import catalog, compare, harness, motout
from kss747 import motout_accuracy as A
from kss747 import variables as V


def main() -> None:
    looky = compare.looky_error_lsb()
    print(f"LOOKY's error against the exact sine and cosine: {looky:.3f} steps")
    print("| scenario | transformed: max | bound | limited: max | bound | frames limited |")
    print("|---|---|---|---|---|---|")
    for name in catalog.scenario_names():
        f = harness.fly(name, 60.0)
        block = np.stack([f.words[s] for s in V.MOTION_BLOCK], axis=1)
        legs = [np.stack([V.signed_words(f.words[n]) for n in names], axis=1)
                for names in (motout.LEGS, motout.RAW_LEGS)]
        acc = A.measure(block, *legs, looky_lsb=looky)
        s = acc.summary()
        cells = [f"{s[k]['steps']:.1f} ({s[k]['mm']:.3f} mm)"
                 for k in ("transformed", "transform_bound", "limited", "limited_bound")]
        print(f"| `{name}` | " + " | ".join(cells) + f" | {s['limited_frames']} |")
    steps, poses = A.stroke_bound(looky)
    print(f"bound over {poses} random poses in the stroke: {steps:.1f} steps "
          f"({steps * A.LSB * 1e3:.3f} mm)")


if __name__ == "__main__":
    main()
