"""One run of a scene, measured: the units the figures, scans and trade-offs
are made of. Each is a module-level function of plain arguments that returns
plain numbers and arrays, so `ensemble.run_all` can ship it to another process
or a Dask worker, and the same arguments always give the same result."""

import time
from pathlib import Path

import numpy as np

import sim

from ..analysis import displacements, kde_deviation, maxwell_ks
from ..scenes import BrazilNutScene, CraterScene, DissipationScene, EquilibriumScene, MixtureScene, run_scene

GASES = {"equilibrium": EquilibriumScene, "mixture": MixtureScene}


def gas_snapshots(scene, seed, snapshots_at, **parameters):
    """The equilibrium or mixture scene (`scene`) from its start through the
    pair collisions per disc listed in `snapshots_at`: the speeds at the start
    and at each of them (one row per snapshot), and the wall time from the start
    to each (simulation only: building the scene is not counted)."""
    if list(snapshots_at) != sorted(snapshots_at) or min(snapshots_at, default=1) <= 0:
        raise ValueError(f"snapshot points must be positive and increasing, got {list(snapshots_at)}")
    sim.load_kernels()
    built = GASES[scene](seed=seed, **parameters)
    simulation = built.build()
    start = time.perf_counter()
    initial = sim.speeds(simulation.velocities)
    snapshots, wall_times = [], []
    for collisions in snapshots_at:
        simulation.run(collisions_per_disc=collisions)
        snapshots.append(sim.speeds(simulation.velocities))
        wall_times.append(time.perf_counter() - start)
    return {
        "seed": seed,
        "parameters": built.parameters(),
        "species": simulation.species,
        "masses": simulation.masses,
        "kT": simulation.kinetic_energy() / simulation.n,
        "initial": initial,
        "snapshots": np.array(snapshots),
        "snapshots_at": list(snapshots_at),
        "pair_collisions": simulation.pair_collisions,
        "wall_times": wall_times,
        "energy_drift": simulation.kinetic_energy() / simulation.initial_kinetic_energy - 1.0,
    }


def maxwell_distances(seed, snapshots_at, pooled=False, **parameters):
    """The equilibrium scene's distance from Maxwell-Boltzmann (at kT = E/N) at
    each snapshot: the KS distance and the KDE's L2 deviation of that snapshot,
    and with `pooled` of all snapshots so far together; and the wall time to it."""
    run = gas_snapshots("equilibrium", seed, snapshots_at, **parameters)
    mass, kT = run["masses"][0], run["kT"]
    rows = []
    for k, (collisions, wall) in enumerate(zip(snapshots_at, run["wall_times"])):
        row = {
            "seed": seed,
            "n": len(run["initial"]),
            "collisions_per_disc": collisions,
            "snapshots": k + 1,
            "wall_time": wall,
            "ks": maxwell_ks(run["snapshots"][k], mass, kT),
            "kde_l2": kde_deviation(run["snapshots"][k], mass, kT)[3],
        }
        if pooled:
            together = run["snapshots"][: k + 1].ravel()
            row.update(pooled_ks=maxwell_ks(together, mass, kT), pooled_kde_l2=kde_deviation(together, mass, kT)[3])
        rows.append(row)
    return rows


def cooling_series(seed, xi, **parameters):
    """The dissipation scene's mixture at restitution `xi`, frame by frame to its
    stop rule: times and the mean kinetic energy per disc of all discs and of
    each species (rows: frames; columns: all, light, heavy); whether and where
    it collapsed; the TC model's share of the collisions and the wall time."""
    from ..scenes.base import Run
    from ..scenes.running import event_budget

    scene = DissipationScene(seed=seed, xis=(xi,), **parameters).runs[0]
    simulation = scene.build()
    run = Run(simulation, scene.species, **scene.initial_state(simulation))
    labels = simulation.species
    counts = np.bincount(labels, minlength=2)
    times, energies = [], []
    start = time.perf_counter()
    for frame in simulation.frames(1.0 / scene.fps, events=False, max_events=event_budget(simulation), **scene.stop):
        scene.track(frame, run)
        by_species = np.bincount(labels, weights=frame.kinetic_energies, minlength=2)
        times.append(frame.time)
        energies.append([by_species.sum() / simulation.n, *(by_species / counts)])
    return {
        "seed": seed,
        "xi": xi,
        "parameters": scene.parameters(),
        "time": np.array(times),
        "energy": np.array(energies),
        "collisions_per_disc": simulation.collisions_per_disc,
        "collapse": scene.collapse(run),
        "stop_reason": simulation.stop_reason.value,
        "tc_elastic_share": simulation.tc_elastic / max(simulation.pair_collisions, 1),
        "events": simulation.events,
        "pair_collisions": simulation.pair_collisions,
        "wall_time": time.perf_counter() - start,
    }


