"""Statistical physics: the Maxwell-Boltzmann law and equipartition."""

import numpy as np
import pytest
from scipy import stats

import sim

from .helpers import gas


def maxwell_cdf(v, m, kT):
    """Cumulative 2D Maxwell-Boltzmann speed distribution."""
    return 1.0 - np.exp(-m * v**2 / (2 * kT))


def test_speeds_relax_from_a_delta_to_maxwell_boltzmann():
    n, m = 2000, 10.0
    s = gas(n, 0.004, seed=21, masses=m, speed=1.0)
    kT = s.kinetic_energy() / n  # 2D: mean kinetic energy per disc is kT
    assert stats.kstest(sim.speeds(s.velocities), maxwell_cdf, args=(m, kT)).pvalue < 1e-10
    pooled = []
    for target in (30, 35, 40, 45, 50):  # snapshots 5 collisions per disc apart
        s.run(collisions_per_disc=target)
        pooled.append(sim.speeds(s.velocities))
    # KS on one snapshot: pooled snapshots are not independent samples.
    result = stats.kstest(pooled[-1], maxwell_cdf, args=(m, kT))
    assert result.pvalue > 0.01
    assert np.mean(np.concatenate(pooled)) == pytest.approx(np.sqrt(np.pi * kT / (2 * m)), rel=0.02)


def test_a_mixture_shares_kT_between_light_and_heavy_discs():
    n = 2000
    species = np.arange(n) % 2
    masses = np.where(species == 0, 1.0, 4.0)
    s = gas(n, 0.004, seed=22, masses=masses, speed=1.0, species=species)
    assert s.kinetic_energy(by_species=True)[1] == pytest.approx(4 * s.kinetic_energy(by_species=True)[0])
    light, heavy, ratio = [], [], []
    for target in range(20, 70, 5):
        s.run(collisions_per_disc=target)
        ke = s.kinetic_energy(by_species=True)
        light.append(ke[0] / (n // 2))
        heavy.append(ke[1] / (n // 2))
        speed = sim.speeds(s.velocities)
        ratio.append(speed[species == 0].mean() / speed[species == 1].mean())
    kT = s.kinetic_energy() / n
    # Mean kinetic energy per disc: exponential with mean kT, so the relative
    # error of the pooled mean is about 1/sqrt(10 * 1000 / 2) per species.
    assert np.mean(light) == pytest.approx(kT, rel=0.04)
    assert np.mean(heavy) == pytest.approx(kT, rel=0.04)
    # Mean speed goes as 1/sqrt(m): light discs twice as fast. One snapshot's
    # ratio has a relative error of about 2.3 %; ten pooled, under 1 %.
    assert np.mean(ratio) == pytest.approx(2.0, rel=0.03)


def test_wall_pressure_agrees_with_the_collision_virial():
    """Two routes to the pressure of one equilibrium state must agree:
    the walls' momentum flux, and N kT / A plus the collisional virial over 2 A t.
    The box for centres is (L - 2r)^2, which the virial route has to use too."""
    n, r = 1500, 0.006
    s = gas(n, r, seed=23)
    s.run(collisions_per_disc=10)
    t0, impulse0, virial0 = s.time, s.wall_impulse, s.virial
    s.run(collisions_per_disc=60)
    elapsed = s.time - t0
    kT = s.kinetic_energy() / n
    p_wall = sim.wall_pressure(s.wall_impulse - impulse0, elapsed, (1 - 2 * r, 1 - 2 * r))
    area = (1 - 2 * r) ** 2
    p_virial = (n * kT + (s.virial - virial0) / (2 * elapsed)) / area
    assert p_wall == pytest.approx(p_virial, rel=0.03)
