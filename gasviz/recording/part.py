"""What the recorder keeps of one simulation of a scene while it runs (Part),
and the numbers it logs of each frame."""

import numpy as np
import rerun as rr

import sim

from . import picture
from ..scenes.changes import RESIZING, SETTINGS, settings
from ..scenes.parameters import declared


MIN_HISTOGRAM = 10  # discs of a species below which it gets no speed histogram


ARROW_LENGTH = 0.1  # a tracked disc's velocity arrow at its initial speed, in box widths


def counted(parameters, key, value):
    """A property's value with one type per name, as its declaration among
    `parameters` says (a whole number for a count, else a float): rerun keeps
    the first type a name is logged with in a process (fps = 200 after fps =
    200.0 is refused)."""
    if isinstance(value, (int, float, np.number)) and not isinstance(value, bool):
        parameter = declared(parameters, key)
        return int(value) if parameter is not None and parameter.kind == "count" else float(value)
    return value


def moved(last, value):
    """Whether `value` differs from the `last` one logged (None: nothing yet) beyond round-off."""
    return last is None or abs(value - last) > 1e-9 * abs(last)


def frame_scalars(scene, species, frame, run):
    """What is logged at every frame of `run`: the kinetic energy in all and of
    each species in `species` (label -> name), the collisions per disc and the
    scene's own scalars (Scene.observe)."""
    energy = np.bincount(frame.species, weights=frame.kinetic_energies, minlength=max(species) + 1)
    scalars = {
        "energy/total": energy.sum(),
        "collisions_per_disc": 2.0 * frame.pair_collisions / len(frame.masses),
        **scene.observe(frame, run),
    }
    for s, name in species.items():
        scalars[f"energy/{name}"] = energy[s]
    return scalars


class Part:
    """What the recorder keeps of one simulation of a scene while it runs."""

    def __init__(self, prefix, scene, run, color, fields, collisions, changes=(), live=False):
        simulation = run.simulation
        self.prefix, self.scene, self.run, self.simulation = prefix, scene, run, simulation
        # The settings the scene's changes set, at their values now (before the run; a live run's, from
        # its first change of each), and the first and last frames seen.
        now = settings(simulation)
        self.live = live
        self.settings = {what: now[what] for what in SETTINGS if what in {change["what"] for change in changes}}
        self.first = self.previous = self.last = None
        self.title = scene.title
        self.box = simulation.box
        self.floor = simulation.floor_vibration  # (A, w) of a vibrating floor, drawn where it is; else None
        self.labels = simulation.species
        self.radii = simulation.radii
        self.n = simulation.n
        # Where discs may come and go, their radii and species are logged at the frames they hold from
        # (`restyle`: at the next snapshot), not once for all time.
        self.resizable = self.restyle = live or any(change["what"] in RESIZING for change in changes)
        self.initial_energy = simulation.initial_kinetic_energy
        self.color = color
        self.collisions = collisions
        self.fields = [f for f in scene.fields_drawn if fields and (f != "collisions" or collisions)]
        self.flow = fields and scene.flow
        self.grid = picture.FieldGrid(self.box, self.n) if self.fields else None
        masses = simulation.masses
        present = {int(s): float(masses[self.labels == s][0]) for s in np.unique(self.labels)}
        self.species = {s: (name, present[s]) for s, name in scene.species.items() if s in present}
        self.histograms = [
            (s, name, m) for s, (name, m) in self.species.items() if (self.labels == s).sum() >= MIN_HISTOGRAM
        ]
        self.start = simulation.positions
        self.radius = float(simulation.radii.min())
        self.to_scale = self.radius >= picture.SMALLEST_TO_SCALE * max(self.box)
        velocities = simulation.velocities
        kT = picture.temperatures(
            scene.temperature, sim.kinetic_energies(velocities, masses), self.labels, list(self.species)
        )
        self.speed_range = max(picture.speed_top(m, kT[s]) for s, (_, m) in self.species.items())
        self.tracked = dict(scene.tracked)
        self.paths = {name: [] for name in self.tracked}
        self.arrow_scale = {
            name: ARROW_LENGTH * self.box[0] / (np.hypot(*velocities[i]) or self.speed_range)
            for name, i in self.tracked.items()
        }
        self.tops, self.laws = {}, {}  # last logged histogram range and law temperature per species
        self.images = None  # the fields' image builder
        self.unrecorded = None  # the last frame, if it got no snapshot
        self.profiles = None  # the scene's profiles at the latest frame (Scene.profile_bars)
        self.placed = set()  # the profiles whose bars' places and colours are logged


def disc_looks(part):
    """The discs' radii (to scale, or a few points where too small to see) and species labels."""
    radii = part.radii if part.to_scale else rr.components.Radius.ui_points(picture.SMALL_DISC_POINTS)
    return {"radii": radii, "class_ids": part.labels}
