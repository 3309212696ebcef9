"""``kss747 compare``: emulator against the reference models."""
from __future__ import annotations

import json
from pathlib import Path

import click

from kss747 import catalog, compare, compare_report
from kss747 import departures as program_departures
from kss747.cli.common import (
    WINDOW,
    configured,
    echo_for,
    flies_a_scenario,
    note_written,
    outputs,
    window,
)
from kss747.frame import FRAME_S
from kss747.scenarios import MAX_SECONDS, check_seconds
from sigma2.options import Real


@click.command("compare")
@click.option("--scenario", "scenario", default="all", show_default=True,
              help="A scenario name, a .csv/.npz scenario file, or 'all' (every named one).")
@click.option("--seconds", type=Real(FRAME_S, MAX_SECONDS, "s"), default=60.0,
              show_default=True, help="Length of each scenario in seconds (a whole number of "
                                      "50 ms frames).")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object instead of tables.")
@click.option("--plot", "plot_dir", type=click.Path(file_okay=False),
              help="Draw the worst cases of each scenario to DIR/compare-NAME.png.")
@WINDOW
@click.option("--departures", is_flag=True,
              help="Instead: the effect of each departure of the program from the report on "
                   "the six commands (a Markdown table, docs/DEVIATIONS.md).")
@flies_a_scenario
def compare_cmd(ctx: click.Context, scenario: str, seconds: float, as_json: bool,
                plot_dir: str | None, span, departures: bool, params: tuple[str, ...]) -> None:
    """Emulator vs as-programmed vs as-written, every output and state, with derived bounds.
    Exit status 1 when a difference exceeds its bound."""
    check_seconds(seconds)
    span = window(ctx, span, plot_dir, seconds)
    if scenario == "all" and params:
        raise click.BadParameter("a parameter is of one scenario: name it (--scenario NAME; "
                                 "kss747 fly --list shows each one's)", ctx=ctx,
                                 param_hint="'--param'")
    names = catalog.scenario_names() if scenario == "all" else [scenario]
    scenarios = [configured(ctx, catalog.get(n), params) for n in names]
    if departures:
        if as_json or plot_dir:
            raise click.UsageError("--departures prints a Markdown table; it takes neither "
                                   "--json nor --plot")
        effects = program_departures.departures(scenarios, seconds)
        click.echo(program_departures.departures_markdown(effects))
        return
    paths = {}
    if plot_dir:
        if not Path(plot_dir).is_dir():
            raise click.ClickException(f"{plot_dir}: no such directory (for --plot)")
        paths = {s.name: str(Path(plot_dir) / f"compare-{Path(s.name).stem}.png")
                 for s in scenarios}
    with outputs({f"--plot ({name})": path for name, path in paths.items()},
                 catalog.scenario_files(names)) as files:
        results = {}
        for s in scenarios:              # progress on stderr: stdout holds the table / JSON
            results[s.name] = compare.compare_scenario(s, seconds)
            click.echo(f"compare: {len(results)} of {len(scenarios)} done: {s.name} "
                       f"({'within its bounds' if results[s.name].ok else 'NOT within'})",
                       err=True)
        for name, path in paths.items():
            compare_report.plot_comparison(results[name], path, write=files.write, window=span)
        say = echo_for(files)
        if as_json:
            say(json.dumps(compare_report.comparison_json(results), indent=1))
        else:
            say("\n\n".join(compare_report.scenario_table(c) for c in results.values()))
            bad = [n for n, c in results.items() if not c.ok]
            say(f"\n{len(results)} scenario(s), {sum(len(c.t) for c in results.values())} "
                f"frames: " + (f"NOT within the bounds: {', '.join(bad)}" if bad else
                               "every output and state within its derived bound"))
        files.commit()
    note_written(*paths.values(), what="plot written to")
    if not all(c.ok for c in results.values()):
        raise SystemExit(1)
