"""``kss747 platform``: the motion base described."""
from __future__ import annotations

import json

import click

from kss747 import platform as pf
from kss747 import plots
from kss747.cli.common import echo_for, fails_cleanly, note_written, outputs


@click.command("platform")
@click.option("--json", "as_json", is_flag=True,
              help="Print machine-readable JSON instead of text.")
@click.option("--geometry", "geometry_path", type=click.Path(dir_okay=False), default=None,
              help="Motion-base geometry file (JSON); default: the fitted KSS B-747 base.")
@click.option("--plot", "plot_path", type=click.Path(dir_okay=False), default=None,
              help="Draw base and platform at neutral and at each single-DOF limit to FILE "
                   "(format from the suffix: .png, .pdf, .svg ...).")
@fails_cleanly
def platform_cmd(as_json: bool, geometry_path: str | None, plot_path: str | None) -> None:
    """The motion base: joints, neutral pose, stroke, single-DOF limits beside Table 1."""
    with outputs({"--plot": plot_path}, [geometry_path] if geometry_path else []) as files:
        if plot_path:
            plots.figure_format(plot_path)
        geometry = pf.load_geometry(geometry_path)
        description = pf.describe(geometry)
        if plot_path:
            pf.plot_geometry(plot_path, geometry, write=files.write)
        echo_for(files)(json.dumps(description, indent=2) if as_json
                        else pf.format_description(description))
        files.commit()
    note_written(plot_path, what="plot written to")
