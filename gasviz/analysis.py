"""Analysis kept apart from the dynamics: laws to compare with, crater measures."""

import numpy as np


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
