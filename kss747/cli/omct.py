"""``kss747 omct``: the Objective Motion Cueing Test."""
from __future__ import annotations

import json
from pathlib import Path

import click

from kss747 import omct, omct_report
from kss747.cli.common import echo_for, fails_cleanly, note_written, outputs
from sigma2.options import Count, Real


@click.command("omct")
@click.option("--test", "tests", type=Count(1, 10), multiple=True, metavar="N",
              help="Run test N only (1-10; repeat for several) [default: all ten].")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object instead of tables.")
@click.option("--plot", "plot_dir", type=click.Path(file_okay=False),
              help="Write a Bode plot per test to DIR/omct-test-N.png.")
@click.option("--scale", type=Real(0.01, 2.0), default=1.0, show_default=True,
              help="Multiply every input amplitude by this (quantisation shows at small "
                   "amplitudes).")
@fails_cleanly
def omct_cmd(tests: tuple[int, ...], as_json: bool, plot_dir: str | None, scale: float) -> None:
    """The Objective Motion Cueing Test (ICAO 9625): ten frequency responses from the aircraft
    at the pilot reference point to the cab, emulated, as-programmed and as-written."""
    numbers = omct.check_tests(tests or omct.TESTS)
    paths = {}
    if plot_dir:
        if not Path(plot_dir).is_dir():
            raise click.ClickException(f"{plot_dir}: no such directory (for --plot)")
        paths = omct_report.plot_paths(plot_dir, numbers)
    with outputs({f"--plot (test {n})": path for n, path in paths.items()}) as files:
        result = omct.measure_responses(numbers, scale)
        omct_report.bode_plots(result, paths, write=files.write)
        say = echo_for(files)
        say(json.dumps(omct_report.omct_json(result), indent=1) if as_json
            else omct_report.omct_text(result))
        files.commit()
    note_written(*paths.values(), what="plot written to")
