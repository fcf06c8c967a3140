"""The test cases of the study (docs/study.md states them), one by one."""

import numpy as np
import pytest

import sim
from sim import StopReason

from .helpers import gas


def one_disc(pos, vel, radius=0.1, xi=1.0):
    return sim.Simulation([pos], [vel], radius, 1.0, restitution=xi)


def test_disc_straight_onto_wall_comes_back_at_same_speed():
    s = one_disc((0.5, 0.5), (2.0, 0.0))
    frames = list(s.frames(0.1, until_time=0.25))  # hits x = 0.9 at t = 0.2
    walls = np.concatenate([f.events.j for f in frames])
    assert list(walls) == [1]
    assert np.allclose(s.velocities, [[-2.0, 0.0]], rtol=0, atol=1e-15)
    assert s.positions[0, 0] == pytest.approx(0.9 - 2.0 * 0.05, abs=1e-14)


@pytest.mark.parametrize("angle", [0.1, 0.5, 1.0, 1.3, 2.5, -2.0])
def test_disc_at_an_angle_obeys_the_law_of_reflection(angle):
    v = np.array([np.cos(angle), np.sin(angle)]) * 0.3
    s = one_disc((0.5, 0.4), v)
    frames = s.frames(0.05, until_time=100.0)
    while s.wall_collisions == 0:
        frame = next(frames)
    wall = frame.events.j[0]
    normal, tangent = (0, 1) if wall in (0, 1) else (1, 0)
    out = s.velocities[0]
    # Normal component reversed, tangential kept: the angle to the normal is kept.
    assert out[normal] == pytest.approx(-v[normal], rel=1e-15)
    assert out[tangent] == pytest.approx(v[tangent], rel=1e-15)
    assert np.linalg.norm(out) == pytest.approx(0.3, rel=1e-15)


def test_disc_with_equal_components_touches_all_four_walls_once_and_returns():
    start = (0.3, 0.55)
    v0 = 0.7
    s = one_disc(start, (v0, v0))
    period = 2 * (1.0 - 2 * 0.1) / v0
    frames = list(s.frames(period / 7, until_time=period))
    walls = np.concatenate([f.events.j for f in frames])
    assert sorted(walls) == [0, 1, 2, 3]
    assert s.positions[0] == pytest.approx(start, abs=1e-13)
    assert s.velocities[0] == pytest.approx((v0, v0), rel=1e-15)


def test_disc_with_zero_restitution_stops_dead_at_the_wall():
    s = one_disc((0.5, 0.5), (1.0, 0.4), xi=0.0)
    assert s.run(until_time=10.0) is StopReason.NO_EVENTS
    assert s.wall_collisions == 1
    assert np.all(s.velocities == 0.0)
    assert s.positions[0, 0] == pytest.approx(0.9, abs=1e-14)


def two_discs(b, speed=1.0, xi=1.0, r=0.05):
    """Equal discs approaching along x with impact parameter b."""
    pos = [(0.3, 0.5 - b / 2), (0.7, 0.5 + b / 2)]
    vel = [(speed, 0.0), (-speed, 0.0)]
    return sim.Simulation(pos, vel, r, 1.0, restitution=xi)


def test_two_equal_discs_head_on_bounce_straight_back():
    s = two_discs(0.0)
    s.run(collisions_per_disc=1)
    assert s.pair_collisions == 1
    assert s.velocities == pytest.approx(np.array([[-1.0, 0.0], [1.0, 0.0]]), abs=1e-15)


def test_two_discs_at_impact_parameter_r_sqrt2_leave_at_right_angles():
    r = 0.05
    s = two_discs(2 * r / np.sqrt(2), r=r)
    s.run(collisions_per_disc=1)
    v = s.velocities
    incoming = np.array([[1.0, 0.0], [-1.0, 0.0]])
    for k in range(2):
        assert np.dot(v[k], incoming[k]) == pytest.approx(0.0, abs=1e-14)
        assert np.linalg.norm(v[k]) == pytest.approx(1.0, rel=1e-14)


def test_two_discs_head_on_with_zero_restitution_both_stop():
    s = two_discs(0.0, xi=0.0)
    assert s.run(until_time=5.0) is StopReason.NO_EVENTS
    assert s.pair_collisions == 1
    assert np.abs(s.velocities).max() < 1e-15


def test_many_discs_elastic_total_energy_stays_constant():
    s = gas(500, 0.01, seed=3)
    e0 = s.kinetic_energy()
    s.run(collisions_per_disc=100)
    assert s.pair_collisions == 25_000
    assert s.kinetic_energy() == pytest.approx(e0, rel=1e-12)


@pytest.mark.parametrize("fraction", [0.0, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99, 0.999])
def test_scattering_angle_follows_the_hard_disc_law(fraction):
    r1, r2 = 0.1, 0.001
    R12 = r1 + r2
    b = fraction * R12
    s = sim.Simulation([(0.5, 0.5), (0.2, 0.5 + b)], [(0.0, 0.0), (1.0, 0.0)], [r1, r2], [1e6, 1.0])
    s.run(collisions_per_disc=1)
    v = s.velocities[1]
    chi = np.arctan2(v[1], v[0])
    assert chi == pytest.approx(np.pi - 2 * np.arcsin(b / R12), abs=2e-6)
    assert np.linalg.norm(v) == pytest.approx(1.0, rel=1e-5)


@pytest.mark.parametrize("fraction", [1.0 + 1e-9, 1.2, 2.0])
def test_scattering_misses_beyond_the_contact_distance(fraction):
    r1, r2 = 0.1, 0.001
    b = fraction * (r1 + r2)
    s = sim.Simulation([(0.5, 0.5), (0.2, 0.5 + b)], [(0.0, 0.0), (1.0, 0.0)], [r1, r2], [1e6, 1.0])
    s.run(until_time=0.79)  # the light disc reaches the right wall at t = 0.799
    assert s.pair_collisions == 0
    assert s.velocities[1] == pytest.approx((1.0, 0.0))
