"""The compiled-kernel cache never runs stale code: a kernel compiled with
code from another of the engine's files is recompiled after an edit there."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import sim
import sim.cells
import sim.driven
import sim.engine
import sim.field
import sim.placement
import sim.predict
import sim.queue
import sim.rebase
from sim.jit import sources_digest

ENGINE = Path(sim.__file__).parent

# A kernel whose body comes from another file, as the event loop's does.
CALLER = "from .jit import kernel\nfrom .probe_part import part\n\n\n@kernel\ndef probe():\n    return part()\n"
PART = "from .jit import inline_kernel\n\n\n@inline_kernel\ndef part():\n    return {}\n"
RUN = (
    "import sys; sys.path.insert(0, sys.argv[1]); from sim.probe import probe; print(probe(), "
    "sum(probe.stats.cache_hits.values()))"
)


def probe(root, cache):
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    if cache is not None:
        env["NUMBA_CACHE_DIR"] = str(cache)
    result = subprocess.run(
        [sys.executable, "-c", RUN, str(root)], capture_output=True, text=True, env=env, cwd=root, check=True
    )
    value, hits = result.stdout.split()
    return int(value), int(hits)


def test_an_edit_in_an_inlined_file_recompiles_the_kernel_that_inlines_it(tmp_path):
    root = tmp_path / "tree"
    shutil.copytree(ENGINE, root / "sim", ignore=shutil.ignore_patterns("__pycache__"))
    (root / "sim" / "probe.py").write_text(CALLER)
    (root / "sim" / "probe_part.py").write_text(PART.format(1))
    for cache in (None, tmp_path / "cache"):  # the package's __pycache__, then a NUMBA_CACHE_DIR
        assert probe(root, cache) == (1, 0)  # compiled
        assert probe(root, cache) == (1, 1)  # from the cache
        (root / "sim" / "probe_part.py").write_text(PART.format(2))  # probe.py itself unchanged
        assert probe(root, cache) == (2, 0)  # recompiled, not the stale kernel
        (root / "sim" / "probe_part.py").write_text(PART.format(1))


def test_the_stamp_covers_every_engine_source_and_nothing_else(tmp_path):
    copy = tmp_path / "sim"
    shutil.copytree(ENGINE, copy, ignore=shutil.ignore_patterns("__pycache__"))
    assert sources_digest(copy) == sources_digest(ENGINE)
    (copy / "README.txt").write_text("not a source")
    assert sources_digest(copy) == sources_digest(ENGINE)
    queue = copy / "queue.py"
    queue.write_text(queue.read_text() + "\n")
    assert sources_digest(copy) != sources_digest(ENGINE)


@pytest.mark.parametrize(
    "kinds, physics",
    [
        ({}, {}),
        (
            {"periodic": (True, False), "gravity": True, "thermal": True},
            {"periodic": (True, False), "gravity": (0.0, -2.0), "wall_temperature": {"bottom": 0.5}, "seed": 3},
        ),
        ({"gravity": True, "vibrating": True}, {"gravity": (0.0, -2.0), "floor_vibration": (0.005, 20.0)}),
    ],
)
def test_after_loading_the_kernels_no_run_compiles_another(kinds, physics, tmp_path):
    """load_kernels compiles the event loop on its own, from an empty state: its
    argument types must be those of every run of its kinds (sim.boundary,
    sim.physics), or runs would compile again. Changes too (a scene file's, the
    notebook's) compile nothing more: a first run with changes compiled for seconds
    in the middle of its run, and its recording was blamed."""
    from numba.core.registry import CPUDispatcher

    from tests.helpers import gas

    sim.load_kernels(**kinds)
    kernels = {
        f"{module.__name__}.{name}": kernel
        for module in (
            sim.engine,
            sim.rebase,
            sim.placement,
            sim.queue,
            sim.cells,
            sim.predict,
            sim.field,
            sim.driven,
            sim.changes,
            sim.flight,
        )
        for name, kernel in vars(module).items()
        if isinstance(kernel, CPUDispatcher)
    }
    before = {name: len(kernel.signatures) for name, kernel in kernels.items()}
    assert before["sim.engine.advance"] >= 1 and before["sim.rebase._renumber"] >= 1
    simulation = gas(
        300, 0.01, masses=np.linspace(1.0, 4.0, 300), restitution=0.9, tc=1e-4, sort_interval=300, **physics
    )
    assert sum(len(frame.events.t) for frame in simulation.frames(0.02, until_time=0.1, buffer=64)) > 64
    simulation.run(collisions_per_disc=simulation.collisions_per_disc + 2)
    assert simulation.sorts > 0
    # Every change a scene makes, as gasviz.scenes.changes makes it (an add placed clear of the discs there).
    from gasviz.scenes.changes import changes_of, make

    species = {0: "gas"}
    for table in (
        {"heat": {"factor": 2.0}},
        {"kick": {"disc": 3, "factor": 2.0}},
        {"restitution": 0.5},
        {"tc": 1e-5},
        {"add": {"name": "gas", "n": 2, "radius": 0.005, "speed": 1.0}},
        {"add": {"name": "gas", "positions": [[0.999, 0.999]], "radius": 0.0005, "velocity": [0.0, 0.0]}},
        {"remove": {"discs": [1, 2]}},
    ):
        (change,) = changes_of([{"at": 0.0, **table}], "changes.toml")
        make(change, simulation, species, np.random.default_rng(0))
    simulation.run(collisions_per_disc=simulation.collisions_per_disc + 1)
    simulation.save(tmp_path / "state.npz")  # and a saved state read back, checked and run on
    sim.Simulation.load(tmp_path / "state.npz").run(collisions_per_disc=simulation.collisions_per_disc + 1)
    assert {name: len(kernel.signatures) for name, kernel in kernels.items()} == before
