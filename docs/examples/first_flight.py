"""A first flight from Python (README "The flight API": In a notebook): fly, read the
summary, draw Fig. 1's layout, take the flight as a table. A notebook cell shows the same
objects (their HTML repr, the Figure).

    python docs/examples/first_flight.py [OUT_DIR]      (writes OUT_DIR/first_flight.png)
"""
import sys
from pathlib import Path

from kss747 import harness


def main(out_dir: str = ".") -> None:
    flight = harness.fly("aileron-step", 12.0)       # the report's Fig. 1 case, 240 frames
    print(flight)                                    # a short summary, at most 20 lines
    fig = flight.plot(window=(0.0, 8.0), layout="fig1")    # a matplotlib Figure, no file
    print("panels:", ", ".join(ax.get_title() for ax in fig.axes[:3]))
    path = Path(out_dir) / "first_flight.png"
    flight.plot(path, window=(0.0, 8.0), layout="fig1")    # the same, written to exactly path
    df = flight.to_dataframe()                       # pandas: pip install 'sigma2-kss747[pandas]'
    bank = df[["phi", "MROLLC", "achieved_phi"]]
    print(f"{len(df)} frames x {len(df.columns)} columns; bank in {df.attrs['units']['MROLLC']}:")
    print(bank.abs().max().to_string())
    print(f"written {path}")


if __name__ == "__main__":
    main(*sys.argv[1:2])
