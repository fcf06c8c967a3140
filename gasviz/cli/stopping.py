"""A command stopped by Ctrl-C, SIGTERM (kill, a batch system) or SIGHUP (a
closed terminal) ends the same way: what it was writing is closed and kept,
its report says so, and it exits with 128 + the signal's number."""

import os
import signal
import sys
from contextlib import contextmanager

SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)


class Received:
    """The signal that stopped the command (None: none yet)."""

    signum = None

    @property
    def name(self):
        return signal.Signals(self.signum).name if self.signum else "SIGINT"

    @property
    def exit_code(self):
        return 128 + (self.signum or signal.SIGINT)


@contextmanager
def signals_interrupt():
    """Within it, SIGINT, SIGTERM and SIGHUP raise KeyboardInterrupt, once: a
    second signal while the first is being handled (the recording closing) is
    noted and otherwise ignored, so the cleanup finishes."""
    received = Received()

    def handler(signum, frame):
        if received.signum is None:
            received.signum = signum
            raise KeyboardInterrupt

    previous = {s: signal.signal(s, handler) for s in SIGNALS}
    try:
        yield received
    finally:
        for s, h in previous.items():
            signal.signal(s, h)


def exit_now(code):
    """End the process with `code` at once, its output flushed: for a command
    stopped before it opened anything. (An interrupt that arrived while Numba
    loaded a kernel can leave Python marked as stopped by it: a normal exit
    would then end the process by the signal, not with the code.)"""
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)
