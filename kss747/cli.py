"""The ``kss747`` command: ``fly | platform | timing | compare | sweep | cache``."""
from __future__ import annotations

import functools
import signal
import sys
import threading

import click
from click.core import ParameterSource

from kss747 import interrupts
from kss747.errors import Kss747Error
from kss747.frame import FRAME_S
from kss747.outputs import OutputSet
from kss747.scenarios import MAX_SECONDS
from sigma2 import notices
from sigma2.errors import Sigma2Error, UsageError, one_line_warnings
from sigma2.options import Count, Real, Span
from sigma2.text import printable

DEFAULT_SECONDS = 60.0
"""s: the main job's flight time."""
ENGINES = {"reference": "reference interpreter", "fast": "fast interpreter",
           "translated": "fast interpreter, then translated (sigma2.tiers)"}
"""How the summary names ``Flight.interpreter``."""
INTERRUPTED = interrupts.INTERRUPTED
"""Exit status after Ctrl-C (``kss747.interrupts``)."""


class Commands(click.Group):
    """The ``kss747`` group, one way to stop for every command: Ctrl-C (``interrupts.stop_once``)
    anywhere in a command ends it with one line on stderr, ``interrupted (Ctrl-C): kss747 CMD
    stopped[; what it kept]``, and exit status 130; no traceback, no click ``Aborted!``. A
    command that keeps something (``sweep``: the finished runs) says so in its
    ``KeyboardInterrupt``'s message. A caller in the same process (``main([...])``, tests) gets
    its own SIGINT handler back when ``main`` returns."""

    def main(self, args=None, *more, **kwargs):
        if threading.current_thread() is not threading.main_thread():
            return super().main(args, *more, **kwargs)
        previous = signal.signal(signal.SIGINT, interrupts.stop_once)
        try:
            return super().main(args, *more, **kwargs)
        finally:
            if args is not None:             # (the program itself keeps ignoring to its end)
                signal.signal(signal.SIGINT, previous)

    def invoke(self, ctx: click.Context):
        try:
            return super().invoke(ctx)
        except KeyboardInterrupt as stop:
            click.echo(interrupts.stopped(ctx.invoked_subcommand, str(stop)), err=True)
            ctx.exit(INTERRUPTED)


def notice(text: str) -> None:
    """A notice of ``sigma2.notices`` (a first compile): one line on stderr."""
    click.echo(text, err=True)


@click.group(cls=Commands, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="sigma2-kss747", prog_name="kss747")
@click.pass_context
def main(ctx: click.Context) -> None:
    """The 1975 KLM KSS Boeing 747 main motion simulation on the sigma2 emulator."""
    one_line_warnings()          # a refused cache: one line on stderr
    ctx.with_resource(notices.listen(notice))    # "compiling the emulator": stderr


def fails_cleanly(command):
    """Turn the application's typed errors, and the machine's (a fault, a frame over its
    budget: ``Sigma2Error``), into one ``Error: ...`` line and exit status 1."""
    @functools.wraps(command)
    def wrapper(*args, **kwargs):
        try:
            return command(*args, **kwargs)
        except UsageError as exc:     # two outputs on standard output
            raise click.UsageError(str(exc)) from None
        except (Kss747Error, Sigma2Error) as exc:
            raise click.ClickException(str(exc)) from None
        except BrokenPipeError:       # stdout closed by its reader (`| head`): click exits 1
            raise
        except OSError as exc:        # printing failed (`> /dev/full`): no traceback either
            where = exc.filename or "standard output"
            raise click.ClickException(f"{where}: {exc.strerror or exc}") from None
    return wrapper


def shows_aircraft_progress(command):
    """While the command runs, a flown scenario that JSBSim flies afresh and at length
    (``kss747.aircraft.flown.SHOW_PROGRESS_FRAMES``) shows a bar "aircraft" on stderr."""
    @functools.wraps(command)
    def wrapper(*args, **kwargs):
        from kss747.aircraft.flown import reporting
        bars: dict = {}

        def report(done: int, total: int) -> None:
            if "bar" not in bars:
                bars["bar"] = click.progressbar(length=total, label="aircraft",
                                                file=sys.stderr, show_pos=True)
                bars["done"] = 0
            bars["bar"].update(done - bars["done"])
            bars["done"] = done
            if done >= total:
                bars.pop("bar").render_finish()

        with reporting(report):
            return command(*args, **kwargs)
    return wrapper



