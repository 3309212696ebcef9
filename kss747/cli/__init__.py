"""The ``kss747`` command: ``fly | platform | view | timing | compare | audit | sweep | omct |
cache``.

The group and its Ctrl-C rule live here; each command in its own module of this package
(``kss747/cli/fly.py`` ...), what they share in ``kss747/cli/common.py``. Only this package
turns the typed errors into messages and exit codes."""
from __future__ import annotations

import signal
import threading

import click

from kss747 import interrupts
from kss747.cli import audit, cache, compare, fly, omct, platform, sweep, timing, view
from kss747.cli.common import fails_cleanly, outputs
from kss747.cli.fly import DEFAULT_SECONDS
from kss747.cli.summary import ENGINES, format_summary
from sigma2 import notices
from sigma2.errors import one_line_warnings

INTERRUPTED = interrupts.INTERRUPTED
"""Exit status after Ctrl-C (``kss747.interrupts``)."""

__all__ = ["DEFAULT_SECONDS", "ENGINES", "INTERRUPTED", "Commands", "fails_cleanly",
           "format_summary", "main", "outputs"]


class Commands(click.Group):
    """The ``kss747`` group, one way to stop for every command: Ctrl-C (``interrupts.stop_once``)
    anywhere in a command ends it with one line on stderr, ``interrupted (Ctrl-C): kss747 CMD
    stopped[; what it kept]``, and exit status 130; no traceback, no click ``Aborted!``. A
    command that keeps something (``sweep``: the finished runs) says so in its
    ``KeyboardInterrupt``'s message. A caller in the same process (``cli([...])``, tests) gets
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


@click.group(cls=Commands, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="sigma2-kss747", prog_name="kss747")
@click.pass_context
def cli(ctx: click.Context) -> None:
    """The 1975 KLM KSS Boeing 747 main motion simulation on the sigma2 emulator."""
    one_line_warnings()          # a refused cache: one line on stderr
    ctx.with_resource(notices.listen(notices.to_terminal))   # "compiling the emulator"

for _command in (fly.fly_cmd, platform.platform_cmd, view.view_cmd, timing.timing_cmd,
                 compare.compare_cmd, audit.audit_cmd, sweep.sweep_cmd, omct.omct_cmd,
                 cache.cache_cmd):
    cli.add_command(_command)
