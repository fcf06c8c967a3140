"""The crater in a bed with weight: the bed poured and settled under gravity
once and kept, the study's crater unchanged without gravity; and what a bed at
rest costs on a plain floor and on a warm one."""

import hashlib
import math

import numpy as np
import pytest

import sim
from gasviz.scenes import CraterScene, run_scene
from gasviz.scenes.crater import SETTLE_FALLS

from .helpers import run_of


def final_state(scene):
    last = []
    summary = run_scene(scene, observer=lambda frame, run, prefix: last.append((frame.positions, frame.velocities)))
    positions, velocities = last[-1]
    return summary, hashlib.sha256(positions.tobytes() + velocities.tobytes()).hexdigest()[:16]


@pytest.mark.parametrize(
    "parameters, digest",
    [
        ({"n": 300}, "98c86fef914e105d"),
        ({"n": 500, "xi": 0.8, "seed": 3}, "566310e58d775173"),
    ],
)
def test_without_gravity_the_crater_is_the_studys_bit_for_bit(parameters, digest):
    """The digests of the final positions and velocities before gravity existed."""
    assert final_state(CraterScene(**parameters, gravity=0.0))[1] == digest
    assert final_state(CraterScene(**parameters))[1] == digest


def test_a_bed_in_gravity_is_settled_once_kept_and_struck_the_same_way_again(tmp_path, monkeypatch):
    monkeypatch.setenv("GASVIZ_CACHE", str(tmp_path))
    g = 100.0
    scene = CraterScene(n=300, gravity=g, until_time=0.1)
    first, digest = final_state(scene)
    kept = list((tmp_path / "beds").glob("*.npz"))
    assert len(kept) == 1
    settled = sim.Simulation.load(kept[0])
    assert settled.time == pytest.approx(SETTLE_FALLS * math.sqrt(2 * scene.bed_depth / g))
    # Settled: packed closer than it was placed (its top lower), at rest next to its weight, inside the box.
    placed = sim.random_positions(300, scene.radius, region=(0.0, 0.0, 1.0, scene.bed_depth), seed=0)
    assert settled.positions[:, 1].max() < placed[:, 1].max() - 0.05
    assert settled.kinetic_energy() / 300 < 1e-2 * g * 2 * scene.radius
    assert settled.max_overlap < 1e-9 and settled.positions[:, 1].min() >= scene.radius * (1 - 1e-9)
    # Struck again: the bed read from the file, the same crater bit for bit, and no second file.
    again, digest_again = final_state(CraterScene(n=300, gravity=g, until_time=0.1))
    assert digest_again == digest and list((tmp_path / "beds").glob("*.npz")) == kept
    crater = run_of(first)["crater"]
    assert crater == run_of(again)["crater"]
    # The impact: one projectile radius of fall onto the bed, its Froude number from that speed.
    rp = scene.radius_ratio * scene.radius
    speed = math.sqrt(scene.speed**2 + 2 * g * rp)
    assert crater["impact"]["speed"] == pytest.approx(speed)
    assert crater["impact"]["froude"] == pytest.approx(speed**2 / (g * 2 * rp))
    assert 0 < crater["depth"] < 0.3 and crater["size"] > 10
    # Another gravity is another bed.
    final_state(CraterScene(n=300, gravity=50.0, until_time=0.05))
    assert len(list((tmp_path / "beds").glob("*.npz"))) == 2


def test_an_unreadable_kept_bed_is_settled_again_and_replaced(tmp_path, monkeypatch):
    monkeypatch.setenv("GASVIZ_CACHE", str(tmp_path))
    _, digest = final_state(CraterScene(n=200, gravity=100.0, until_time=0.05))
    (kept,) = (tmp_path / "beds").glob("*.npz")
    kept.write_bytes(b"not a bed")
    assert final_state(CraterScene(n=200, gravity=100.0, until_time=0.05))[1] == digest
    assert sim.Simulation.load(kept).n == 200


def pair_rates(floor_temperature, until=32.0):
    """Pair collisions per unit time over t = 8-16 and 16-32 of 400 discs poured at xi = 0.8, t_c = 3e-3
    onto a plain floor (None) or one at `floor_temperature`."""
    positions = sim.random_positions(400, 0.01, seed=1)
    velocities = 0.1 * np.random.default_rng(1).normal(size=(400, 2))
    floor = {} if floor_temperature is None else {"wall_temperature": {"bottom": floor_temperature}}
    bed = sim.Simulation(positions, velocities, 0.01, 1.0, gravity=(0.0, -1.0), restitution=0.8, tc=3e-3, **floor)
    rates = []
    for start, end in ((0.0, 8.0), (8.0, 16.0), (16.0, 32.0)):
        before = bed.pair_collisions
        bed.run(until_time=end)
        rates.append((bed.pair_collisions - before) / (end - start))
    return rates[1:]


def test_a_bed_at_rest_costs_ever_more_on_a_plain_floor_and_a_steady_rate_on_a_warm_one():
    """Nearly every collision in a settled bed is made elastic by the TC model, but on a plain floor it still
    cools through its surface, and a packed bed collides the faster the colder it is; a floor at kT = 1e-4
    (5e-3 of a disc's weight times its diameter) holds it warm, and its cost per unit time steady."""
    plain = pair_rates(None)
    assert plain[1] > 1.25 * plain[0]
    warm = pair_rates(1e-4)
    assert warm[1] == pytest.approx(warm[0], rel=0.05)
    assert warm[1] < 0.5 * plain[1]
