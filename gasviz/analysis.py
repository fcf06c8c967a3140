"""Analysis kept apart from the dynamics: laws to compare with, crater measures."""

import numpy as np
from scipy import stats


def maxwell_cdf(v, mass, kT):
    """Cumulative 2D Maxwell-Boltzmann speed distribution."""
    return 1.0 - np.exp(-mass * np.asarray(v) ** 2 / (2.0 * kT))


def maxwell_pdf(v, mass, kT):
    """2D Maxwell-Boltzmann speed density p(v) = (m v / kT) exp(-m v^2 / 2kT)."""
    v = np.asarray(v)
    return mass * v / kT * np.exp(-mass * v**2 / (2.0 * kT))


def maxwell_ks(speeds, mass, kT):
    """Kolmogorov-Smirnov distance of `speeds` from the 2D Maxwell law at kT."""
    return float(stats.kstest(speeds, maxwell_cdf, args=(mass, kT)).statistic)
