"""The scenes of the study, one per problem."""

from .atmosphere import AtmosphereScene
from .base import Scene
from .running import RunInterrupted, run_scene
from .brazil import BrazilNutScene
from .cooling import CoolingScene
from .crater import CraterScene
from .gas import DissipationScene, EquilibriumScene, MixtureScene

SCENES = {
    scene.name: scene
    for scene in (
        EquilibriumScene,
        MixtureScene,
        DissipationScene,
        CraterScene,
        CoolingScene,
        AtmosphereScene,
        BrazilNutScene,
    )
}

__all__ = [
    "SCENES",
    "AtmosphereScene",
    "BrazilNutScene",
    "CoolingScene",
    "CraterScene",
    "DissipationScene",
    "EquilibriumScene",
    "MixtureScene",
    "RunInterrupted",
    "Scene",
    "run_scene",
]
