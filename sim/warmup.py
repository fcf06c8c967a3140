"""Every kernel loaded before a run, so that timing a run times the run.

A kernel is compiled (on a fresh install: about 10 s in all) or loaded from
Numba's on-disk cache the first time it is called. A tiny gas run past a
re-basing calls every kernel a run may call: the kernel signatures do not
depend on the sizes, the radii, masses or restitution, or on whether
collisions are logged.
"""

import functools

import numpy as np

from .placement import random_positions
from .simulation import Simulation


@functools.cache
def load_kernels():
    """Compile or load every kernel, once per process."""
    n, radius = 256, 0.01
    velocities = np.random.default_rng(0).normal(size=(n, 2))
    Simulation(random_positions(n, radius, seed=0), velocities, radius, 1.0,
               sort_interval=n).run(collisions_per_disc=1)
