"""``kss747 audit``: the fixed-point audit of a flight (``kss747.audit``)."""
from __future__ import annotations

import json

import click

from kss747 import audit, catalog, harness
from kss747.audit import report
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


@click.command("audit")
@click.option("--scenario", default="takeoff", show_default=True, metavar="NAME|FILE",
              help="Scenario to fly (a catalog name or a scenario file).")
@click.option("--seconds", type=Real(FRAME_S, MAX_SECONDS, "s"), default=60.0,
              show_default=True, help="Flight time in seconds, a whole number of 50 ms frames.")
@click.option("--json", "as_json", is_flag=True,
              help="Print one JSON object: every variable's headroom and quantisation error, "
                   "every address that set OV.")
@click.option("--listing", "listing_path", type=click.Path(dir_okay=False),
              help="Write the listings of MAINMN1, MAINMN2, LOOKY, EXEC and MOTOUT annotated "
                   "per line (OV count and kind, headroom of the word stored) to FILE.")
@flies_a_scenario
def audit_cmd(ctx: click.Context, scenario: str, seconds: float, as_json: bool,
              listing_path: str | None, params: tuple[str, ...]) -> None:
    """The fixed-point audit of a flight: headroom of every variable, overflow and carry
    events per address and listing line, quantisation error per variable."""
    check_seconds(seconds)
    chosen = configured(ctx, catalog.get(scenario), params)
    with outputs({"--listing": listing_path}, catalog.scenario_files([scenario])) as files:
        result = audit.audit(chosen, seconds)
        if listing_path:
            files.write(listing_path, report.annotated_listing(result, harness.build_image()))
        echo_for(files)(json.dumps(report.audit_json(result, seconds), indent=1) if as_json
                        else report.audit_text(result))
        files.commit()
    note_written(listing_path, what="annotated listing written to")
