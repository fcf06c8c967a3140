"""The engine's trajectories, bit for bit: three gases run for 20 pair
collisions per disc end where they ended when these digests were taken. A
change to the engine that is not meant to change the physics (a faster
queue, a cell layout, a new kind of box compiled apart) must leave them as
they are; one that is meant to must say why, and take new ones."""

import hashlib

import numpy as np
import pytest

import sim


@pytest.mark.parametrize(
    "n, radius, periodic, xi, tc, digest",
    [
        (2000, 0.006, False, 1.0, 0.0, "3ddab3b356007b34"),  # walled, elastic
        (3000, 0.004, True, 0.9, 1e-6, "63512344ba010876"),  # periodic, inelastic under the TC model
        (500, 0.01, (True, False), 0.8, 0.0, "992190299574d321"),  # periodic in x, walls in y
    ],
)
def test_three_gases_end_where_they_always_ended(n, radius, periodic, xi, tc, digest):
    velocities = np.random.default_rng(1).normal(size=(n, 2))
    gas = sim.Simulation(
        sim.random_positions(n, radius, seed=2), velocities, radius, 1.0, periodic=periodic, restitution=xi, tc=tc
    )
    gas.run(collisions_per_disc=20)
    assert hashlib.sha256(gas.positions.tobytes() + gas.velocities.tobytes()).hexdigest()[:16] == digest
