"""Observables computed from a state snapshot: energies and speeds, by species."""

import numpy as np


def speeds(velocities):
    """Speed of each disc."""
    return np.hypot(velocities[:, 0], velocities[:, 1])


def kinetic_energies(velocities, masses):
    """Kinetic energy of each disc."""
    return 0.5 * masses * np.einsum("ij,ij->i", velocities, velocities)


def sum_by_species(values, species):
    """Sum of `values` for each species label, as {label: sum}."""
    labels, inverse = np.unique(species, return_inverse=True)
    sums = np.bincount(inverse, weights=values, minlength=len(labels))
    return {int(s): float(v) for s, v in zip(labels, sums)}


def wall_pressure(wall_impulse, elapsed, box):
    """Pressure on the walls: normal momentum given to them per unit time and
    unit length of wall (the 2D force per length)."""
    return wall_impulse / (elapsed * 2.0 * (box[0] + box[1]))
