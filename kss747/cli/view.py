"""``kss747 view``: the page of a saved flight."""
from __future__ import annotations

from pathlib import Path

import click

from kss747 import view
from kss747.cli.common import fails_cleanly, note_written, outputs


@click.command("view")
@click.argument("flight", type=click.Path(dir_okay=False))
@click.option("-o", "--out", type=click.Path(dir_okay=False), default=None,
              help="Write the page to exactly FILE [default: FLIGHT with the suffix .html].")
@fails_cleanly
def view_cmd(flight: str, out: str | None) -> None:
    """Write one self-contained HTML page of the saved flight FLIGHT (kss747 fly --out): the
    motion base in 3-D, animated, beside the time histories and the limit violations."""
    out = out or str(Path(flight).with_suffix(".html"))
    with outputs({"--out": out}, [flight]) as files:  # -: stdout, docs/reliability.md#outputs
        files.write(out, view.page_html(view.read_flight(flight)))
        files.commit()
    note_written(None if files.to_stdout else out, what="page written to")