def outputs(paths: dict[str, str | None], inputs=()) -> OutputSet:
    """Before anything runs, the command's ``OutputSet`` (``kss747.outputs``): every output
    path can be written, is none of ``inputs`` and no file of the program
    (``kss747.inputs.program_files``), and is named once."""
    if not any(p not in (None, "-") for p in paths.values()):
        return OutputSet(paths, inputs)              # no file: no program files to look up
    from kss747.inputs import program_files
    return OutputSet(paths, inputs, program_files())


def _report(out: OutputSet):
    """``click.echo`` for the command's own text, names that are not text shown escaped
    (``sigma2.text.printable``); on stderr when an output is standard output (``-``,
    ``/dev/stdout``: standard output holds that file alone)."""
    def say(text: str, **kwargs) -> None:
        click.echo(printable(text), err=out.to_stdout, **kwargs)
    return say


def _written(*paths: str | None, what: str = "saved") -> None:
    """After the commit, a note on stderr for each output file put in place."""
    for path in paths:
        if path:
            click.echo(f"{what} {path}", err=True)


PARAM = click.option("--param", "params", multiple=True, metavar="NAME=VALUE",
                     help="Set a parameter of the scenario (repeat for several; kss747 fly "
                          "--list shows each scenario's, with its default and values).")
"""The scenario parameters of ``fly``, ``timing`` and ``compare`` (``_configured``)."""
WINDOW = click.option("--window", type=Span(0.0, MAX_SECONDS, "s"), default=None,
                      metavar="T0:T1", help="Draw the plot from T0 to T1 s of the flight "
                                            "(e.g. 0.5:6) [default: all of it].")
"""The time window of the ``fly`` and ``compare`` plots (``_window``)."""


def _window(ctx: click.Context, window, plot, seconds: float):
    """``window`` (t0, t1) s checked before any run: it needs a plot and must lie within the
    ``seconds`` flown (usage errors, exit status 2)."""
    if window is None:
        return None
    if not plot:
        raise click.UsageError("--window is the time window of a plot: give --plot too", ctx)
    if window[1] > seconds:
        raise click.BadParameter(f"{window[0]:g}:{window[1]:g} ends after the flight's "
                                 f"{seconds:g} s", ctx=ctx, param_hint="'--window'")
    return window


def _configured(ctx: click.Context, scenario, params: tuple[str, ...]):
    """``scenario`` (a ``Scenario``) with the ``--param`` values ``params``; a parameter it
    does not have, one given twice or a bad value is a usage error (exit status 2)."""
    from kss747 import scenario_params
    from kss747.errors import ParameterError
    try:
        return scenario_params.configure(scenario, scenario_params.from_text(scenario, params))
    except ParameterError as exc:
        raise click.BadParameter(str(exc), ctx=ctx, param_hint="'--param'") from None


@main.command("fly")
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
@click.option("--layout", type=click.Choice(("full", "fig1")), default="full",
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
            out: str | None, csv_path: str | None, plot: str | None, window, layout: str,
            reference: bool, saturate: bool, params: tuple[str, ...], list_only: bool) -> None:
    """Fly the main job: MAINMN1 then MAINMN2 (1975) every 50 ms frame on the emulated
    Sigma 2, fed by a scenario, the six commands turned into leg lengths."""
    from kss747 import catalog, flight_plots, harness, plots, scenario_params
    from kss747.scenarios import check_seconds

    scenario = catalog.get(catalog.DEFAULT if scenario_name is None else scenario_name)
    if list_only:                                   # (a bad name fails, --list or not)
        _alone(ctx, "list_only")
        for name, sc in catalog.scenarios().items():
            click.echo(f"{name:18s} {sc.kind:9s} {sc.description}")
            for line in scenario_params.listing(sc):
                click.echo(f"{'':28s} {line}")
        return
    scenario = _configured(ctx, scenario, params)
    if seconds is not None:
        check_seconds(seconds)
    seconds = seconds if seconds is not None else scenario.seconds or DEFAULT_SECONDS
    window = _window(ctx, window, plot, seconds)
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
            flight_plots.plot_flight(plot, flight, write=files.write, window=window,
                                     layout=layout)
        _report(files)(format_summary(flight))
        files.commit()
    _written(out, csv_path)
    _written(plot, what="plot written to")


