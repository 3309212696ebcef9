"""Draw docs/fig1-vrrd-scale.png (``kss747.fig1.plot``) and print the agreement per scale.

    python tools/fig1_vrrd.py [PATH]
"""
import sys

from kss747 import fig1

if __name__ == "__main__":
    path = sys.argv[1] if len(sys.argv) > 1 else "docs/fig1-vrrd-scale.png"
    for scale, a in fig1.plot(path).items():
        print(f"VRRD at {scale:g} rad/s^2: SROLLDD / p dot slope {a['slope']:.3f}, "
              f"correlation {a['correlation']:.3f}")
    print(f"written {path}")
