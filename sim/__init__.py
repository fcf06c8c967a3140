"""sim: event-driven molecular dynamics of hard discs in a box with walls or periodic sides."""

from .observables import kinetic_energies, speeds, sum_by_species, wall_pressure
from .placement import lattice_positions, overlapping_pairs, random_positions
from .frame import Events, Frame
from .simulation import Simulation, StopReason
from .warmup import load_kernels

__version__ = "0.2.0"  # gasviz's too: the two are one distribution (pyproject.toml reads it here)

__all__ = [
    "Events",
    "Frame",
    "Simulation",
    "StopReason",
    "kinetic_energies",
    "lattice_positions",
    "load_kernels",
    "overlapping_pairs",
    "random_positions",
    "speeds",
    "sum_by_species",
    "wall_pressure",
]