def _alone(ctx: click.Context, flag: str) -> None:
    """A usage error naming the options given with ``flag`` (a parameter name), which takes
    none: an option is never silently ignored."""
    others = [p.opts[-1] for p in ctx.command.params if p.name != flag
              and ctx.get_parameter_source(p.name) is not ParameterSource.DEFAULT]
    if others:
        option = next(p.opts[-1] for p in ctx.command.params if p.name == flag)
        raise click.UsageError(f"{option} takes no other option (got {', '.join(others)})")


def _fly_with_progress(harness, scenario, seconds, fast, saturate):
    """``harness.fly`` with a progress bar on stderr when the run will take over a second."""
    from kss747.scenarios import frame_times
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


def format_summary(flight) -> str:
    """The ``kss747 fly`` summary: scenario, frames, peak commands in SI, leg stroke used, limit
    violations, saturated frames, modelled CPU time per frame per program."""
    import math

    import numpy as np

    from kss747 import scenario_params
    from kss747 import variables as V
    from kss747.platform import default_geometry
    from sigma2.timing import DEFAULT_TIMING

    g = default_geometry()
    source = flight.meta.get("model") or ("scenario file" if "file" in flight.meta
                                          else "kinematic motion, kss747.scenarios")
    lines = [f"kss747 fly: scenario {flight.scenario} ({source})"]
    params = scenario_params.recorded(flight.meta)
    if params:
        lines.append(f"parameters      : {scenario_params.assigned(params)}")
    if "trim" in flight.meta:
        lines.append(f"trim            : {flight.meta['trim']}")
    lines.append(f"frames          : {flight.frames} x 50 ms = {flight.frames * FRAME_S:g} s, "
                 f"{ENGINES[flight.interpreter]}")
    peaks = []
    for s in V.COMMANDS:
        x = flight.si[s]
        k = int(np.argmax(np.abs(x)))
        deg = V.variable(s).unit == "rad"
        value = math.degrees(x[k]) if deg else x[k]
        peaks.append(f"{s} {value:+.3f} {'deg' if deg else 'm'} at {flight.t[k]:.2f} s")
    lines.append("peak commands   : " + "\n                  ".join(peaks))
    from kss747.sweep import stroke_used
    achieved = flight.achieved
    lines.append(f"leg stroke used : achieved {stroke_used(achieved.legs, g):.1f} % of the way "
                 f"from neutral to a stroke end (legs {achieved.legs.min():.3f} .. "
                 f"{achieved.legs.max():.3f} m, stroke {g.leg_min:.3f} .. {g.leg_max:.3f} m)")
    lines.append(f"                  commanded {stroke_used(flight.legs, g):.1f} % (legs "
                 f"{flight.legs.min():.3f} .. {flight.legs.max():.3f} m, the float transform "
                 "of the commands)")
    acted = achieved.limited_frames()
    lines.append("limiting        : " + ("none acted (MOTOUT: soft stop, leg speed; the base: "
                                        "velocity, acceleration, end stop)" if not acted else
                                        "; ".join(f"{name} {len(f)} frame(s) from "
                                                  f"{flight.t[f[0]]:.2f} s"
                                                  for name, f in acted.items())))
    v = flight.limits.violations
    if v:
        lines.append(f"command limits  : {len(v)} violation(s) in "
                     f"{int(np.sum(flight.limits.status == 'over'))} frame(s); first: "
                     f"{v[0].display().strip()}")
    else:
        lines.append("command limits  : none exceeded (stroke, leg speed, Table 1 axes)")
    sat = flight.saturated_frames()
    lines.append("saturated       : " + ("none" if not sat else "; ".join(
        f"{s} {len(f)} frame(s) from frame {f[0]}" for s, f in sat.items())))
    per = flight.range_us()
    total = per.sum(axis=1)
    parts = ", ".join(f"{name} {per[:, i].mean() / 1000:.2f}"
                      for i, name in enumerate(flight.range_names) if per[:, i].any())
    lines.append(f"CPU time/frame  : mean {total.mean() / 1000:.2f} ms, max "
                 f"{total.max() / 1000:.2f} ms ({parts} ms)")
    lines.append(f"                  {DEFAULT_TIMING.describe()}")
    return "\n".join(lines)


@main.command("platform")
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
    import json

    from kss747 import platform as pf
    from kss747 import plots

    with outputs({"--plot": plot_path}, [geometry_path] if geometry_path else []) as files:
        if plot_path:
            plots.figure_format(plot_path)
        geometry = pf.load_geometry(geometry_path)
        description = pf.describe(geometry)
        if plot_path:
            pf.plot_geometry(plot_path, geometry, write=files.write)
        _report(files)(json.dumps(description, indent=2) if as_json
                       else pf.format_description(description))
        files.commit()
    _written(plot_path, what="plot written to")


