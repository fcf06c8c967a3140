"""Analysis kept apart from the dynamics: laws to compare with, crater measures.
Pure functions of arrays."""

import math

import numpy as np

trapezoid = getattr(np, "trapezoid", None) or np.trapz  # numpy 2 renamed it

# Mean of the Kolmogorov distribution (sqrt(pi/2) ln 2): the KS distance of n
# exact samples from their own law is about this over sqrt(n); the noise floor.
# Its standard deviation is sqrt(pi^2 / 12 - (pi / 2) ln^2 2).
KS_NOISE = 0.8687
KS_NOISE_STD = 0.2604


def maxwell_cdf(v, mass, kT):
    """Cumulative 2D Maxwell-Boltzmann speed distribution."""
    return 1.0 - np.exp(-mass * np.asarray(v) ** 2 / (2.0 * kT))


def maxwell_pdf(v, mass, kT):
    """2D Maxwell-Boltzmann speed density p(v) = (m v / kT) exp(-m v^2 / 2kT)."""
    v = np.asarray(v)
    return mass * v / kT * np.exp(-mass * v**2 / (2.0 * kT))


def maxwell_ks(speeds, mass, kT):
    """Kolmogorov-Smirnov distance of `speeds` from the 2D Maxwell law at kT:
    the largest gap between the empirical and the theoretical CDF. (The
    statistic alone: scipy's kstest also computes an exact p-value, which costs
    30 times more and is not needed for a running quality number.)"""
    cdf = maxwell_cdf(np.sort(speeds), mass, kT)
    n = len(cdf)
    if n == 0:
        return float("nan")
    steps = np.arange(1, n + 1) / n
    return float(max((steps - cdf).max(), (cdf - (steps - 1.0 / n)).max()))


def ks_p_value(distance, n):
    """The chance that n exact samples of a law lie at least `distance` from it
    (KS): Kolmogorov's limit law P(sqrt(n) D > x) = 2 sum_k (-1)^(k-1)
    exp(-2 k^2 x^2), at Stephens' x = (sqrt(n) + 0.12 + 0.11 / sqrt(n)) D,
    which is within 0.01 of the exact law from n = 40 and 0.002 from
    n = 1 000 (Stephens, J. R. Stat. Soc. B 32, 115, 1970)."""
    if n < 1 or not math.isfinite(distance):
        return float("nan")
    root = math.sqrt(n)
    x = (root + 0.12 + 0.11 / root) * distance
    if x < 0.2:  # the series converges slowly there; the chance is 1 to 1e-10
        return 1.0
    return float(min(1.0, max(0.0, 2.0 * sum((-1) ** (k - 1) * math.exp(-2.0 * k * k * x * x) for k in range(1, 101)))))


def maxwell_distance(speeds, mass, kT):
    """How far `speeds` are from the 2D Maxwell law at kT, beside the noise of
    as many exact samples: the KS distance, the mean and spread of the
    distance that sampling noise alone gives, and the chance of a distance
    this large from noise alone (see ks_p_value)."""
    n = len(speeds)
    distance = maxwell_ks(speeds, mass, kT)
    return {
        "ks": distance,
        "noise": KS_NOISE / math.sqrt(n) if n else None,
        "noise_std": KS_NOISE_STD / math.sqrt(n) if n else None,
        "p_value": ks_p_value(distance, n),
    }


def speed_kde(speeds, grid):
    """Gaussian KDE (scipy, Scott's bandwidth) of speeds, with the odd reflection
    at v = 0: p(v) = v g(v^2) vanishes linearly there, its odd extension is
    smooth, so kde(v) - kde(-v) has no boundary bias (the plain KDE leaks mass
    below 0, the even reflection doubles it at 0), and it is never negative."""
    from scipy.stats import gaussian_kde  # scipy.stats takes 0.6 s to import: only where a KDE is made

    kde = gaussian_kde(speeds)
    return kde(grid) - kde(-grid)


def kde_deviation(speeds, mass, kT, points=400):
    """(grid, KDE, Maxwell density, L2 norm of KDE - Maxwell)."""
    grid = np.linspace(0.0, 4.0 * math.sqrt(kT / mass), points)
    density = speed_kde(speeds, grid)
    law = maxwell_pdf(grid, mass, kT)
    return grid, density, law, float(np.sqrt(trapezoid((density - law) ** 2, grid)))


def displacements(start, positions):
    """How far each disc has moved from where it started."""
    return np.linalg.norm(np.asarray(positions) - start, axis=1)


def displaced(start, positions, distance):
    """How many discs have moved farther than `distance` from where they started."""
    return int((displacements(start, positions) > distance).sum())


def excavated_area(start, positions, radius, width=1.0, surface=0.5):
    """Area of the grid cells (side 4 `radius`) of the bed below `surface`
    (`width` across) that held discs at the start and hold none at the end."""
    side = 4 * radius
    shape = (math.ceil(width / side), math.ceil(surface / side))

    def occupied(points):
        inside = points[:, 1] < surface
        counts, _, _ = np.histogram2d(
            points[inside, 0], points[inside, 1], bins=shape, range=((0, shape[0] * side), (0, shape[1] * side))
        )
        return counts > 0

    return float((occupied(start) & ~occupied(np.asarray(positions))).sum() * side * side)


