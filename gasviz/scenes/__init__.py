"""The scenes of the study, one per problem."""

from .base import RunInterrupted, Scene, run_scene
from .crater import CraterScene
from .gas import DissipationScene, EquilibriumScene, MixtureScene

SCENES = {scene.name: scene for scene in (EquilibriumScene, MixtureScene, DissipationScene, CraterScene)}

__all__ = ["SCENES", "CraterScene", "DissipationScene", "EquilibriumScene", "MixtureScene", "RunInterrupted",
           "Scene", "run_scene"]
