"""Problems 1 and 2: a gas relaxing from equal speeds to Maxwell-Boltzmann,
alone (EquilibriumScene) or as a mixture of light and heavy discs (MixtureScene).

N discs of radius `radius` placed at random in the unit box, all with speed
`v0` in random directions, elastic; the run stops at `collisions_per_disc` pair
collisions per disc (2 x pairs / N).
"""

import math

import numpy as np

import sim

from ..analysis import maxwell_ks
from .base import Scene, random_directions


def mean_free_time(n, radius, speed):
    """Kinetic-theory time between collisions of a disc (dilute 2D gas)."""
    density = n  # discs per unit area of the unit box
    return 1.0 / (2.0 * math.sqrt(2.0) * density * 2.0 * radius * speed)


class EquilibriumScene(Scene):
    name = "equilibrium"
    species = {0: "discs"}
    plots = {"quality": "distance from Maxwell-Boltzmann (KS), energy drift"}
    series = {"quality/energy_drift": "relative energy drift"}
    # 50 000 discs are each under a pixel: their speeds and the fields show the relaxation.
    color = "speed"
    fields = True

    def __init__(self, n=50_000, seed=0, fps=None, radius=0.0005, mass=10.0, v0=1.0, collisions_per_disc=50.0,
                 frames=100):
        # Frames spread over the expected duration unless fps is given.
        expected = collisions_per_disc * mean_free_time(n, radius, 0.886 * v0)
        super().__init__(n, seed, fps if fps is not None else frames / expected)
        self.radius = radius
        self.mass = mass
        self.v0 = v0
        self.collisions_per_disc = collisions_per_disc

    def parameters(self):
        return {**super().parameters(), "radius": self.radius, "mass": self.mass, "v0": self.v0,
                "collisions_per_disc": self.collisions_per_disc}

    def masses(self):
        return np.full(self.n, self.mass)

    def restitution(self):
        return 1.0

    def labels(self):
        return np.zeros(self.n, np.int64)

    def build(self):
        rng = np.random.default_rng(self.seed)
        positions = sim.random_positions(self.n, self.radius, seed=rng)
        velocities = random_directions(self.n, self.v0, rng)
        return sim.Simulation(positions, velocities, self.radius, self.masses(), species=self.labels(),
                              restitution=self.restitution())

    @property
    def stop(self):
        return {"collisions_per_disc": self.collisions_per_disc}

    def observe(self, frame, simulation):
        """Distance of each species' speeds from its Maxwell-Boltzmann law at
        the run's kT (mean kinetic energy per disc)."""
        speeds = frame.speeds
        masses = frame.masses
        energy = frame.kinetic_energies.sum()
        kT = energy / simulation.n
        labels = simulation.species
        quality = {f"quality/maxwell_ks/{name}": maxwell_ks(speeds[labels == s], masses[labels == s][0], kT)
                   for s, name in self.species.items()}
        if self.restitution() == 1.0:  # elastic: the energy must stay put
            e0 = simulation.initial_kinetic_energy
            quality["quality/energy_drift"] = (energy - e0) / e0
        return quality

    def summary(self, simulation):
        speeds = sim.speeds(simulation.velocities)
        kT = simulation.kinetic_energy() / simulation.n
        return {"kT": kT, "maxwell_ks": maxwell_ks(speeds, self.mass, kT)}


class MixtureScene(EquilibriumScene):
    name = "mixture"
    species = {0: "light", 1: "heavy"}

    def __init__(self, n=50_000, seed=0, fps=None, radius=0.0005, mass=10.0, v0=5.0, collisions_per_disc=50.0,
                 frames=100, mass_ratio=4.0, xi=1.0):
        super().__init__(n, seed, fps, radius, mass, v0, collisions_per_disc, frames)
        self.mass_ratio = mass_ratio
        self.xi = xi

    def parameters(self):
        return {**super().parameters(), "mass_ratio": self.mass_ratio, "xi": self.xi}

    def restitution(self):
        return self.xi

    def labels(self):
        return np.arange(self.n) % 2

    def masses(self):
        return np.where(self.labels() == 0, self.mass, self.mass * self.mass_ratio)

    def summary(self, simulation):
        kT = simulation.kinetic_energy() / simulation.n
        return {"kT": kT,
                "temperature_ratio": temperature_ratio(sim.kinetic_energies(simulation.velocities, simulation.masses),
                                                       simulation.species),
                "theory": {name: {"mean_kinetic_energy": kT,
                                  "mean_speed": math.sqrt(math.pi * kT / (2 * m))}
                           for name, m in (("light", self.mass), ("heavy", self.mass * self.mass_ratio))}}


def temperature_ratio(kinetic_energies, labels):
    """Mean kinetic energy of a heavy disc (species 1) over a light one's (species 0)."""
    energy = np.bincount(labels, weights=kinetic_energies, minlength=2)
    counts = np.bincount(labels, minlength=2)
    return float((energy[1] / counts[1]) / (energy[0] / counts[0]))


class CoolingMixture(MixtureScene):
    """One run of the dissipation scene: the mixture, with the species'
    temperature ratio in place of the Maxwell distances (a cooling gas is not
    Maxwellian: its histograms are drawn beside the law at each species' own
    temperature, as a guide to how far it is from it)."""

    plots = {"temperature": "temperature ratio, heavy over light"}
    series = {"temperature/heavy_over_light": "T heavy / T light"}
    temperature = "species"

    @property
    def title(self):
        return f"ξ = {self.xi:g}: "

    def observe(self, frame, simulation):
        return {"temperature/heavy_over_light": temperature_ratio(frame.kinetic_energies, simulation.species)}


class DissipationScene(Scene):
    """Problem 3: the mixture with restitution xi < 1 for every collision, walls
    included, for several xi side by side (one simulation each, same seed, each
    under the entity subtree `xi_<value>/`). Output at short intervals: 100
    frames over the run, well under one collision per disc between frames."""

    name = "dissipation"
    species = MixtureScene.species
    plots = CoolingMixture.plots
    series = CoolingMixture.series
    temperature = CoolingMixture.temperature
    color = "speed"
    fields = True  # a cooling gas clusters: the density field shows it
    # The energies are the result: every frame. The boxes of 4 000 discs cost
    # 10x the simulation per frame, so they are recorded every 5th.
    box_every = 5

    def __init__(self, n=4000, seed=0, fps=None, radius=0.001, mass=1.0, v0=2.0, collisions_per_disc=15.0,
                 frames=100, mass_ratio=4.0, xis=(1.0, 0.9, 0.8)):
        super().__init__(n, seed, fps)
        if not xis:
            raise ValueError("give at least one restitution coefficient")
        self.runs = [CoolingMixture(n, seed, fps, radius, mass, v0, collisions_per_disc, frames, mass_ratio, xi)
                     for xi in xis]
        self.fps = self.runs[0].fps
        self.xis = tuple(xis)

    def parameters(self):
        parameters = {**self.runs[0].parameters(), "xis": list(self.xis)}
        del parameters["xi"]  # each part's own
        return parameters

    def parts(self):
        return [(f"xi_{run.xi:g}/", run) for run in self.runs]

    @property
    def stop(self):
        return self.runs[0].stop