@main.command("view")
@click.argument("flight", type=click.Path(dir_okay=False))
@click.option("-o", "--out", type=click.Path(dir_okay=False), default=None,
              help="Write the page to exactly FILE [default: FLIGHT with the suffix .html].")
@fails_cleanly
def view_cmd(flight: str, out: str | None) -> None:
    """Write one self-contained HTML page of the saved flight FLIGHT (kss747 fly --out): the
    motion base in 3-D, animated, beside the time histories and the limit violations."""
    from pathlib import Path

    from kss747 import view

    out = out or str(Path(flight).with_suffix(".html"))
    with outputs({"--out": out}, [flight]) as files:      # README "Files": - is stdout
        files.write(out, view.page_html(view.read_flight(flight)))
        files.commit()
    _written(None if files.to_stdout else out, what="page written to")


@main.command("timing")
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
@PARAM
@click.pass_context
@fails_cleanly
@shows_aircraft_progress
def timing_cmd(ctx: click.Context, scenario: str, seconds: float, as_json: bool,
               listing_path: str | None, params: tuple[str, ...]) -> None:
    """Modelled CPU time of every frame per program beside the report's Tables 3 and 4."""
    import json

    from kss747 import catalog, harness
    from kss747 import timing_report as tr
    from kss747.scenarios import check_seconds
    from sigma2.timing import DEFAULT_TIMING

    check_seconds(seconds)
    configured = _configured(ctx, catalog.get(scenario), params)
    with outputs({"--listing": listing_path}, catalog.scenario_files([scenario])) as files:
        flight = harness.fly(configured, seconds, profile=True)
        report = tr.from_flight(flight, DEFAULT_TIMING)
        if listing_path:
            image = harness.build_image()
            files.write(listing_path, tr.program_listings(
                image.sources, image.sections, flight.profile, DEFAULT_TIMING, flight.frames))
        if as_json:
            _report(files)(json.dumps(tr.to_json(report, {"seconds": seconds}), indent=1))
        else:
            _report(files)(tr.format_text(report), nl=False)
        files.commit()
    _written(listing_path, what="per-line profile written to")


@main.command("compare")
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
@PARAM
@click.pass_context
@fails_cleanly
@shows_aircraft_progress
def compare_cmd(ctx: click.Context, scenario: str, seconds: float, as_json: bool,
                plot_dir: str | None, window, departures: bool, params: tuple[str, ...]) -> None:
    """Emulator vs as-programmed vs as-written, every output and state, with derived bounds.
    Exit status 1 when a difference exceeds its bound."""
    import json
    from pathlib import Path

    from kss747 import catalog, compare
    from kss747.scenarios import check_seconds

    check_seconds(seconds)
    window = _window(ctx, window, plot_dir, seconds)
    if scenario == "all" and params:
        raise click.BadParameter("a parameter is of one scenario: name it (--scenario NAME; "
                                 "kss747 fly --list shows each one's)", ctx=ctx,
                                 param_hint="'--param'")
    names = catalog.names() if scenario == "all" else [scenario]
    scenarios = [_configured(ctx, catalog.get(n), params) for n in names]
    if departures:
        if as_json or plot_dir:
            raise click.UsageError("--departures prints a Markdown table; it takes neither "
                                   "--json nor --plot")
        click.echo(compare.departures_markdown(compare.departures(scenarios, seconds)))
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
            compare.plot(results[name], path, write=files.write, window=window)
        say = _report(files)
        if as_json:
            say(json.dumps(compare.as_json(results), indent=1))
        else:
            say("\n\n".join(compare.table(c) for c in results.values()))
            bad = [n for n, c in results.items() if not c.ok]
            say(f"\n{len(results)} scenario(s), {sum(len(c.t) for c in results.values())} "
                f"frames: " + (f"NOT within the bounds: {', '.join(bad)}" if bad else
                               "every output and state within its derived bound"))
        files.commit()
    _written(*paths.values(), what="plot written to")
    if not all(c.ok for c in results.values()):
        raise SystemExit(1)


@main.command("sweep")
@click.argument("spec", type=click.Path(dir_okay=False))
@click.option("--out", type=click.Path(dir_okay=False),
              help="Write the table to exactly FILE: .csv, or .parquet (needs pyarrow). "
                   "Default: CSV on standard output.")
