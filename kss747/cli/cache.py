"""``kss747 cache``: the flight and translation caches."""
from __future__ import annotations

import json

import click

from kss747 import cache_report as cr
from kss747.cli.common import fails_cleanly


@click.command("cache")
@click.option("--list", "listed", is_flag=True,
              help="Also list each entry, least recently used first: a flight's scenario, "
                   "parameters, duration, size and last use.")
@click.option("--clear", "clear_flights", is_flag=True,
              help="Remove every entry of the flight cache (nothing else in its directory).")
@click.option("--clear-translations", is_flag=True,
              help="Remove every entry of the translation cache (sigma2's compiled code).")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object instead of text.")
@fails_cleanly
def cache_cmd(listed: bool, clear_flights: bool, clear_translations: bool,
              as_json: bool) -> None:
    """Where the flight cache and the translation cache are, their entries, size and limit
    (the least recently used entries go first); --clear empties the flight cache."""
    cleared = [k for k, on in ((cr.FLIGHTS, clear_flights),
                               (cr.TRANSLATIONS, clear_translations)) if on]
    if cleared and listed:
        raise click.UsageError("--list shows the caches; it takes no --clear")
    if cleared:
        done = {k.key: cr.clear_cache(k) for k in cleared}
        click.echo(json.dumps({"cleared": done}, indent=1) if as_json else
                   "\n".join(cr.format_cleared(k, done[k.key]) for k in cleared))
        return
    found = {k.key: cr.report(k, listed) for k in cr.KINDS}
    click.echo(json.dumps(found, indent=1) if as_json else
               "\n".join(cr.format_report(k, found[k.key]) for k in cr.KINDS))
