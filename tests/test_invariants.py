"""Invariants over random configurations."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import sim
from sim.queue import queue_build, runner_up, tree_levels
from sim.simulation import LOOKAHEAD_FROM, LOOKAHEAD_LEVELS
from sim.state import EV_PAIR

from .helpers import gas

finite = dict(allow_nan=False, allow_infinity=False)


@settings(max_examples=200, deadline=None)
@given(
    m1=st.floats(1e-3, 1e3),
    m2=st.floats(1e-3, 1e3),
    r1=st.floats(0.01, 0.1),
    r2=st.floats(0.01, 0.1),
    b=st.floats(-0.99, 0.99),
    xi=st.floats(0.0, 1.0),
    v1=st.tuples(st.floats(-2, 2, **finite), st.floats(-2, 2, **finite)),
    v2=st.tuples(st.floats(-2, 2, **finite), st.floats(-2, 2, **finite)),
)
def test_a_pair_collision_conserves_momentum_and_loses_the_predicted_energy(m1, m2, r1, r2, b, xi, v1, v2):
    R12 = r1 + r2
    # Disc 2 comes at disc 1 along x (relative speed 1) on top of a common drift.
    p1, p2 = np.array([0.3, 0.5]), np.array([0.3 + 1.1 * R12, 0.5 + b * R12])
    drift = 0.01 * np.array([v1, v2]).mean(axis=0)
    vel = np.array([drift, drift + [-1.0, 0.0]]) + 0.001 * np.array([v1, v2])
    s = sim.Simulation([p1, p2], vel, [r1, r2], [m1, m2], box=(2.0, 2.0), restitution=xi)
    momentum = (s.masses[:, None] * s.velocities).sum(axis=0)
    frames = list(s.frames(1.0, collisions_per_disc=1))
    assert s.pair_collisions == 1
    after = (s.masses[:, None] * s.velocities).sum(axis=0)
    # Round-off is relative to the discs' own momenta, which can dwarf the total.
    scale = max(np.abs(s.masses[:, None] * s.velocities).max(), np.abs(s.masses[:, None] * vel).max())
    assert np.abs(after - momentum).max() <= 1e-14 * scale
    # Energy lost: (1 - xi^2) / 2 * reduced mass * (normal relative speed)^2.
    pos = frames[-1].positions
    normal = (pos[1] - pos[0]) / np.linalg.norm(pos[1] - pos[0])
    vn = np.dot(vel[1] - vel[0], normal)
    mu = m1 * m2 / (m1 + m2)
    lost = s.initial_kinetic_energy - s.kinetic_energy()
    assert lost == pytest.approx(0.5 * (1 - xi**2) * mu * vn**2, rel=1e-9, abs=1e-12 * s.initial_kinetic_energy)


@settings(max_examples=25, deadline=None)
@given(
    n=st.integers(2, 60),
    seed=st.integers(0, 10_000),
    xi=st.sampled_from([1.0, 0.9, 0.5, 0.0]),
    fill=st.floats(0.05, 0.5),
    mass_spread=st.floats(0.0, 3.0),
    events=st.integers(1, 3000),
)
def test_random_runs_keep_discs_apart_inside_the_box_with_energy_never_rising(n, seed, xi, fill, mass_spread, events):
    radius = min(np.sqrt(fill / (n * np.pi)) * 0.8, 0.1)  # few large discs can jam random placement
    masses = np.exp(mass_spread * np.random.default_rng(seed).uniform(-1, 1, n))
    s = gas(n, radius, seed=seed, masses=masses, restitution=xi)
    e0 = s.kinetic_energy()
    last = -np.inf
    for frame in s.frames(0.02, until_time=1.0, max_events=events):
        t = frame.events.t
        assert np.all(np.diff(t) >= 0)  # event times never decrease
        assert t.size == 0 or (t[0] >= last and t[-1] <= frame.time)
        last = frame.time
        pos = frame.positions
        assert np.isfinite(pos).all()
        assert (pos >= radius * (1 - 1e-9)).all() and (pos <= 1 - radius * (1 - 1e-9)).all()
        assert sim.overlapping_pairs(pos, s.radii, s.box, tolerance=1e-9)[1] == 0
    if xi == 1.0:
        assert s.kinetic_energy() == pytest.approx(e0, rel=1e-12)
    else:
        assert s.kinetic_energy() <= e0 * (1 + 1e-12)


def test_the_same_seed_gives_the_same_trajectory_however_the_run_is_cut():
    a = gas(400, 0.01, seed=7)
    b = gas(400, 0.01, seed=7)
    a.run(collisions_per_disc=20)
    # The same run in frames, with tiny event buffers, in several calls.
    t_end = a.time
    list(b.frames(0.013, until_time=t_end / 2, buffer=8))
    b.run(collisions_per_disc=20)
    assert b.time == a.time
    assert np.array_equal(a.positions, b.positions)
    assert np.array_equal(a.velocities, b.velocities)
    assert np.array_equal(a.collision_counts, b.collision_counts)


def test_logged_events_match_the_counters_and_sit_where_the_contact_is():
    s = gas(300, 0.012, seed=11)
    frames = list(s.frames(0.02, collisions_per_disc=10, buffer=64))
    events = sim.Events.concatenate([f.events for f in frames])
    pair = events.kind == sim.Events.PAIR
    assert pair.sum() == s.pair_collisions and (~pair).sum() == s.wall_collisions
    counts = np.bincount(np.concatenate([events.i, events.j[pair]]), minlength=s.n)
    assert np.array_equal(counts, s.collision_counts)
    assert np.all(events.impulse > 0)
    # Wall contacts lie on their wall; pair contacts (midpoints of two equal
    # discs) at least one radius from every wall.
    wall, point = events.j[~pair], events.point[~pair]
    vertical = wall < 2
    assert np.array_equal(point[vertical, 0], np.where(wall[vertical] == 0, 0.0, 1.0))
    assert np.array_equal(point[~vertical, 1], np.where(wall[~vertical] == 2, 0.0, 1.0))
    inside = events.point[pair]
    assert (inside >= 0.012 * (1 - 1e-9)).all() and (inside <= 1 - 0.012 * (1 - 1e-9)).all()


def test_clock_rebasing_keeps_absolute_time_and_sorting_keeps_caller_order():
    n = 200
    # Masses tell every disc apart. (s.masses and s.radii are kept in the
    # caller's order and never read back from the engine: comparing those
    # could not fail.)
    masses = 1.0 + np.arange(n)
    s = gas(n, 0.01, seed=5, masses=masses, sort_interval=500)
    s.run(until_time=3.0)
    assert s.sorts > 5
    assert s.time == pytest.approx(3.0, rel=1e-15, abs=0)
    st = s._st
    # Sorting did renumber the discs (else the mapping is not exercised)...
    assert not np.array_equal(st.ident, np.arange(n))
    # ...each record still carries the mass of the caller's disc it is mapped to...
    assert np.array_equal(st.event["m"], masses[st.ident])
    # ...and the velocities handed back pair with the right masses: an elastic
    # run keeps its energy, which a shuffled mapping would not.
    assert s.kinetic_energy() == pytest.approx(s.initial_kinetic_energy, rel=1e-12)
    s.run(until_time=1e6 + 0.5, max_events=2000)
    assert s.time <= 1e6 + 0.5


@pytest.mark.parametrize("n", [5, 64, 700, 5000])
def test_runner_up_is_the_second_earliest_event_when_every_level_is_searched(n):
    keys = np.random.default_rng(n).exponential(size=n)
    offsets, size = tree_levels(n)
    tree_t, tree_i = np.empty(size), np.empty(size, np.int64)
    queue_build(tree_t, tree_i, offsets, keys)
    assert tree_i[0] == np.argmin(keys)
    assert runner_up(tree_t, tree_i, offsets, len(offsets) - 1) == np.argsort(keys)[1]
    assert runner_up(tree_t, tree_i, offsets, 0) == -1


def test_runner_up_in_the_top_levels_is_the_best_outside_the_roots_bottom_subtree():
    n = 5000
    keys = np.random.default_rng(3).exponential(size=n)
    offsets, size = tree_levels(n)
    tree_t, tree_i = np.empty(size), np.empty(size, np.int64)
    queue_build(tree_t, tree_i, offsets, keys)
    depth = len(offsets) - 1
    winner = np.argmin(keys)
    for levels in range(1, depth + 1):
        # Leaves sharing the root's node at level `levels` are not searched.
        span = 8 ** (depth - levels)
        outside = np.ones(n, bool)
        outside[winner // span * span : winner // span * span + span] = False
        expected = np.flatnonzero(outside)[np.argmin(keys[outside])]
        assert runner_up(tree_t, tree_i, offsets, levels) == expected


def test_default_lookahead_starts_at_the_threshold():
    assert gas(LOOKAHEAD_FROM, 0.0005, seed=1)._st.params[0]["lookahead"] == LOOKAHEAD_LEVELS
    assert gas(LOOKAHEAD_FROM - 1, 0.0005, seed=1)._st.params[0]["lookahead"] == 0


def test_cell_lists_and_labels_stay_consistent_through_crossings_and_re_basing():
    s = gas(3000, 0.004, seed=4, sort_interval=3000)
    s.run(collisions_per_disc=15)
    assert s.sorts >= 10
    st = s._st
    ncx, ncy = st.params[0]["ncx"], st.params[0]["ncy"]
    event, disc = st.event, st.disc
    assert np.array_equal(event["cell"], event["cy"] * ncx + event["cx"])
    assert (event["cx"] >= 0).all() and (event["cx"] < ncx).all()
    assert (event["cy"] >= 0).all() and (event["cy"] < ncy).all()
    # Every disc is listed once, in the list of the cell it is labelled with...
    seen = np.zeros(s.n, int)
    for c in range(ncx * ncy):
        j = st.head[c]
        while j >= 0:
            assert event["cell"][j] == c
            seen[j] += 1
            j = disc["next"][j]
    assert (seen == 1).all()
    # ...and that cell holds its centre (up to round-off at a boundary).
    width, height = st.params[0]["cell_width"], st.params[0]["cell_height"]
    x = disc["x"] + disc["vx"] * (st.clock[0]["now"] - disc["t"])
    y = disc["y"] + disc["vy"] * (st.clock[0]["now"] - disc["t"])
    slack = 1e-9
    assert (x >= event["cx"] * width - slack).all() and (x <= (event["cx"] + 1) * width + slack).all()
    assert (y >= event["cy"] * height - slack).all() and (y <= (event["cy"] + 1) * height + slack).all()
    # Scheduled partners are real discs.
    pair = event["kind"] == EV_PAIR
    assert ((event["partner"][pair] >= 0) & (event["partner"][pair] < s.n)).all()


def test_prefetching_the_next_event_leaves_the_trajectory_unchanged():
    runs = [gas(3000, 0.004, seed=9, lookahead=k) for k in (0, 3)]
    for s in runs:
        s.run(collisions_per_disc=20)
    assert runs[0].events == runs[1].events
    assert np.array_equal(runs[0].positions, runs[1].positions)
    assert np.array_equal(runs[0].velocities, runs[1].velocities)


@pytest.mark.parametrize(
    "setting", [dict(cell_size=0.008), dict(cell_size=0.03), dict(sort_interval=0), dict(sort_interval=300)]
)
def test_cell_size_and_re_basing_change_the_speed_only(setting):
    """The engine's settings choose how events are found, not which: the same
    gas reaches the same state, to the round-off chaos has grown by then."""
    runs = [gas(3000, 0.004, seed=9, **engine) for engine in ({}, setting)]
    for s in runs:
        s.run(collisions_per_disc=2)
        assert abs(s.kinetic_energy() / s.initial_kinetic_energy - 1) < 1e-13 and s.max_overlap < 1e-12
    assert runs[0].pair_collisions == runs[1].pair_collisions
    assert np.abs(runs[0].positions - runs[1].positions).max() < 1e-9


@pytest.mark.slow
def test_ten_million_elastic_collisions_keep_energy_and_never_overlap():
    s = gas(2000, 0.005, seed=2)
    e0 = s.kinetic_energy()
    s.run(collisions_per_disc=10_000)
    assert s.pair_collisions == 10_000_000
    assert s.sorts > 1000  # the clock was re-based and discs renumbered many times
    assert abs(s.kinetic_energy() / e0 - 1) < 1e-12
    assert s.max_overlap < 1e-9
    assert sim.overlapping_pairs(s.positions, s.radii, s.box, tolerance=1e-9)[1] == 0