@click.option("--dask", "address", metavar="ADDRESS",
              help="Run on the Dask scheduler at ADDRESS (tcp://host:8786) instead of locally.")
@click.option("--workers", type=Count(1, 1024),
              help="Local worker processes (default: one per core; never more than the runs; "
                   "not with --dask).")
@fails_cleanly
def sweep_cmd(spec: str, out: str | None, address: str | None, workers: int | None) -> None:
    """Fly every scenario x variant of the sweep SPEC (TOML or JSON) and write one table of
    per-run metrics; prints the throughput in flight-hours per wall-hour. Ctrl-C stops it: the
    finished runs are written, the others as rows of status 'interrupted'."""
    from kss747 import catalog, sweep

    if address is not None and not address.strip():
        raise click.UsageError("--dask: no address given (e.g. tcp://127.0.0.1:8786)")
    if address is not None and workers is not None:
        raise click.UsageError("--workers is for local runs; a Dask cluster has its own")
    plan = sweep.load_spec(spec)
    inputs = [spec, *catalog.scenario_files(dict.fromkeys(r.scenario for r in plan.runs))]
    with outputs({"--out": out or "-"}, inputs) as files:     # README "Files": - is stdout
        if not files.to_stdout:
            sweep.check_table_path(out)
        where = (f"the Dask cluster at {address}" if address else
                 f"{sweep.local_workers(workers, len(plan.runs))} local worker process(es)")
        click.echo(f"kss747 sweep: {len(plan.runs)} runs of {spec} on {where}", err=True)
        try:
            with click.progressbar(length=len(plan.runs), label="runs", file=sys.stderr,
                                   show_pos=True) as bar:
                result = sweep.run_sweep(plan, workers=workers, address=address,
                                         progress=bar.update)
        except sweep.SweepInterrupted as stop:
            kept = stop.result
            _put_table(sweep, files, out, kept.table)
            raise KeyboardInterrupt(
                f"{stop}; table {_table_place(files, out)}; "
                f"{len(kept.table.rows) - kept.finished} not flown (status interrupted)"
            ) from None
        _put_table(sweep, files, out, result.table)
    click.echo(f"table {_table_place(files, out)}", err=True)
    click.echo(f"{len(plan.runs)} runs ({result.failed} failed), {result.flown_s / 3600:.4f} "
               f"flight-hours in {result.wall_s:.1f} s wall on {result.workers} worker "
               f"process(es): {result.flight_hours_per_wall_hour:.1f} flight-hours per "
               "wall-hour", err=True)


def _put_table(sweep, files: OutputSet, out: str | None, table) -> None:
    """Write the table through the command's outputs and put it in place (``commit``)."""
    if files.to_stdout:
        files.write(out or "-", sweep.csv_text(table))
    else:
        sweep.write_table(out, table, write=files.write)
    files.commit()


def _table_place(files: OutputSet, out: str | None) -> str:
    return "written to standard output" if files.to_stdout else f"written to {out}"


@main.command("omct")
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
    import json
    from pathlib import Path

    from kss747 import omct, omct_report

    numbers = omct.check_tests(tests or omct.TESTS)
    paths = {}
    if plot_dir:
        if not Path(plot_dir).is_dir():
            raise click.ClickException(f"{plot_dir}: no such directory (for --plot)")
        paths = omct_report.plot_paths(plot_dir, numbers)
    with outputs({f"--plot (test {n})": path for n, path in paths.items()}) as files:
        result = omct.run(numbers, scale)
        omct_report.plot(result, paths, write=files.write)
        say = _report(files)
        say(json.dumps(omct_report.as_json(result), indent=1) if as_json
            else omct_report.text(result))
        files.commit()
    _written(*paths.values(), what="plot written to")


@main.command("cache")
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
    import json

    from kss747 import cache_report as cr

    cleared = [k for k, on in ((cr.FLIGHTS, clear_flights),
                               (cr.TRANSLATIONS, clear_translations)) if on]
    if cleared and listed:
        raise click.UsageError("--list shows the caches; it takes no --clear")
    if cleared:
        done = {k.key: cr.clear(k) for k in cleared}
        click.echo(json.dumps({"cleared": done}, indent=1) if as_json else
                   "\n".join(cr.format_cleared(k, done[k.key]) for k in cleared))
        return
    found = {k.key: cr.report(k, listed) for k in cr.KINDS}
    click.echo(json.dumps(found, indent=1) if as_json else
               "\n".join(cr.format_text(k, found[k.key]) for k in cr.KINDS))
