"""The `gasviz` command's entry point. It imports nothing heavy itself and
turns SIGINT, SIGTERM and SIGHUP into an interrupt from its first line, so
that a stop at any moment, even while Python loads the libraries, ends the
command with one line and exit code 128 + the signal, never a traceback.
(A command that runs something installs its own handling, which closes what
it was writing; this covers the moments before and after.)"""

import signal
import sys

from .stopping import SIGNALS, exit_now


def main():
    received = []

    def stop(signum, frame):
        received.append(signum)
        raise KeyboardInterrupt

    for signum in SIGNALS:
        signal.signal(signum, stop)
    try:
        from .cli import app

        app()
    except KeyboardInterrupt:
        interrupted(received)
    except SystemExit:
        if received:  # typer turns an interrupt it meets into a silent exit
            interrupted(received)
        raise


def interrupted(received):
    print("Interrupted.", file=sys.stderr)
    exit_now(128 + (received[0] if received else signal.SIGINT))
