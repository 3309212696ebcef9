"""The ``kss747`` program (``kss747 ...``, ``python -m kss747 ...``): Ctrl-C is handled from its
first line on (``kss747.interrupts.stop_once``), also while the command's modules are still
being imported, before ``kss747.cli.cli`` runs."""
from __future__ import annotations

import signal
import sys

from kss747 import interrupts


def start() -> None:
    signal.signal(signal.SIGINT, interrupts.stop_once)
    try:
        from kss747.cli import cli  # deferred: Ctrl-C is handled while it imports
    except KeyboardInterrupt:
        given = sys.argv[1:2]
        command = given[0] if given and given[0].isalpha() else None
        print(interrupts.stopped(command), file=sys.stderr)
        sys.exit(interrupts.INTERRUPTED)
    cli()


if __name__ == "__main__":
    start()
