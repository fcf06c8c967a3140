"""What a run hands back: the collisions between two frames, and a frame."""

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .observables import kinetic_energies, speeds
from .state import F_IMPULSE, F_PX, F_PY, F_TIME, G_I, G_J, G_KIND, LOG_PAIR, LOG_WALL, empty_log


@dataclass(frozen=True)
class Events:
    """Collisions processed between two frames, in time order.

    kind is LOG_PAIR (0) or LOG_WALL (1); j is the partner disc for pairs and
    the wall (0: x = 0, 1: x = Lx, 2: y = 0, 3: y = Ly) for walls; point is the
    contact point; impulse the size of the normal impulse exchanged.
    """

    t: np.ndarray
    kind: np.ndarray
    i: np.ndarray
    j: np.ndarray
    point: np.ndarray
    impulse: np.ndarray

    PAIR = LOG_PAIR
    WALL = LOG_WALL

    def __len__(self):
        return len(self.t)

    @classmethod
    def from_log(cls, logf, logi):
        return cls(
            logf[:, F_TIME].copy(),
            logi[:, G_KIND].astype(np.int8),
            logi[:, G_I].copy(),
            logi[:, G_J].copy(),
            logf[:, [F_PX, F_PY]].copy(),
            logf[:, F_IMPULSE].copy(),
        )

    @classmethod
    def concatenate(cls, parts):
        if not parts:
            return cls.from_log(*empty_log(0))
        return cls(
            *(np.concatenate([getattr(p, f) for p in parts]) for f in ("t", "kind", "i", "j", "point", "impulse"))
        )


@dataclass(frozen=True)
class Frame:
    """The state at one frame time, and the collisions since the previous frame.

    Every array is the frame's own or read-only: a frame can be handed to
    another thread while the simulation goes on."""

    index: int
    time: float
    positions: np.ndarray
    velocities: np.ndarray
    events: Events
    masses: np.ndarray
    species: np.ndarray
    pair_collisions: int  # since the start of the simulation
    events_left_out: int = 0  # collisions of the frame beyond Simulation.frames' frame_events

    # Computed once: the recorder and the scenes' observables share them.
    @cached_property
    def speeds(self):
        """|v| of each disc."""
        return speeds(self.velocities)

    @cached_property
    def kinetic_energies(self):
        """m v^2 / 2 of each disc."""
        return kinetic_energies(self.velocities, self.masses)
