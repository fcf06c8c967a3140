"""The scenes of the study, one per problem."""

from .base import RunInterrupted, Scene, run_scene
from .crater import CraterScene
from .gas import DissipationScene, EquilibriumScene, MixtureScene

__all__ = ["CraterScene", "DissipationScene", "EquilibriumScene", "MixtureScene", "RunInterrupted", "Scene",
           "run_scene"]
