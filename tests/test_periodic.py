"""Periodic boxes: discs wrap across the seams and meet at their nearest image.
What a periodic box keeps exactly (energy when elastic, momentum always: no
wall takes any), constructed cases across the seams and their corners, the
bulk equation of state and collision rate against kinetic theory, and the
box's kind saved with the state."""

import math
from pathlib import Path

import numpy as np
import pytest

import sim
from gasviz.theory import collision_frequency, compressibility
from sim.simulation import StopReason

from .helpers import gas

DATA = Path(__file__).resolve().parent / "data"


def momentum_scale(s):
    """The sum of |m v|: what momentum's round-off is measured against."""
    return float((s.masses * np.hypot(*s.velocities.T)).sum())


def assert_apart(s, tolerance=1e-9):
    """No pair closer than its contact distance at its nearest image, every coordinate in [0, L)."""
    positions = s.positions
    for axis, (side, periodic) in enumerate(zip(s.box, s.periodic)):
        if periodic:
            assert (positions[:, axis] >= 0).all() and (positions[:, axis] < side).all()
    assert sim.overlapping_pairs(positions, s.radii, s.box, tolerance=tolerance, periodic=s.periodic)[1] == 0
    assert s.max_overlap <= tolerance


def test_an_elastic_periodic_gas_keeps_energy_and_momentum_over_a_million_collisions():
    s = gas(2000, 0.006, seed=3, masses=np.where(np.arange(2000) % 3, 1.0, 5.0), periodic=True)
    e0, p0, scale = s.kinetic_energy(), np.array(s.momentum), momentum_scale(s)
    for k in range(1, 5):
        s.run(collisions_per_disc=250 * k)
        assert abs(s.kinetic_energy() / e0 - 1) < 1e-12
        assert np.abs(np.array(s.momentum) - p0).max() < 1e-12 * scale
        assert_apart(s)
    assert s.pair_collisions == 1_000_000 and s.wall_collisions == 0 and s.wall_impulse == 0.0
    crossed = np.abs(s.image_counts).sum(axis=1) > 0
    assert crossed.mean() > 0.5  # most discs went across a seam, and met others there


@pytest.mark.parametrize("periodic", [True, (True, False), (False, True)])
def test_an_inelastic_periodic_gas_keeps_its_momentum_along_periodic_axes(periodic):
    s = gas(
        1500,
        0.007,
        seed=4,
        masses=np.where(np.arange(1500) % 2, 1.0, 4.0),
        periodic=periodic,
        restitution=0.7,
        wall_restitution=1.0,
        tc=1e-5,
    )
    p0, scale = np.array(s.momentum), momentum_scale(s)
    s.run(collisions_per_disc=40)
    assert s.kinetic_energy() < 0.2 * s.initial_kinetic_energy and s.tc_elastic > 0  # cooled, through the TC model
    change = np.abs(np.array(s.momentum) - p0)
    for axis, flag in enumerate(s.periodic):
        if flag:
            assert change[axis] < 1e-12 * scale, (axis, change)
        else:
            assert change[axis] > 1e-3 * scale  # walls take momentum: the check can tell
    assert_apart(s)


def two_discs(positions, velocities, r=0.01, box=(1.0, 1.0), periodic=True, **settings):
    return sim.Simulation(positions, velocities, r, 1.0, box=box, periodic=periodic, **settings)


def first_collision(s, until=1.0):
    frames = list(s.frames(until, until_time=until, events=True))
    pairs = frames[-1].events
    pairs = [k for k in range(len(pairs)) if pairs.kind[k] == sim.Events.PAIR]
    return frames[-1].events, pairs


def test_two_discs_meet_head_on_across_the_seam():
    # Moving apart inside the box, towards each other through the seam at x = 0 (= 1).
    s = two_discs([(0.05, 0.5), (0.95, 0.5)], [(-1.0, 0.0), (1.0, 0.0)], cell_size=0.1)
    events, pairs = first_collision(s, 0.045)
    assert len(pairs) == 1 and s.wall_collisions == 0
    assert events.t[pairs[0]] == pytest.approx((0.1 - 0.02) / 2, rel=1e-12)
    assert events.point[pairs[0]] == pytest.approx([0.0, 0.5], abs=1e-12)  # on the seam, folded into the box
    assert np.allclose(s.velocities, [(1.0, 0.0), (-1.0, 0.0)])  # bounced straight back
    assert not s.image_counts.any()  # they met with their centres each a radius short of the seam


def test_a_disc_crossing_a_corner_seam_meets_its_partner_on_the_far_side():
    # Across both seams at once: the nearest images are (0.06, 0.06) apart, through the corner.
    s = two_discs([(0.97, 0.97), (0.03, 0.03)], [(1.0, 1.0), (-1.0, -1.0)], cell_size=0.1)
    events, pairs = first_collision(s, 0.05)
    gap = math.hypot(0.06, 0.06) - 0.02
    assert len(pairs) == 1 and events.t[pairs[0]] == pytest.approx(gap / (2 * math.sqrt(2)), rel=1e-12)
    assert np.allclose(events.point[pairs[0]], [0.0, 0.0], atol=1e-12) or np.allclose(
        events.point[pairs[0]] % 1.0, [0.0, 0.0], atol=1e-12
    )
    assert np.allclose(s.velocities, [(-1.0, -1.0), (1.0, 1.0)])
    assert_apart(s)


