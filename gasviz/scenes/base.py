"""What every scene shares: build a Simulation, run it frame by frame to its
stop rule, hand each frame to a recorder, and sum up the run."""

import time

import numpy as np

import sim


class Scene:
    """A scene: `build()` makes the Simulation; `stop` holds its stop rule (keyword
    arguments of Simulation.frames); `fps` frames per unit of simulated time;
    `species` names each species label; `observe()` adds the scene's own scalars
    to each frame; `summary()` its headline numbers. The class attributes say
    how a recording draws it (gasviz.record, gasviz.picture)."""

    name = "scene"
    title = ""  # what names this part of a scene made of several, in view titles
    species = {0: "discs"}
    plots = {}  # entity root of the scene's own time series -> the title of its view
    series = {}  # scalar entity -> its name in the plot's legend (default: the entity's last part)
    box_every = 1  # frames between recorded snapshots of the discs and histograms (the scalars: every frame)
    color = "species"  # the discs' colours by default: species, speed or displacement
    fields = False  # whether recordings show coarse-grained fields by default
    collisions = True  # whether recordings show the collisions by default
    maxwell = True  # whether the speed histograms are drawn beside the Maxwell-Boltzmann law
    temperature = "run"  # kT of that law: the run's ("run") or each species' own ("species")
    tracked = {}  # name -> index of a disc whose path and velocity are drawn

    def __init__(self, n, seed, fps):
        self.n = n
        self.seed = seed
        self.fps = fps

    def parameters(self):
        return {"n": self.n, "seed": self.seed, "fps": self.fps}

    def parts(self):
        """(entity prefix, scene) for each simulation the scene runs: itself, by default."""
        return [("", self)]

    def build(self):
        raise NotImplementedError

    @property
    def stop(self):
        raise NotImplementedError

    def track(self, frame, simulation):
        """Follow what the summary needs from every frame (recorded or not)."""

    def observe(self, frame, simulation):
        """The scene's scalars at a frame for the recording, as {name: value}.
        Called on the recorder's thread while the simulation goes on: read the
        frame, and of the simulation only what never changes (n, box, radii,
        masses, species, initial_kinetic_energy)."""
        return {}

    def summary(self, simulation):
        return {}


def species_summary(scene, simulation):
    speeds = sim.speeds(simulation.velocities)
    energy = sim.kinetic_energies(simulation.velocities, simulation.masses)
    labels = simulation.species
    out = {}
    for label, name in scene.species.items():
        mask = labels == label
        out[name] = {
            "n": int(mask.sum()),
            "mean_speed": float(speeds[mask].mean()) if mask.any() else None,
            "mean_kinetic_energy": float(energy[mask].mean()) if mask.any() else None,
        }
    return out


def run_part(scene, simulation, recorder, prefix, progress):
    """Run one simulation of `scene` to its stop rule, logging under `prefix`.
    Returns (frames, seconds spent recording)."""
    frames = 0
    recording = 0.0
    events = recorder is not None and recorder.wants_events(prefix)
    for frame in simulation.frames(1.0 / scene.fps, events=events, progress=progress, **scene.stop):
        frames += 1
        scene.track(frame, simulation)
        if recorder is not None:
            t = time.perf_counter()
            recorder.frame(frame, prefix)
            recording += time.perf_counter() - t
    if recorder is not None:
        recorder.end_part(prefix)
    return frames, recording


def part_summary(scene, simulation, frames, wall, recording):
    e0, e1 = simulation.initial_kinetic_energy, simulation.kinetic_energy()
    summary = {
        "scene": scene.name,
        "parameters": scene.parameters(),
        "n": simulation.n,
        "simulated_time": simulation.time,
        "wall_time": wall,
        "recording_time": recording,
        "frames": frames,
        "events": simulation.events,
        "pair_collisions": simulation.pair_collisions,
        "wall_collisions": simulation.wall_collisions,
        "collisions_per_disc": simulation.collisions_per_disc,
        "tc_elastic": simulation.tc_elastic,
        "pair_collisions_per_second": simulation.pair_collisions / max(wall - recording, 1e-12),
        "stop_reason": simulation.stop_reason.value,
        "energy": {"initial": e0, "final": e1, "fraction": e1 / e0 if e0 else None},
        "species": species_summary(scene, simulation),
    }
    summary.update(scene.summary(simulation))
    return summary


def run_scene(scene, recorder=None, progress=None):
    """Run `scene` to its stop rule; log every frame to `recorder` (or nothing)
    and return the summary (a JSON-ready dict). A scene made of parts (one
    simulation each, see `Scene.parts`) runs them one after the other into
    one recording, each under its own entity subtree, and its summary holds
    each part's under "runs"."""
    parts = scene.parts()
    start = time.perf_counter()
    built = [(prefix, part, part.build()) for prefix, part in parts]
    setup = time.perf_counter() - start
    recording = 0.0
    if recorder is not None:
        t = time.perf_counter()
        recorder.begin(scene, built)
        recording += time.perf_counter() - t
    summaries = {}
    try:
        for prefix, part, simulation in built:
            t = time.perf_counter()
            frames, seconds = run_part(part, simulation, recorder, prefix, progress)
            summaries[prefix] = part_summary(part, simulation, frames, time.perf_counter() - t, seconds)
            recording += seconds
    finally:
        # Also on Ctrl-C or an error: the recording gets what was logged, and its footer.
        if recorder is not None:
            t = time.perf_counter()
            recorder.end()
            recording += time.perf_counter() - t
    wall = time.perf_counter() - start
    if len(built) == 1:
        summary = summaries[built[0][0]]
        summary.update(wall_time=wall, setup_time=setup, recording_time=recording,
                       pair_collisions_per_second=summary["pair_collisions"] / max(wall - setup - recording, 1e-12))
        return summary
    return {"scene": scene.name, "parameters": scene.parameters(), "wall_time": wall, "setup_time": setup,
            "recording_time": recording, "frames": sum(s["frames"] for s in summaries.values()),
            "runs": summaries}


def random_directions(n, speed, rng):
    angle = rng.uniform(0.0, 2.0 * np.pi, n)
    return speed * np.column_stack([np.cos(angle), np.sin(angle)])
