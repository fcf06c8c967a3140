"""Work handed to a thread of its own, in order, while the caller goes on.

The recorder turns frames into pictures and logs them on such a thread: the
engine's kernels release the GIL, so with two cores the recording costs the
run only the time the engine would otherwise wait for it.
"""

import queue
import threading

_CLOSE = object()


class Pipeline:
    """Calls handle(item) for each item put, in order, on one worker thread.
    At most `depth` items wait: put() blocks while the worker is behind, so
    memory stays bounded. An error in the worker is raised by the next put()
    or by close(); the items after it are dropped."""

    def __init__(self, handle, depth=8, name="gasviz-pipeline"):
        self._handle = handle
        self._queue = queue.Queue(maxsize=depth)
        self._error = None  # raised once, in the caller's thread
        self._failed = False  # for good: the items after an error are dropped
        self._thread = threading.Thread(target=self._work, name=name, daemon=True)
        self._thread.start()

    def _work(self):
        while True:
            item = self._queue.get()
            if item is _CLOSE:
                return
            if not self._failed:
                try:
                    self._handle(item)
                except BaseException as error:
                    self._failed, self._error = True, error

    def _raise(self):
        if self._error is not None:
            error, self._error = self._error, None
            raise error

    def put(self, item):
        self._raise()
        self._queue.put(item)

    def close(self):
        """Wait for every item put so far, end the thread, raise its error if any."""
        if self._thread.is_alive():
            self._queue.put(_CLOSE)
            self._thread.join()
        self._raise()
