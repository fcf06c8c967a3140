"""sim: event-driven molecular dynamics of hard discs in a walled box."""

from .observables import kinetic_energies, speeds, sum_by_species, wall_pressure
from .placement import lattice_positions, overlapping_pairs, random_positions
from .simulation import Events, Frame, Simulation, StopReason

__all__ = [
    "Events", "Frame", "Simulation", "StopReason", "kinetic_energies", "lattice_positions",
    "overlapping_pairs", "random_positions", "speeds", "sum_by_species", "wall_pressure",
]
