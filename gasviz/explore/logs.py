"""What the notebook app keeps of its runs as they go: each part's frames for
the panel (PartLog), each run's scene, parameters and changes (RunLog), and
the numbers a session file writes them with."""

import json

import numpy as np

from ..recording.record import frame_scalars, recording_id


class PartLog:
    """What the panel needs of one simulation, frame by frame, kept as the run goes.
    Its lists grow on the run's thread; `times` last, so that a reader taking
    len(times) frames finds every list that long."""

    def __init__(self, prefix, scene, simulation):
        self.prefix, self.scene = prefix, scene
        self.discs(simulation, {})
        self.changes_seen = 0
        self.times, self.positions, self.velocities, self.collisions, self.scalars = [], [], [], [], []

    def discs(self, simulation, species):
        """The discs as they are now (after a change that adds or removes some): masses, radii, species
        labels, and the names of the species present (the scene's and `species`, those changes brought)."""
        self.masses, self.radii, self.species = simulation.masses, simulation.radii, simulation.species
        present = set(np.unique(self.species).tolist())
        self.named = {s: name for s, name in {**self.scene.species, **species}.items() if s in present}

    def add(self, frame, run):
        if len(run.changes) != self.changes_seen:  # changes made since the last frame: the discs may differ
            self.discs(run.simulation, run.species)
            self.changes_seen = len(run.changes)
        self.positions.append(frame.positions.astype(np.float32))
        self.velocities.append(frame.velocities.astype(np.float32))
        self.collisions.append(run.simulation.collision_counts.astype(np.int32))
        self.scalars.append({k: float(v) for k, v in frame_scalars(self.scene, self.named, frame, run).items()})
        self.times.append(frame.time)

    def index_at(self, t):
        """The last frame at or before simulated time t (the first, before it; the last, for None)."""
        frames = len(self.times)
        if t is None:
            return frames - 1
        return max(int(np.searchsorted(self.times[:frames], t, side="right")) - 1, 0)


def toml_value(value):
    """A number, flag, text or table of them as TOML writes it (a float exactly: its repr)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(float(value))  # a numpy float's repr names its type
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k} = {toml_value(v)}" for k, v in value.items() if v is not None) + "}"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    return json.dumps(value) if isinstance(value, str) else str(value)


class RunLog:
    """One run of the explorer: its scene, recording, summary and each part's log; the parameters it
    ran with and the changes made to it (its session)."""

    def __init__(self, scene, name):
        self.scene = scene
        self.parameters = {}
        self.made = []
        self.name = name
        self.recording_id = recording_id(scene, name)  # the Recorder's, for the same scene and name
        self.parts = {}
        self.run = None  # the Run going on (or the last), whose discs a change acts on
        self.summary = None

    def part(self, prefix):
        if prefix not in self.parts:
            names = ", ".join(repr(p) for p in self.parts) or "none yet"
            raise ValueError(f"part must be one of the run's parts ({names}), got {prefix!r}")
        return self.parts[prefix]
