"""One run of a scene, measured: the units the figures, scans and trade-offs
are made of. Each is a module-level function of plain arguments that returns
plain numbers and arrays, so `ensemble.run_all` can ship it to another process
or a Dask worker, and the same arguments always give the same result."""

import time

import numpy as np

import sim

from .scenes import CraterScene, DissipationScene, EquilibriumScene, MixtureScene, run_scene

GASES = {"equilibrium": EquilibriumScene, "mixture": MixtureScene}


def gas_snapshots(scene, seed, snapshots_at, **parameters):
    """The equilibrium or mixture scene (`scene`) from its start through the
    pair collisions per disc listed in `snapshots_at`: the speeds at the start
    and at each of them (one row per snapshot)."""
    if list(snapshots_at) != sorted(snapshots_at) or min(snapshots_at, default=1) <= 0:
        raise ValueError(f"snapshot points must be positive and increasing, got {list(snapshots_at)}")
    built = GASES[scene](seed=seed, **parameters)
    simulation = built.build()
    start = time.perf_counter()
    initial = sim.speeds(simulation.velocities)
    snapshots = []
    for collisions in snapshots_at:
        simulation.run(collisions_per_disc=collisions)
        snapshots.append(sim.speeds(simulation.velocities))
    return {"seed": seed, "parameters": built.parameters(), "species": simulation.species,
            "masses": simulation.masses, "kT": simulation.kinetic_energy() / simulation.n,
            "initial": initial, "snapshots": np.array(snapshots), "snapshots_at": list(snapshots_at),
            "pair_collisions": simulation.pair_collisions, "wall_time": time.perf_counter() - start}


def cooling_series(seed, xi, **parameters):
    """The dissipation scene's mixture at restitution `xi`, frame by frame to its
    stop rule: times and the mean kinetic energy per disc of all discs and of
    each species (rows: frames; columns: all, light, heavy)."""
    scene = DissipationScene(seed=seed, xis=(xi,), **parameters).runs[0]
    simulation = scene.build()
    labels = simulation.species
    counts = np.bincount(labels, minlength=2)
    times, energies = [], []
    for frame in simulation.frames(1.0 / scene.fps, **scene.stop):
        by_species = np.bincount(labels, weights=frame.kinetic_energies, minlength=2)
        times.append(frame.time)
        energies.append([by_species.sum() / simulation.n, *(by_species / counts)])
    return {"seed": seed, "xi": xi, "parameters": scene.parameters(), "time": np.array(times),
            "energy": np.array(energies), "collisions_per_disc": simulation.collisions_per_disc}


def crater(seed, snapshot_times=(), **parameters):
    """The crater scene to its stop rule: its crater measures and run figures,
    and, if `snapshot_times` are given, the positions and displacements at
    those times and at the end."""
    scene = SnapshotCrater(snapshot_times, seed=seed, **parameters)
    summary = run_scene(scene)
    if snapshot_times:
        scene.snapshots.append(scene.picture(scene.last))
    return {"seed": seed, "parameters": scene.parameters(), **summary["crater"],
            "pair_collisions": summary["pair_collisions"], "tc_elastic": summary["tc_elastic"],
            "events": summary["events"], "simulated_time": summary["simulated_time"],
            "energy_fraction": summary["energy"]["fraction"], "stop_reason": summary["stop_reason"],
            "wall_time": summary["wall_time"], "snapshots": scene.snapshots,
            "radii": scene.radii}


class SnapshotCrater(CraterScene):
    """The crater scene, keeping the first frame at or after each of `times`
    (and the last frame) for pictures."""

    def __init__(self, times, **parameters):
        super().__init__(**parameters)
        self.times = sorted(times)
        self.snapshots = []
        self.radii = None

    def track(self, frame, simulation):
        super().track(frame, simulation)
        if self.radii is None:
            self.radii = simulation.radii
        self.last = frame
        if len(self.snapshots) < len(self.times) and frame.time >= self.times[len(self.snapshots)]:
            self.snapshots.append(self.picture(frame))

    def picture(self, frame):
        moved = np.linalg.norm(frame.positions[: self.n] - self.bed, axis=1)
        return {"time": frame.time, "positions": frame.positions, "displacement": moved}