def crater_depth(start, radius, lowest):
    """How far below the bed's surface (the top of its highest disc at the
    start) the lowest point `lowest` reached; 0 if it stayed above."""
    return float(max(0.0, start[:, 1].max() + radius - lowest))


def mean_squared_displacement(path, most_lag=None):
    """Mean squared displacement of a path sampled at equal steps ((T, 2)
    positions): for each lag k from 0 to `most_lag` (default T // 4), the mean
    of |x(t + k) - x(t)|^2 over every origin t. Long lags have few origins; a
    quarter of the path keeps at least three quarters of them."""
    path = np.asarray(path, dtype=float)
    most_lag = len(path) // 4 if most_lag is None else min(most_lag, len(path) - 1)
    return np.array([np.mean(np.sum((path[k:] - path[: len(path) - k]) ** 2, axis=1)) for k in range(most_lag + 1)])


# ---- a cooling gas (the homogeneous cooling state) ----


def granular_temperature(velocities, masses):
    """kT of a gas's thermal motion: its kinetic energy in the frame of its
    centre of mass over the 2 (N - 1) degrees of freedom left once the total
    momentum is fixed (k = 1, two per disc in 2D). In a periodic box the
    momentum is fixed: E / N would read small gases 1 / N too cold."""
    velocities, masses = np.asarray(velocities), np.asarray(masses)
    drift = (masses[:, None] * velocities).sum(axis=0) / masses.sum()
    return float(0.5 * (masses * ((velocities - drift) ** 2).sum(axis=1)).sum() / (len(masses) - 1))


def fourth_cumulant(velocities):
    """a2 = <c^4> / (2 <c^2>^2) - 1 of 2D velocities (0 for Maxwell's law),
    with the snapshot's own <c^2>: a gas of N discs whose energy is fixed reads
    (1 + a2)(N / (N + 1)) - 1 (its energy is shared out, so no disc can hold
    more than all of it: a Maxwellian gas at fixed energy gives -1 / (N + 1),
    measured within 0.002 at N = 50 and 375), and the (N + 1) / N undoes it."""
    c2 = np.einsum("ij,ij->i", velocities, velocities)
    n = len(c2)
    return float((c2 @ c2) / n / (2.0 * c2.mean() ** 2) * (n + 1) / n - 1.0)


def beyond_thermal(velocities, thresholds):
    """The share of discs (of one mass) faster than each threshold in thermal
    speeds, c = v / sqrt(2 T / m) with T from their own <v^2>: Maxwell's law
    leaves exp(-c^2) beyond c, an overpopulated tail more."""
    c2 = np.einsum("ij,ij->i", velocities, velocities)
    c2 = c2 / c2.mean()
    return [float(np.mean(c2 > c * c)) for c in thresholds]


def shear_amplitude(positions, velocities, masses, box):
    """The longest transverse waves of the flow over their thermal noise: the
    momentum density's Fourier amplitude at k = 2 pi / L along each axis, of
    the velocity across that axis (v_y waves along x, v_x along y), over what
    N independent discs at the gas's temperature give. About 1 in a
    homogeneous gas; it grows as vortices form."""
    positions, velocities, masses = (np.asarray(a) for a in (positions, velocities, masses))
    power = []
    for along, across in ((0, 1), (1, 0)):
        phase = np.exp(2j * math.pi * positions[:, along] / box[along])
        power.append(abs(np.sum(masses * velocities[:, across] * phase)) ** 2)
    # |sum m v e^{ikx}|^2 of independent discs: sum m^2 <v_across^2> = sum m kT.
    noise = masses.sum() * granular_temperature(velocities, masses)
    return float(math.sqrt(np.mean(power) / noise)) if noise > 0 else float("nan")


def density_variance(counts):
    """The variance of the discs counted in the cells of a grid over their
    mean squared: how far the coarse-grained density strays from uniform
    (random placement: about 1 / discs per cell; clusters raise it)."""
    counts = np.asarray(counts, float)
    return float(counts.var() / counts.mean() ** 2)


def haff_slope(times, temperatures):
    """d(T^(-1/2)) / dt, fitted by least squares: constant in Haff's law, where
    it is zeta / (2 sqrt(T)) at any time (zeta, the cooling rate, goes as sqrt(T))."""
    return float(np.polyfit(np.asarray(times, float), np.asarray(temperatures, float) ** -0.5, 1)[0])


def batch_error(values, batches):
    """The standard error of the mean of `values` (in order, correlated from one to the next) by batch
    means: the spread of the means of `batches` consecutive stretches over sqrt(batches); None where
    fewer than two stretches of two values or more fit."""
    values = np.asarray(values, float)
    batches = min(batches, len(values) // 2)
    if batches < 2:
        return None
    means = [part.mean() for part in np.array_split(values, batches)]
    return float(np.std(means, ddof=1) / math.sqrt(batches))


def growth_rate(cooling, amplitudes):
    """d ln A / d ln(T0 / T): how fast amplitudes A grow as the gas cools
    (`cooling`: ln(T0 / T) at each), fitted by least squares."""
    return float(np.polyfit(np.asarray(cooling, float), np.log(np.asarray(amplitudes, float)), 1)[0])
