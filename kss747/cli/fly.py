"""``kss747 fly``: the main job flown, its summary."""
from __future__ import annotations

import sys

import click

from kss747 import catalog, flight_plots, harness, plots, scenario_params
from kss747.cli.common import (
    PARAM,
    WINDOW,
    alone,
    configured,
    echo_for,
    fails_cleanly,
    note_written,
    outputs,
    shows_aircraft_progress,
    window,
)
from kss747.cli.summary import format_summary
from kss747.frame import FRAME_S
from kss747.scenarios import MAX_SECONDS, check_seconds, frame_times
from sigma2.options import Real

DEFAULT_SECONDS = 60.0
"""s: the main job's flight time."""


@click.command("fly")
@click.option("--scenario", "scenario_name", default=None, metavar="NAME|FILE",
              help="A named scenario (see --list) or a CSV/NPZ file of SI columns "
                   "[default: the main job's].")
@click.option("--seconds", type=Real(FRAME_S, MAX_SECONDS, "s"), default=None,
              help="Flight time in seconds, a whole number of 50 ms frames [default: 60; a "
                   "scenario file: its whole length].")
@click.option("--out", type=click.Path(dir_okay=False), help="Save the flight (.npz).")
@click.option("--csv", "csv_path", type=click.Path(dir_okay=False), help="Save it as CSV.")
@click.option("--plot", type=click.Path(dir_okay=False),
              help="Draw the flight's figure (format from the suffix, e.g. .png).")
@WINDOW
@click.option("--layout", type=click.Choice(flight_plots.LAYOUTS), default="full",
              show_default=True, help="The plot: every axis, or the report's Fig. 1 (bank, "
                                      "roll rate, roll acceleration) with the roll limits.")
@click.option("--reference", is_flag=True, help="Run the reference interpreter (cpu.py).")
@click.option("--saturate", is_flag=True,
              help="Clip inputs outside their word's range and report the frames "
                   "(default: refuse the run).")
@PARAM
@click.option("--list", "list_only", is_flag=True,
              help="List the scenarios and their parameters and exit (takes no other "
                   "option).")
@click.pass_context
@fails_cleanly
@shows_aircraft_progress
def fly_cmd(ctx: click.Context, scenario_name: str | None, seconds: float | None,
            out: str | None, csv_path: str | None, plot: str | None, span, layout: str,
            reference: bool, saturate: bool, params: tuple[str, ...], list_only: bool) -> None:
    """Fly the main job: MAINMN1 then MAINMN2 (1975) every 50 ms frame on the emulated
    Sigma 2, fed by a scenario, the six commands turned into leg lengths."""
    scenario = catalog.get(catalog.DEFAULT if scenario_name is None else scenario_name)
    if list_only:                                   # (a bad name fails, --list or not)
        alone(ctx, "list_only")
        for name, sc in catalog.scenarios().items():
            click.echo(f"{name:18s} {sc.kind:9s} {sc.description}")
            for line in scenario_params.listing(sc):
                click.echo(f"{'':28s} {line}")
        return
    scenario = configured(ctx, scenario, params)
    if seconds is not None:
        check_seconds(seconds)
    seconds = seconds if seconds is not None else scenario.seconds or DEFAULT_SECONDS
    span = window(ctx, span, plot, seconds)
    if layout != "full" and not plot:
        raise click.UsageError("--layout is the layout of a plot: give --plot too", ctx)
    inputs = catalog.scenario_files([] if scenario_name is None else [scenario_name])
    with outputs({"--out": out, "--csv": csv_path, "--plot": plot}, inputs) as files:
        if plot:
            plots.figure_format(plot)
        flight = _fly_with_progress(harness, scenario, seconds, not reference, saturate)
        if out:
            files.write(out, harness.npz_bytes(flight))
        if csv_path:
            files.write(csv_path, harness.csv_text(flight))
        if plot:
            flight_plots.plot_flight(plot, flight, write=files.write, window=span,
                                     layout=layout)
        echo_for(files)(format_summary(flight))
        files.commit()
    note_written(out, csv_path)
    note_written(plot, what="plot written to")


def _fly_with_progress(harness, scenario, seconds, fast, saturate):
    """``harness.fly`` with a progress bar on stderr when the run will take over a second."""
    frames = len(frame_times(seconds))
    if not harness.shows_progress(frames, fast):
        return harness.fly(scenario, seconds, fast=fast, saturate=saturate)
    with click.progressbar(length=frames, label="flying", file=sys.stderr,
                           show_pos=True) as bar:
        done = [0]

        def advance(frames_done: int) -> None:
            bar.update(frames_done - done[0])
            done[0] = frames_done
        return harness.fly(scenario, seconds, fast=fast, saturate=saturate, progress=advance)
