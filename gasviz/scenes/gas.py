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
from . import checks
from .base import Scene, random_directions
from .checks import ParameterError


# Pair collisions per disc and unit time over kinetic theory's rate, beyond
# which a gas without the TC model is collapsing: 0.8-1.34 in every healthy run
# of the scenes (packing 0.04 to 0.45, xi = 1 to 0.8, frame by frame); 100-2000
# in the collapses of xi = 0 and 0.3. (With the TC model there is no collapse,
# but a cooled gas clusters, and its clusters collide 10 times faster than
# the mean density says: the engine's stall is the only sign then.)
COLLAPSE_RATE = 20.0


def mean_free_time(n, radius, speed):
    """Kinetic-theory time between collisions of a disc (dilute 2D gas)."""
    density = n  # discs per unit area of the unit box
    return 1.0 / (2.0 * math.sqrt(2.0) * density * 2.0 * radius * speed)


def contact_value(packing):
    """Henderson's pair correlation at contact of hard discs, chi(eta) =
    (1 - 7 eta / 16) / (1 - eta)^2: how much more often dense discs collide."""
    return (1.0 - 7.0 * packing / 16.0) / (1.0 - packing) ** 2


def collision_rate(n, radius, mean_speed):
    """Enskog's pair collisions per disc and unit time in the unit box."""
    return contact_value(n * math.pi * radius**2) / mean_free_time(n, radius, mean_speed)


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
        super().__init__(checks.count("n", n, low=2), seed, fps)
        checks.number("radius", radius, checks.SMALLEST_RADIUS, 0.5, low_included=True)
        checks.placement(n, radius, 1.0, ("n", "radius"))
        checks.number("mass", mass, *checks.MASSES, low_included=True)
        checks.number("v0", v0, *checks.SPEEDS, low_included=True)
        checks.number("collisions_per_disc", collisions_per_disc, high=checks.MOST_COLLISIONS)
        checks.count("frames", frames, high=checks.MOST_FRAMES)
        self.radius = radius
        self.mass = mass
        self.v0 = v0
        self.collisions_per_disc = collisions_per_disc
        checks.energy(0.5 * n * self.mean_mass() * v0**2, ("n", "mass", "v0"))
        # Frames spread over the run (by collisions: see Scene.frame_collisions) unless fps is given.
        if fps is None:
            self.fps = frames / self.expected_duration()  # what it comes to in an elastic gas
            self.frame_collisions = collisions_per_disc / frames
        else:
            checks.number("fps", fps)
            checks.frames(fps * self.expected_duration(), ("fps",))

    def mean_mass(self):
        return self.mass

    def expected_duration(self):
        """Simulated time to the stop, by kinetic theory (a dilute gas: within a few per cent)."""
        return self.collisions_per_disc * mean_free_time(self.n, self.radius, 0.886 * self.v0)

    def parameters(self):
        return {**super().parameters(), "radius": self.radius, "mass": self.mass, "v0": self.v0,
                "collisions_per_disc": self.collisions_per_disc}

    def masses(self):
        return np.full(self.n, self.mass)

    def restitution(self):
        return 1.0

    def contact_time(self):
        """The TC model's t_c (0: off)."""
        return 0.0

    def labels(self):
        return np.zeros(self.n, np.int64)

    def build(self):
        self.last = None  # (time, pair collisions) at the previous frame: the run's own, for track()
        self.collapsed = None
        rng = np.random.default_rng(self.seed)
        positions = sim.random_positions(self.n, self.radius, seed=rng)
        velocities = random_directions(self.n, self.v0, rng)
        return sim.Simulation(positions, velocities, self.radius, self.masses(), species=self.labels(),
                              restitution=self.restitution(), tc=self.contact_time())

    @property
    def stop(self):
        return {"collisions_per_disc": self.collisions_per_disc}

    def track(self, frame, simulation):
        """Watch for a collapse: collisions far faster than kinetic theory's rate."""
        if self.collapsed is None and self.contact_time() == 0.0 and self.last is not None:
            pairs, elapsed = frame.pair_collisions - self.last[1], frame.time - self.last[0]
            expected = collision_rate(self.n, self.radius, frame.speeds.mean()) * self.n / 2.0 * elapsed
            if pairs > COLLAPSE_RATE * expected and pairs > 0:
                sign = (f"pair collisions at {pairs / expected:.0f} times kinetic theory's rate" if expected > 0
                        else f"{pairs} pair collisions without the clock moving")
                self.collapsed = {"simulated_time": frame.time, "sign": sign}
        self.last = (frame.time, frame.pair_collisions)

    def collapse(self, simulation):
        return super().collapse(simulation) or self.collapsed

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
                 frames=100, mass_ratio=4.0, xi=1.0, tc=0.0):
        self.mass_ratio = checks.number("mass_ratio", mass_ratio, *checks.MASS_RATIOS)
        if not checks.MASSES[0] <= mass * mass_ratio <= checks.MASSES[1]:
            raise ParameterError(f"{{mass}} x {{mass_ratio}} = {mass * mass_ratio:g}: the heavy discs' mass must be "
                                 f"from {checks.MASSES[0]:g} to {checks.MASSES[1]:g}", "mass", "mass_ratio")
        self.xi = checks.fraction("xi", xi)
        self.tc = checks.number("tc", tc, low_included=True)
        super().__init__(n, seed, fps, radius, mass, v0, collisions_per_disc, frames)

    def mean_mass(self):
        return 0.5 * self.mass * (1.0 + self.mass_ratio)

    def parameters(self):
        return {**super().parameters(), "mass_ratio": self.mass_ratio, "xi": self.xi, "tc": self.tc}

    def restitution(self):
        return self.xi

    def contact_time(self):
        return self.tc

    def labels(self):
        return np.arange(self.n) % 2

    def masses(self):
        return np.where(self.labels() == 0, self.mass, self.mass * self.mass_ratio)

    def summary(self, simulation):
        kT = simulation.kinetic_energy() / simulation.n
        return {"kT": kT,
                "temperature_ratio": finite(temperature_ratio(
                    sim.kinetic_energies(simulation.velocities, simulation.masses), simulation.species)),
                "theory": {name: {"mean_kinetic_energy": kT,
                                  "mean_speed": math.sqrt(math.pi * kT / (2 * m))}
                           for name, m in (("light", self.mass), ("heavy", self.mass * self.mass_ratio))}}


def finite(value):
    """A number for a JSON summary: None where it is not finite."""
    return value if math.isfinite(value) else None


def temperature_ratio(kinetic_energies, labels):
    """Mean kinetic energy of a heavy disc (species 1) over a light one's
    (species 0); NaN where the light discs are at rest (a collapsed gas)."""
    energy = np.bincount(labels, weights=kinetic_energies, minlength=2)
    counts = np.bincount(labels, minlength=2)
    light = energy[0] / counts[0]
    return float((energy[1] / counts[1]) / light) if light > 0 else math.nan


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
                 frames=100, mass_ratio=4.0, xis=(1.0, 0.9, 0.8), tc=0.0):
        super().__init__(n, seed, fps)
        if not xis:
            raise ParameterError("give at least one restitution coefficient {xis}", "xis")
        self.runs = [CoolingMixture(n, seed, fps, radius, mass, v0, collisions_per_disc, frames, mass_ratio, xi, tc)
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
