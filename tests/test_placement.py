"""Placement without overlaps."""

import numpy as np
import pytest

import sim


@pytest.mark.parametrize(
    "n, radius, region",
    [
        (5000, 0.003, (0.0, 0.0, 1.0, 1.0)),
        (2000, 0.006, (0.0, 0.2, 1.0, 0.7)),
    ],
)
def test_random_positions_do_not_overlap_and_stay_in_the_region(n, radius, region):
    pos = sim.random_positions(n, radius, region=region, seed=3)
    assert pos.shape == (n, 2)
    x0, y0, x1, y1 = region
    assert (pos[:, 0] >= x0 + radius).all() and (pos[:, 0] <= x1 - radius).all()
    assert (pos[:, 1] >= y0 + radius).all() and (pos[:, 1] <= y1 - radius).all()
    assert sim.overlapping_pairs(pos, np.full(n, radius), (1.0, 1.0), tolerance=0.0)[1] == 0


def test_random_positions_reach_half_packing_and_are_uniform():
    n = 2000
    radius = np.sqrt(0.5 * 0.5 / (n * np.pi))  # packing 0.5 of the lower half
    pos = sim.random_positions(n, radius, region=(0, 0, 1, 0.5), seed=4)
    assert sim.overlapping_pairs(pos, np.full(n, radius), (1.0, 1.0), tolerance=0.0)[1] == 0
    counts = np.histogram(pos[:, 0], bins=4, range=(0, 1))[0]
    assert counts.min() > 0.9 * n / 4


def test_random_positions_are_reproducible_from_the_seed():
    a = sim.random_positions(100, 0.01, seed=9)
    assert np.array_equal(a, sim.random_positions(100, 0.01, seed=9))
    assert not np.array_equal(a, sim.random_positions(100, 0.01, seed=10))


def test_random_positions_refuse_unreachable_packings():
    with pytest.raises(ValueError, match="use lattice_positions"):
        sim.random_positions(1000, 0.015, seed=1)  # 0.71 of the box
    with pytest.raises(ValueError, match="placed only"):
        sim.random_positions(1000, 0.012, seed=1, max_attempts=5000)
    with pytest.raises(ValueError, match="does not fit"):
        sim.random_positions(1, 0.6)
    with pytest.raises(ValueError, match="n must be a non-negative integer"):
        sim.random_positions(-3, 0.01)


@pytest.mark.parametrize("fraction", [0.6, 0.8, 0.85])
def test_lattice_positions_reach_dense_packings(fraction):
    n = 3000
    radius = np.sqrt(fraction / (n * np.pi))
    pos = sim.lattice_positions(n, radius, seed=2)
    assert pos.shape == (n, 2)
    assert (pos >= radius).all() and (pos <= 1 - radius).all()
    assert sim.overlapping_pairs(pos, np.full(n, radius), (1.0, 1.0), tolerance=0.0)[1] == 0


def test_lattice_positions_refuse_impossible_packings():
    with pytest.raises(ValueError, match="do not fit"):
        sim.lattice_positions(3000, np.sqrt(0.95 / (3000 * np.pi)))


def test_the_overlap_check_finds_every_overlapping_pair_and_only_those():
    rng = np.random.default_rng(5)
    n = 3000
    pos, radii = rng.random((n, 2)), rng.uniform(0.002, 0.01, n)
    d = np.hypot(*(pos[:, None, :] - pos[None, :, :]).transpose(2, 0, 1))
    i, j = np.nonzero(np.triu(d < radii[:, None] + radii[None, :], 1))  # all pairs, the plain way
    found, count = sim.overlapping_pairs(pos, radii, (1.0, 1.0), limit=10 * n, tolerance=0.0)
    assert count == len(i) > 100
    assert set(map(tuple, found.tolist())) == set(zip(i.tolist(), j.tolist()))  # each once, as (i < j)


def test_discs_start_in_cell_order_and_are_read_back_in_the_callers():
    from sim.cells import sort_by_label

    labels = np.array([3, 0, 2, 0, 3, 1, 0])
    order, start = sort_by_label(labels, 4)
    assert order.tolist() == [1, 3, 6, 5, 2, 0, 4] and start.tolist() == [0, 3, 4, 5, 7]  # stable
    n, radius = 2000, 0.005
    pos = sim.random_positions(n, radius, seed=3)
    vel = np.random.default_rng(4).normal(size=(n, 2))
    s = sim.Simulation(pos, vel, radius, np.linspace(1, 2, n))
    cells = s._st.event["cell"]
    assert (np.diff(cells) >= 0).all() and not (s._st.ident == np.arange(n)).all()
    assert np.array_equal(s.positions, pos) and np.array_equal(s.velocities, vel)
    assert np.array_equal(s._st.event["m"], np.linspace(1, 2, n)[s._st.ident])
