"""The gas every engine benchmark times: n equal discs at a packing fraction.
Built from `sim` alone, so that benchmarks/compare.py builds the same gas on
every version of the engine it compares."""

import math

import numpy as np

import sim


def packed_radius(n, packing):
    """Radius of n equal discs filling `packing` of the unit box."""
    return math.sqrt(packing / (n * math.pi))


def packed_gas(n, packing, seed=0, cell_factor=None, **engine):
    """n equal discs (mass 1) at packing fraction `packing` in the unit box: at
    random up to 0.5, on a triangular lattice above; Gaussian velocities.
    `engine`: more of Simulation's keyword arguments (cell_size, sort_interval, lookahead, physics);
    cell_factor sets cell_size as a multiple of the disc diameter."""
    radius = packed_radius(n, packing)
    if cell_factor is not None:
        engine["cell_size"] = cell_factor * 2 * radius
    place = sim.random_positions if packing <= 0.5 else sim.lattice_positions
    positions = place(n, radius, seed=seed)
    velocities = np.random.default_rng(seed + 1).normal(size=(n, 2))
    return sim.Simulation(positions, velocities, radius, 1.0, **engine)
