"""Every kernel loaded before a run, so that timing a run times the run.

A kernel is compiled (on a fresh install) or loaded from Numba's on-disk
cache the first time it is called. A tiny gas run past a re-basing calls
every kernel a run may call: the kernel signatures do not depend on the
sizes, the radii, masses or restitution, or on whether collisions are logged.

Compiling one kind takes 7 s and more (22 December 2026, 2-core Xeon), and
Numba compiles one kernel at a time in a process. The event loop is 60 % of
it, so on a cold cache the other kernels are compiled in a second process
meanwhile, on the other core, and this one then loads them from the cache.
A kind this cache has never loaded starts that process at once; one it has
(a mark beside the cached loop says so) waits a second first, since it will
most likely load in a tenth of one.
"""

import functools
import subprocess
import sys
import tempfile
import threading
from pathlib import Path

import numpy as np

from . import engine
from .placement import clear_of, random_positions
from .rebase import rebase_and_sort
from .boundary import periods
from .inputs import periodic_flags
from .jit import EngineSources
from .simulation import Simulation
from .state import allocate, empty_log

# Loading the cached event loop takes about 0.1 s: still busy after this, it is being compiled.
COMPILING_AFTER = 1.0
HELPER = (
    "import sys; sys.path.insert(0, sys.argv[1]); from sim.warmup import compile_all_but_the_event_loop; "
    "flags = [flag == '1' for flag in sys.argv[2]]; compile_all_but_the_event_loop(tuple(flags[:2]), *flags[2:])"
)


def tiny_gas(periodic=False, gravity=False, thermal=False, vibrating=False):
    """A gas that calls every kernel of its kinds (sim.boundary, sim.physics) within a few events."""
    n, radius = 256, 0.01
    velocities = np.random.default_rng(0).normal(size=(n, 2))
    periodic_x, periodic_y = periodic_flags(periodic)
    # Gravity and a thermal wall across a walled axis (there is none along a periodic one), the thermal
    # wall off the floor where the floor vibrates (it needs gravity towards it).
    return Simulation(
        random_positions(n, radius, seed=0),
        velocities,
        radius,
        1.0,
        sort_interval=n,
        periodic=periodic,
        gravity=((-1.0, 0.0) if periodic_y else (0.0, -1.0)) if gravity else None,
        wall_temperature={("top" if vibrating else "bottom") if periodic_x else "left": 1.0} if thermal else None,
        floor_vibration=(0.01, 10.0) if vibrating else None,
    )


def compile_the_event_loop(periodic=False, gravity=False, thermal=False, vibrating=False):
    """Compile (or load) `engine.advance` alone, with the argument types a
    Simulation passes it (the box's kind among them: sim.boundary; gravity and
    driven walls: sim.physics), on an empty state: it processes no event."""
    engine.advance(
        allocate(1, 1),
        *empty_log(0),
        0.0,
        0,
        0.0,
        0,
        *periods((1.0, 1.0), periodic_flags(periodic)),
        (0.0, -1.0) if gravity else None,
        True if vibrating else None,
        True if thermal else None,
    )


def compile_all_but_the_event_loop(periodic=False, gravity=False, thermal=False, vibrating=False):
    """Compile (or load) placement (beside discs already there too: a change's added discs), validation,
    set-up, re-basing, a change of velocities (--changes, the notebook's) and a state saved and read back
    (--final-state, initial_state)."""
    gas = tiny_gas(periodic, gravity, thermal, vibrating)
    rebase_and_sort(gas._st, gas.gravity)
    gas.set_velocities(gas.velocities[:1], discs=[0])
    clear_of((gas.positions, gas.radii), 0.01)(gas.positions[:1])
    with tempfile.TemporaryDirectory() as folder:
        gas.save(Path(folder) / "state.npz")
        Simulation.load(Path(folder) / "state.npz")


def load_kernels(periodic=False, gravity=False, thermal=False, vibrating=False):
    """Compile or load every kernel a run in a walled box calls (with
    `periodic`, True or one flag per axis as Simulation takes it, in that kind
    of box; with `gravity`, `thermal` and `vibrating`, under gravity, with
    thermal walls and over a vibrating floor, which needs gravity: each kind
    has kernels of its own, compiled only when asked for), once per process
    and kind."""
    if vibrating and not gravity:
        raise ValueError("load_kernels: a vibrating floor needs gravity (gravity=True)")
    _load(periodic_flags(periodic), bool(gravity), bool(thermal), bool(vibrating))


def loaded_mark(flags):
    """The file that says a kind (`flags`: "0110"...) has been compiled into the on-disk cache by this
    version of the engine's sources (jit.EngineSources), beside the cached event loop."""
    return Path(engine.advance._cache._cache_path) / f"loaded-{EngineSources.digest[:16]}-{flags}"


@functools.cache
def _load(periodic, gravity, thermal, vibrating):
    helper = []
    flags = "".join("1" if flag else "0" for flag in (*periodic, gravity, thermal, vibrating))
    mark = loaded_mark(flags)
    # A kind never loaded from this cache compiles: its helper starts at once. One loaded before most
    # likely loads in a fraction of a second: its helper waits, in case it does not (a cache cleared).
    delay = COMPILING_AFTER if mark.exists() else 0.0

    def start_helper():
        try:
            helper.append(
                subprocess.Popen(
                    [sys.executable, "-c", HELPER, str(Path(__file__).parent.parent), flags],
                    stdout=subprocess.DEVNULL,
                    stderr=subprocess.DEVNULL,
                )
            )
        except OSError:  # no second process: this one compiles everything
            pass

    timer = threading.Timer(delay, start_helper)
    timer.start()
    try:
        compile_the_event_loop(periodic, gravity, thermal, vibrating)
        timer.cancel()
        timer.join()
        for process in helper:
            process.wait()
        compile_all_but_the_event_loop(periodic, gravity, thermal, vibrating)  # now from the cache
        try:
            mark.touch()
        except OSError:  # a cache that cannot be written to: every start waits before its helper
            pass
    finally:
        timer.cancel()
        for process in helper:  # an interrupt: leave no process behind
            if process.poll() is None:
                process.kill()
                process.wait()
