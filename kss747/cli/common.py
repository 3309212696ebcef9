"""What every ``kss747`` command shares: typed errors into one line (``fails_cleanly``), the
aircraft's progress bar, the outputs checked before anything runs, the ``--param`` option,
the ``--window`` of a plot."""
from __future__ import annotations

import functools
import sys

import click
from click.core import ParameterSource

from kss747 import scenario_params
from kss747.aircraft.progress import reporting
from kss747.errors import Kss747Error, ParameterError
from kss747.inputs import program_files
from kss747.outputs import CommandOutputs
from kss747.scenarios import MAX_SECONDS
from sigma2.errors import Sigma2Error, UsageError
from sigma2.options import Span
from sigma2.text import printable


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
    (``kss747.aircraft.progress.SHOW_PROGRESS_FRAMES``) shows a bar "aircraft" on stderr."""
    @functools.wraps(command)
    def wrapper(*args, **kwargs):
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


def outputs(paths: dict[str, str | None], inputs=()) -> CommandOutputs:
    """Before anything runs, the command's ``OutputSet`` (``kss747.outputs``): every output
    path can be written, is none of ``inputs`` and no file of the program
    (``kss747.inputs.program_files``), and is named once."""
    if not any(p not in (None, "-") for p in paths.values()):
        return CommandOutputs(paths, inputs)              # no file: no program files to look up
    return CommandOutputs(paths, inputs, program_files())


def echo_for(out: CommandOutputs):
    """``click.echo`` for the command's own text, names that are not text shown escaped
    (``sigma2.text.printable``); on stderr when an output is standard output (``-``,
    ``/dev/stdout``: standard output holds that file alone)."""
    def say(text: str, **kwargs) -> None:
        click.echo(printable(text), err=out.to_stdout, **kwargs)
    return say


def note_written(*paths: str | None, what: str = "saved") -> None:
    """After the commit, a note on stderr for each output file put in place."""
    for path in paths:
        if path:
            click.echo(f"{what} {path}", err=True)


PARAM = click.option("--param", "params", multiple=True, metavar="NAME=VALUE",
                     help="Set a parameter of the scenario (repeat for several; kss747 fly "
                          "--list shows each scenario's, with its default and values).")
"""The scenario parameters of ``fly``, ``timing`` and ``compare`` (``configured``)."""


def flies_a_scenario(command):
    """The frame of a command that flies a scenario (``compare``, ``timing``, ``audit``):
    ``--param``, the click context, one-line errors (``fails_cleanly``) and the aircraft's
    progress bar (``shows_aircraft_progress``), applied in that order."""
    return PARAM(click.pass_context(fails_cleanly(shows_aircraft_progress(command))))


WINDOW = click.option("--window", "span", type=Span(0.0, MAX_SECONDS, "s"), default=None,
                      metavar="T0:T1", help="Draw the plot from T0 to T1 s of the flight "
                                            "(e.g. 0.5:6) [default: all of it].")
"""The time window of the ``fly`` and ``compare`` plots (``window``)."""


def window(ctx: click.Context, span, plot, seconds: float):
    """``span`` (t0, t1) s checked before any run: it needs a plot and must lie within the
    ``seconds`` flown (usage errors, exit status 2)."""
    if span is None:
        return None
    if not plot:
        raise click.UsageError("--window is the time window of a plot: give --plot too", ctx)
    if span[1] > seconds:
        raise click.BadParameter(f"{span[0]:g}:{span[1]:g} ends after the flight's "
                                 f"{seconds:g} s", ctx=ctx, param_hint="'--window'")
    return span


def configured(ctx: click.Context, scenario, params: tuple[str, ...]):
    """``scenario`` (a ``Scenario``) with the ``--param`` values ``params``; a parameter it
    does not have, one given twice or a bad value is a usage error (exit status 2)."""
    try:
        return scenario_params.configure(scenario, scenario_params.from_text(scenario, params))
    except ParameterError as exc:
        raise click.BadParameter(str(exc), ctx=ctx, param_hint="'--param'") from None


def alone(ctx: click.Context, flag: str) -> None:
    """A usage error naming the options given with ``flag`` (a parameter name), which takes
    none: an option is never silently ignored."""
    others = [p.opts[-1] for p in ctx.command.params if p.name != flag
              and ctx.get_parameter_source(p.name) is not ParameterSource.DEFAULT]
    if others:
        option = next(p.opts[-1] for p in ctx.command.params if p.name == flag)
        raise click.UsageError(f"{option} takes no other option (got {', '.join(others)})")
