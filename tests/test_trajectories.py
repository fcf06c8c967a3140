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


@pytest.mark.parametrize(
    "physics, xi, tc, kicked, digest",
    [
        ({"gravity": (0.0, -1.0), "wall_temperature": {"bottom": 0.5}}, 0.9, 1e-4, False, "9ed8b57a17d75335"),
        ({"gravity": (0.0, -5.0), "floor_vibration": (0.02, 10.0)}, 0.8, 1e-4, True, "2469f6bf104ce916"),
        ({"wall_temperature": {"left": 0.5, "top": 0.2}}, 0.9, 0.0, False, "40c98e407d144afa"),
    ],
)
def test_gases_with_gravity_and_driven_walls_end_where_they_always_ended(physics, xi, tc, kicked, digest):
    """A thermal floor, a vibrating one and thermal walls without gravity, each a kind compiled apart,
    their digests taken before the driven walls' kinds were split in two: 400 discs run for 10 collisions
    each, then (kicked) the first five sped up by half, a change made as a collision is, and 10 more."""
    n, radius = 400, 0.01
    velocities = np.random.default_rng(1).normal(size=(n, 2))
    gas = sim.Simulation(
        sim.random_positions(n, radius, seed=2), velocities, radius, 1.0, restitution=xi, tc=tc, **physics
    )
    gas.run(collisions_per_disc=10)
    if kicked:
        gas.set_velocities(gas.velocities[:5] * 1.5, discs=np.arange(5))
    gas.run(collisions_per_disc=10)
    assert hashlib.sha256(gas.positions.tobytes() + gas.velocities.tobytes()).hexdigest()[:16] == digest
