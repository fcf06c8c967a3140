"""Independent runs (seeds, scan points) in parallel: on the local cores by
default, on a Dask cluster given its scheduler's address.

Each task is a call `function(**kwargs)` of a module-level function whose
result depends only on its arguments (the seed among them), so both ways give
the same results, returned in the order of the tasks.
"""

import os
from concurrent.futures import ProcessPoolExecutor, as_completed
from multiprocessing import get_context

CONNECT_SECONDS = 10


def run_all(function, tasks, scheduler=None, workers=None, progress=None):
    """[function(**task) for task in tasks], computed in parallel.

    scheduler: a Dask scheduler address ("tcp://host:8786"), or a
        `distributed.Client`; None runs on local processes.
    workers: local processes (default: the machine's cores; 1 runs in this process).
    progress: called as progress(done, total) each time a run finishes.
    """
    tasks = list(tasks)
    if scheduler is not None:
        return _on_dask(function, tasks, scheduler, progress)
    if workers is not None and workers < 1:
        raise ValueError(f"workers must be at least 1, got {workers}")
    workers = min(workers or os.cpu_count() or 1, max(len(tasks), 1))
    if workers == 1:
        results = []
        for task in tasks:
            results.append(function(**task))
            _report(progress, len(results), len(tasks))
        return results
    # "spawn": a forked child would inherit the threads of rerun, numba and BLAS mid-state.
    with ProcessPoolExecutor(workers, mp_context=get_context("spawn")) as pool:
        futures = {pool.submit(function, **task): k for k, task in enumerate(tasks)}
        return _gather(futures, as_completed(futures), progress)


def _on_dask(function, tasks, scheduler, progress):
    try:
        from distributed import Client, as_completed as dask_completed
    except ImportError:
        raise RuntimeError("a Dask scheduler needs the cluster extra: pip install -e .[cluster]") from None
    if isinstance(scheduler, Client):
        client = scheduler
    else:
        try:
            client = Client(scheduler, timeout=CONNECT_SECONDS)
        except (OSError, TimeoutError) as error:
            raise ConnectionError(f"cannot reach the Dask scheduler at {scheduler}: {error}") from None
    try:
        # pure=False: never merge two tasks that happen to look alike.
        futures = {client.submit(function, pure=False, **task): k for k, task in enumerate(tasks)}
        return _gather(futures, dask_completed(list(futures)), progress)
    finally:
        if client is not scheduler:
            client.close()


def _gather(futures, finished, progress):
    """Results in task order ({future: task index}), reporting each as it finishes."""
    results = [None] * len(futures)
    for done, future in enumerate(finished, start=1):
        results[futures[future]] = future.result()
        _report(progress, done, len(futures))
    return results


def _report(progress, done, total):
    if progress is not None:
        progress(done, total)