def test_a_glancing_pair_across_the_seam_scatters_by_the_hard_disc_law():
    # Impact parameter b = R / 2: each deflected by pi - 2 arcsin(b / R) in the centre of mass.
    r = 0.01
    b = r
    s = two_discs([(0.98, 0.5), (0.02, 0.5 + b)], [(1.0, 0.0), (-1.0, 0.0)], r=r, cell_size=0.05)
    s.run(until_time=0.1)
    assert s.pair_collisions == 1
    v = s.velocities[0]
    assert math.atan2(v[1], v[0]) == pytest.approx(-(math.pi - 2 * math.asin(b / (2 * r))), abs=1e-9)
    assert np.allclose(s.velocities.sum(axis=0), 0.0, atol=1e-15)


def test_positions_stay_in_the_box_and_unwrapped_positions_follow_the_discs():
    s = gas(500, 0.01, seed=5, periodic=True)
    before = s.unwrapped_positions
    frames = list(s.frames(0.002, until_time=0.2, events=False))
    path = []
    for frame in frames:
        assert (frame.positions >= 0).all() and (frame.positions < 1).all()
        path.append(s.unwrapped_positions if frame is frames[-1] else None)
    after = s.unwrapped_positions
    assert np.array_equal(np.mod(after, 1.0), s.positions) or np.allclose(np.mod(after, 1.0), s.positions, atol=1e-12)
    moved = np.hypot(*(after - before).T)
    assert moved.max() > 0.1 and (np.abs(s.image_counts) > 0).any()
    # No jump of a box width: the unwrapped path is continuous at the frames' resolution.
    s2 = gas(500, 0.01, seed=5, periodic=True)
    last = s2.unwrapped_positions
    for _ in s2.frames(0.002, until_time=0.2, events=False):
        now = s2.unwrapped_positions
        assert np.abs(now - last).max() < 0.1
        last = now


def test_a_periodic_side_too_short_for_the_nearest_image_is_refused_with_the_shortest_that_works():
    with pytest.raises(ValueError, match="at least 3 of the largest contact distance long, here 0.3"):
        two_discs([(0.1, 0.1), (0.2, 0.2)], [(1.0, 0.0), (0.0, 1.0)], r=0.05, box=(0.25, 1.0))
    # Walls need no such room, and the other axis may be walled.
    two_discs([(0.1, 0.1), (0.2, 0.25)], [(1.0, 0.0), (0.0, 1.0)], r=0.05, box=(0.31, 1.0), periodic=(True, False))
    with pytest.raises(ValueError, match="periodic must be True, False or one of them per axis"):
        two_discs([(0.1, 0.1), (0.2, 0.2)], [(1.0, 0.0), (0.0, 1.0)], periodic="yes")


def test_overlaps_across_the_seam_are_refused_and_straddling_discs_taken():
    with pytest.raises(ValueError, match="overlapping pair"):
        two_discs([(0.005, 0.5), (0.995, 0.5)], [(1.0, 0.0), (0.0, 1.0)])  # 0.01 apart across the seam
    s = two_discs([(-0.004, 0.5), (0.5, 0.5)], [(1.0, 0.0), (0.0, 1.0)])  # straddles: folded in
    assert s.positions[0, 0] == pytest.approx(0.996)


def test_a_periodic_state_saved_continues_bit_for_bit_and_keeps_its_kind(tmp_path):
    s = gas(400, 0.01, seed=6, periodic=(True, False), restitution=0.9, tc=1e-4, sort_interval=500)
    s.run(collisions_per_disc=10)
    s.save(tmp_path / "state.npz")
    loaded = sim.Simulation.load(tmp_path / "state.npz")
    assert loaded.periodic == (True, False) and np.array_equal(loaded.image_counts, s.image_counts)
    for simulation in (s, loaded):
        simulation.run(collisions_per_disc=30)
    assert np.array_equal(s.positions, loaded.positions) and np.array_equal(s.velocities, loaded.velocities)
    assert np.array_equal(s.unwrapped_positions, loaded.unwrapped_positions) and s.events == loaded.events


def test_a_state_saved_before_periodic_boxes_loads_as_a_walled_box_and_continues():
    # Saved by gasviz before periodic boxes (format version 1), and where that version's run went on to.
    loaded = sim.Simulation.load(DATA / "state-v1.npz")
    assert loaded.periodic == (False, False) and not loaded.image_counts.any()
    loaded.run(collisions_per_disc=10)
    with np.load(DATA / "continued.npz") as expected:
        assert np.array_equal(loaded.positions, expected["positions"])
        assert np.array_equal(loaded.velocities, expected["velocities"])
        assert loaded.time == expected["time"] and loaded.events == expected["events"]


def test_the_bulk_pressure_and_collision_rate_follow_henderson_and_enskog():
    n, packing = 20_000, 0.3
    radius = math.sqrt(packing / (n * math.pi))
    s = gas(n, radius, seed=7, periodic=True)
    s.run(collisions_per_disc=10)  # from random placement to equilibrium
    virial, pairs, time = s.virial, s.pair_collisions, s.time
    s.run(collisions_per_disc=40)
    kT = s.kinetic_energy() / n
    span = s.time - time
    z = 1 + (s.virial - virial) / (2 * span * n * kT)  # 2D virial: PA = NkT + sum(sigma |dp|) / (2 t)
    assert z == pytest.approx(compressibility(packing), rel=0.005)
    rate = 2 * (s.pair_collisions - pairs) / (n * span)  # Enskog's: 2 n sigma chi sqrt(pi kT / m), n = N here
    assert rate == pytest.approx(collision_frequency(n, 2 * radius, kT, 1.0), rel=0.01)
    assert s.stop_reason == StopReason.COLLISIONS and s.wall_collisions == 0
