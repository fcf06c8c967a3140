"""Driven walls' building blocks: the counter-based draws (sim.draws) and the
thermal wall's outgoing velocities, the vibrating floor's contact time
(sim.driven) against a brute-force search."""

import math

import numpy as np
import pytest
from numba import njit
from scipy import stats

from sim.draws import thermal_velocity, uniform
from sim.driven import floor_gap, vibrating_floor_time
from sim.field import reach_time


@njit(cache=True)
def uniforms(seed, discs, counts, k):
    out = np.empty(discs.shape[0])
    for n in range(discs.shape[0]):
        out[n] = uniform(seed, discs[n], counts[n], k)
    return out


@njit(cache=True)
def thermal_velocities(seed, n, kT, mass, nx, ny):
    out = np.empty((n, 2))
    for i in range(n):
        out[i] = thermal_velocity(seed, i % 97, i // 97, kT, mass, nx, ny)
    return out


def test_draws_are_uniform_repeatable_and_unrelated_across_keys():
    discs, counts = np.repeat(np.arange(1000), 100), np.tile(np.arange(100), 1000)
    u = uniforms(7, discs, counts, 0)
    assert np.all((u > 0.0) & (u <= 1.0))
    assert stats.kstest(u, "uniform").pvalue > 1e-3
    assert np.array_equal(u, uniforms(7, discs, counts, 0))  # a pure function of its key
    # Keys one part apart (the next count, the next disc, the next draw, the next seed) give unrelated draws.
    for other in (
        uniforms(7, discs, counts + 1, 0),
        uniforms(7, discs + 1, counts, 0),
        uniforms(7, discs, counts, 1),
        uniforms(8, discs, counts, 0),
    ):
        assert abs(np.corrcoef(u, other)[0, 1]) < 4.0 / math.sqrt(len(u))
        assert stats.kstest(u - other, stats.triang(0.5, loc=-1.0, scale=2.0).cdf).pvalue > 1e-3


@pytest.mark.parametrize("normal", [(0.0, 1.0), (-1.0, 0.0), (0.6, -0.8)])
def test_a_thermal_wall_sends_discs_off_with_the_flux_weighted_maxwell_law(normal):
    kT, mass = 2.5, 4.0
    v = thermal_velocities(3, 200_000, kT, mass, *normal)
    nx, ny = normal
    along, across = v @ np.array([nx, ny]), v @ np.array([-ny, nx])
    assert along.min() > 0.0  # every disc leaves into the box
    # Normal speed: density (m v / kT) exp(-m v^2 / 2 kT), a Rayleigh law of scale sqrt(kT / m).
    scale = math.sqrt(kT / mass)
    assert stats.kstest(along, stats.rayleigh(scale=scale).cdf).pvalue > 1e-3
    assert stats.kstest(across, stats.norm(scale=scale).cdf).pvalue > 1e-3
    # The flux-weighted mean normal speed: sqrt(pi kT / 2 m).
    assert along.mean() == pytest.approx(math.sqrt(math.pi * kT / (2.0 * mass)), rel=0.01)


@njit(cache=True)
def floor_times(cases, horizon):
    out = np.empty(cases.shape[0])
    for n in range(cases.shape[0]):
        y, vy, g, r, a, w, t0 = cases[n]
        out[n] = vibrating_floor_time(y, vy, g, r, a, w, t0, horizon)
    return out


@njit(cache=True)
def brute_force(cases, horizon, steps):
    """The first grid time where the gap f has fallen to 0 or below while closing (a sign change of f
    between grid points), refined by bisection; inf if none; and the smallest f on the grid before it."""
    first = np.full(cases.shape[0], np.inf)
    least = np.full(cases.shape[0], np.inf)
    h = horizon / steps
    for n in range(cases.shape[0]):
        y, vy, g, r, a, w, t0 = cases[n]
        f0, _ = floor_gap(y, vy, g, r, a, w, t0, 0.0)
        for k in range(1, steps + 1):
            f1, _ = floor_gap(y, vy, g, r, a, w, t0, k * h)
            if f1 <= 0.0 < f0:
                lo, hi = (k - 1) * h, k * h
                for _ in range(80):
                    mid = 0.5 * (lo + hi)
                    if floor_gap(y, vy, g, r, a, w, t0, mid)[0] > 0.0:
                        lo = mid
                    else:
                        hi = mid
                first[n] = hi
                break
            least[n] = min(least[n], f1)
            f0 = f1
    return first, least


def test_the_vibrating_floor_is_met_when_brute_force_meets_it_never_missed_never_early():
    """10^5 discs above floors whose amplitude and frequency each span four decades (with gravity and
    without), thrown up or down: the contact time against a search on a grid of 4 000 steps over the
    horizon, refined by bisection."""
    rng = np.random.default_rng(11)
    n = 100_000
    amplitude = 10.0 ** rng.uniform(-4.0, 0.0, n)
    omega = 10.0 ** rng.uniform(-1.0, 3.0, n)
    g = np.where(rng.random(n) < 0.5, 1.0, 0.0)
    r = 10.0 ** rng.uniform(-3.0, -1.0, n)
    y = r + amplitude + 10.0 ** rng.uniform(-4.0, 0.0, n)  # above the floor's highest point
    vy = rng.normal(0.0, 1.0, n)
    t0 = rng.uniform(0.0, 100.0, n)
    cases = np.column_stack([y, vy, g, r, amplitude, omega, t0])
    horizon = 2.0
    found = floor_times(cases, horizon)
    first, least = brute_force(cases, horizon, 4000)
    seen = np.isfinite(first)
    assert seen.sum() > 0.5 * n and (~seen).sum() > 0.01 * n  # both kinds of case are many
    # Never missed: wherever the grid sees a contact, one is found, and not after it.
    assert np.all(found[seen] <= first[seen] + 1e-12)
    # Never early: wherever one is found, the disc touches the floor then (within round-off of its size),
    # closing on it.
    hit = np.isfinite(found)
    gaps = np.array([floor_gap(*case, t) for case, t in zip(cases[hit], found[hit])])
    scale = (r + amplitude + y)[hit]
    assert np.all(gaps[:, 0] <= 1.001e-12 * scale) and np.all(gaps[:, 0] >= -1e-9 * scale)
    assert np.all(gaps[:, 1] < 0.0)
    # The same times, to round-off, but where the grid is too coarse for a fast floor (one that passes a
    # disc and falls back between two of its points): there the disc is met earlier, and is into the
    # floor just after.
    close = np.abs(found[seen] - first[seen]) <= 1e-9 * (1.0 + first[seen])
    assert close.mean() > 0.98
    for case, t, later in zip(cases[seen][~close], found[seen][~close], first[seen][~close]):
        assert floor_gap(*case, t + 1e-6 * (later - t))[0] < 0.0
    # And where none is found, the grid's closest approach stays above the floor.
    assert np.all(least[~hit] > 0.0)


def test_a_disc_resting_on_a_rising_floor_meets_it_now_and_one_leaving_does_not():
    # On the floor at its lowest point, the floor about to rise: the gap closes at once.
    r, a, w = 0.01, 0.001, 50.0
    t0 = 1.5 * math.pi / w  # sin = -1: the floor at its lowest, rising next
    assert vibrating_floor_time(r - a, 0.0, 1.0, r, a, w, t0, 1.0) == pytest.approx(0.0, abs=1e-6)
    # Leaving it faster than it rises: next met on the way down.
    t = vibrating_floor_time(r - a, 1.0, 1.0, r, a, w, t0, 5.0)
    assert 1.9 < t < 2.1


@njit(cache=True)
def reach_times(cases):
    out = np.empty(cases.shape[0])
    for n in range(cases.shape[0]):
        x, v, a, target, toward = cases[n]
        out[n] = reach_time(x, v, a, target, toward)
    return out


def test_a_parabola_reaches_a_line_at_the_first_root_ahead_to_round_off():
    """10^5 random flights (speeds and accelerations over eight decades, distances over seven): the time puts the
    coordinate on the line to round-off of the larger of its terms, and no earlier root lies ahead."""
    from fractions import Fraction

    rng = np.random.default_rng(5)
    n = 100_000
    toward = np.where(rng.random(n) < 0.5, 1.0, -1.0)
    x = rng.uniform(-1.0, 1.0, n)
    target = x + toward * 10.0 ** rng.uniform(-6.0, 1.0, n)
    v = rng.choice([-1.0, 1.0], n) * 10.0 ** rng.uniform(-5.0, 3.0, n)
    a = rng.choice([-1.0, 1.0, 0.0], n) * 10.0 ** rng.uniform(-5.0, 3.0, n)
    t = reach_times(np.column_stack([x, v, a, target, toward]))
    h, u, b = toward * (target - x), toward * v, toward * a
    # In exact arithmetic: reached iff the speed towards it stays real (u^2 + 2 b h >= 0) and it gets there
    # going forwards (moving towards it, or pulled back to it).
    reachable = (u * u + 2.0 * b * h >= 0.0) & ((u > 0.0) | (b > 0.0))
    assert np.array_equal(np.isfinite(t), reachable)
    hit = np.flatnonzero(reachable)
    residual = h[hit] - u[hit] * t[hit] - 0.5 * b[hit] * t[hit] ** 2
    size = np.abs(h[hit]) + np.abs(u[hit] * t[hit]) + np.abs(0.5 * b[hit] * t[hit] ** 2)
    assert np.all(np.abs(residual) <= 1e-14 * size)
    assert np.all(t[hit] >= 0.0)
    # The first root ahead: where two roots lie ahead (decelerating towards it), the smaller, checked exactly.
    both = hit[(u[hit] > 0.0) & (b[hit] < 0.0)][:200]
    for k in both:
        uk, bk = Fraction(float(u[k])), Fraction(float(b[k]))
        tk = Fraction(float(t[k]))
        # Before it turns back (at u / -b): the later root is on its way back, after it turned.
        assert tk <= uk / -bk * (1 + Fraction(1, 10**12))
    # At or a hair past it and moving on: met now.
    assert reach_time(1.0 + 1e-17, 2.0, -1.0, 1.0, 1.0) == 0.0
    assert reach_time(0.0, -1.0, 0.0, 0.0, -1.0) == 0.0
    # Thrown away from it and pulled back: after 2 v / g.
    assert reach_time(0.0, 3.0, -1.0, 0.0, -1.0) == pytest.approx(6.0, rel=1e-15)
