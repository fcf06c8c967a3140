"""The recorder's thread: items handled in order, a bounded queue, errors brought back to the caller."""

import threading
import time

import pytest

from gasviz.recording.pipeline import Pipeline


def test_items_are_handled_in_order_on_another_thread():
    seen, threads = [], set()

    def handle(item):
        seen.append(item)
        threads.add(threading.get_ident())

    pipeline = Pipeline(handle, depth=3)
    for k in range(100):
        pipeline.put(k)
    pipeline.close()
    assert seen == list(range(100)) and threads and threading.get_ident() not in threads


def test_put_waits_while_the_worker_is_depth_items_behind():
    taken, release = threading.Event(), threading.Event()

    def handle(item):
        taken.set()
        release.wait()

    pipeline = Pipeline(handle, depth=2)
    pipeline.put(0)
    assert taken.wait(timeout=5)  # the worker holds item 0 and waits
    pipeline.put(1)
    pipeline.put(2)  # the queue is full now
    blocked = threading.Thread(target=pipeline.put, args=(3,))
    blocked.start()
    blocked.join(timeout=0.2)
    assert blocked.is_alive()
    release.set()
    blocked.join(timeout=5)
    assert not blocked.is_alive()
    pipeline.close()


def test_an_error_in_the_worker_is_raised_by_the_next_put_and_the_rest_is_dropped():
    seen = []

    def handle(item):
        if item == 3:
            raise OSError("disk full")
        seen.append(item)

    pipeline = Pipeline(handle, depth=1)
    with pytest.raises(OSError, match="disk full"):
        for k in range(50):
            pipeline.put(k)
            time.sleep(0.005)
    pipeline.put(99)  # dropped, without a second report
    pipeline.close()
    assert seen == [0, 1, 2]


def test_close_raises_an_error_that_came_after_the_last_put():
    pipeline = Pipeline(lambda item: 1 / 0)
    pipeline.put(0)
    with pytest.raises(ZeroDivisionError):
        pipeline.close()