class CraterFrames:
    """An observer of a crater run (see `run_scene`): the kinetic energy at
    every frame, and pictures (time, positions, each bed disc's displacement)
    of the first frame at or after each of `times` and of the last frame."""

    def __init__(self, times=()):
        self.times = sorted(times)
        self.snapshots = []
        self.energy_curve = []
        self.last = None

    def __call__(self, frame, run, prefix):
        self.last = (frame, run)
        self.energy_curve.append((frame.time, frame.kinetic_energies.sum()))
        if len(self.snapshots) < len(self.times) and frame.time >= self.times[len(self.snapshots)]:
            self.snapshots.append(self.picture(frame, run))

    @staticmethod
    def picture(frame, run):
        return {
            "time": frame.time,
            "positions": frame.positions,
            "displacement": displacements(run.bed, frame.positions[: len(run.bed)]),
        }


def crater(seed, snapshot_times=(), **parameters):
    """The crater scene to its stop rule: its crater measures and run figures,
    and, if `snapshot_times` are given, the positions and displacements at
    those times and at the end."""
    scene = CraterScene(seed=seed, **parameters)
    frames = CraterFrames(snapshot_times)
    summary = run_scene(scene, observer=frames)
    (run,) = summary["runs"]
    if snapshot_times:
        frames.snapshots.append(frames.picture(*frames.last))
    return {
        "seed": seed,
        "parameters": scene.parameters(),
        **run["crater"],
        "pair_collisions": run["pair_collisions"],
        "tc_elastic": run["tc_elastic"],
        "events": run["events"],
        "simulated_time": run["simulated_time"],
        "energy_fraction": run["energy"]["fraction"],
        "stop_reason": run["stop_reason"],
        "wall_time": summary["wall_time"],
        "snapshots": frames.snapshots,
        "radii": frames.last[1].simulation.radii,
        "energy_curve": np.array(frames.energy_curve),
    }


def crater_recorded(seed, fps, box_every=None, **parameters):
    """The crater scene recorded at `fps` frames per unit time (the discs every
    `box_every`-th): wall time, the recorder's part of it, the file's size, the
    crater, and the recorded energy curve (time, kinetic energy) per frame."""
    import tempfile

    from ..recording.record import Recorder  # rerun loads only here

    scene = CraterScene(seed=seed, fps=fps, **({"box_every": box_every} if box_every else {}), **parameters)
    frames = CraterFrames()
    with tempfile.TemporaryDirectory() as directory:
        path = Path(directory) / "crater.rrd"
        summary = run_scene(scene, Recorder(path), observer=frames)
        size = path.stat().st_size
    crater = summary["runs"][0]["crater"]
    recording = summary["recording"]
    return {
        "seed": seed,
        "fps": fps,
        "box_every": scene.box_every,
        "frames": summary["frames"],
        "wall_time": summary["wall_time"],
        "bytes": size,
        "recording_time": recording["added_time"] + recording["opening_time"] + recording["closing_time"],
        "depth": crater["depth"],
        "size": crater["size"],
        "energy_curve": np.array(frames.energy_curve),
    }


def brazil_nut(seed, **parameters):
    """The Brazil-nut scene to its end: when the intruder rose (see BrazilNutScene.summary) and run figures."""
    scene = BrazilNutScene(seed=seed, **parameters)
    summary = run_scene(scene)
    (run,) = summary["runs"]
    return {
        "seed": seed,
        "parameters": scene.parameters(),
        "risen": run["brazil_nut"]["risen"],
        "rise_time": run["brazil_nut"]["rise_time"],
        "rise_cycles": run["brazil_nut"]["rise_cycles"],
        "final_height": run["brazil_nut"]["final_height"],
        "pair_collisions": run["pair_collisions"],
        "simulated_time": run["simulated_time"],
        "wall_time": summary["wall_time"],
    }
