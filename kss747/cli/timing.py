"""``kss747 timing``: modelled CPU time beside Tables 3 and 4."""
from __future__ import annotations

import json

import click

from kss747 import catalog, harness, timing_listing, timing_text
from kss747 import timing_report as tr
from kss747.cli.common import (
    configured,
    echo_for,
    flies_a_scenario,
    note_written,
    outputs,
)
from kss747.frame import FRAME_S
from kss747.scenarios import MAX_SECONDS, check_seconds
from sigma2.options import Real
from sigma2.timing import DEFAULT_TIMING


@click.command("timing")
@click.option("--scenario", default="takeoff", show_default=True,
              help="Scenario to fly (a catalog name or a scenario file).")
@click.option("--seconds", type=Real(16 * FRAME_S, MAX_SECONDS, "s"), default=60.0,
              show_default=True, help="Flight time in seconds, a whole number of 50 ms "
                                      "frames (at least the 16 frames of the 16 bands).")
@click.option("--json", "as_json", is_flag=True,
              help="Print everything as JSON: per frame and program instructions, cycles and "
                   "microseconds, the bands, the class breakdown, the model's parameters.")
@click.option("--listing", "listing_path", type=click.Path(dir_okay=False),
              help="Write the per-source-line profile (the listings of MAINMN1, MAINMN2, LOOKY "
                   "and EXEC with executions and us per frame per line) to FILE.")
@flies_a_scenario
def timing_cmd(ctx: click.Context, scenario: str, seconds: float, as_json: bool,
               listing_path: str | None, params: tuple[str, ...]) -> None:
    """Modelled CPU time of every frame per program beside the report's Tables 3 and 4."""
    check_seconds(seconds)
    chosen = configured(ctx, catalog.get(scenario), params)
    with outputs({"--listing": listing_path}, catalog.scenario_files([scenario])) as files:
        flight = harness.fly(chosen, seconds, profile=True)
        report = tr.from_flight(flight, DEFAULT_TIMING)
        if listing_path:
            image = harness.build_image()
            files.write(listing_path, timing_listing.program_listings(
                image.sources, image.sections, flight.profile, DEFAULT_TIMING, flight.frames))
        if as_json:
            echo_for(files)(json.dumps(timing_text.to_json(report, {"seconds": seconds}), indent=1))
        else:
            echo_for(files)(timing_text.format_text(report), nl=False)
        files.commit()
    note_written(listing_path, what="per-line profile written to")
