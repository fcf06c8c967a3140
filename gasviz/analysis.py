"""Analysis kept apart from the dynamics: laws to compare with, crater measures."""

import math

import numpy as np

trapezoid = getattr(np, "trapezoid", None) or np.trapz  # numpy 2 renamed it

# Mean of the Kolmogorov distribution (sqrt(pi/2) ln 2): the KS distance of n
# exact samples from their own law is about this over sqrt(n); the noise floor.
KS_NOISE = 0.8687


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


def summarize(rows, keys, values):
    """Rows (dicts) grouped by the values of `keys`, in order of first appearance:
    for each group its number of runs and, for each of `values`, the mean, the
    standard deviation over the runs (ddof 1; nan for a single run: no spread
    can be told from one) and the standard error of the mean."""
    groups = {}
    for row in rows:
        groups.setdefault(tuple(row[k] for k in keys), []).append(row)
    table = []
    for key, group in groups.items():
        entry = dict(zip(keys, key), runs=len(group))
        for v in values:
            x = np.array([g[v] for g in group], float)
            std = float(x.std(ddof=1)) if len(x) > 1 else math.nan
            entry.update({v: float(x.mean()), f"{v}_std": std, f"{v}_sem": std / math.sqrt(len(x))})
        table.append(entry)
    return table
