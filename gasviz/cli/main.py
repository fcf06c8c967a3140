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
        from .commands import app

        app()
    except KeyboardInterrupt:
        interrupted(received)
    except SystemExit as done:
        if received:  # typer turns an interrupt it meets into a silent exit
            interrupted(received)
        if abandoned_recordings():
            exit_now(done.code if isinstance(done.code, int) else 1)
        raise


def abandoned_recordings():
    """Whether a recording's file writer died (a full disk) and its stream was
    left open: Python's teardown would drop it, and rerun would wait for the
    dead writer for ever, so the process must end without one."""
    record = sys.modules.get("gasviz.recording.record")
    return record is not None and bool(record.ABANDONED)


def interrupted(received):
    print("Interrupted.", file=sys.stderr)
    exit_now(128 + (received[0] if received else signal.SIGINT))
