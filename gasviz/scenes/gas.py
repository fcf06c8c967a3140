"""Problems 1 and 2: a gas relaxing from equal speeds to Maxwell-Boltzmann,
alone (EquilibriumScene) or as a mixture of light and heavy discs (MixtureScene).

N discs of radius `radius` placed at random in the unit box, all with speed
`v0` in random directions, elastic; the run stops at `collisions_per_disc` pair
collisions per disc (2 x pairs / N).
"""

import math

import numpy as np

from ..analysis import maxwell_distance, maxwell_ks
from ..theory import contact_value
from . import checks
from .base import FPS, N, SEED, Scene, picture, random_directions
from .checks import ParameterError
from .parameters import RECORDING, Parameter

RADIUS = Parameter(
    "radius",
    0.0005,
    "disc radius",
    unit="box widths",
    low=checks.SMALLEST_RADIUS,
    high=0.5,
    low_included=True,
    tested=checks.TESTED_RADII,
)
MASS = Parameter(
    "mass", 10.0, "disc mass", unit="mass units", low=checks.MASSES[0], high=checks.MASSES[1], low_included=True
)
LIGHT_MASS = MASS.but(help="mass m0 of the light discs")
MASS_RATIO = Parameter(
    "mass_ratio",
    4.0,
    "mass of the heavy discs over m0",
    unit="m0",
    low=checks.MASS_RATIOS[0],
    high=checks.MASS_RATIOS[1],
    tested=checks.TESTED_MASS_RATIOS,
)
V0 = Parameter(
    "v0",
    1.0,
    "initial speed of every disc, in a random direction",
    unit="box widths / time",
    low=checks.SPEEDS[0],
    high=checks.SPEEDS[1],
    low_included=True,
)
PER_DISC = Parameter(
    "collisions_per_disc",
    50.0,
    "stop at this many pair collisions per disc (2 x pairs / N)",
    unit="collisions",
    high=checks.MOST_COLLISIONS,
)
XI = Parameter(
    "xi", 1.0, "restitution coefficient of every collision, walls included", low=0.0, high=1.0, low_included=True
)
TC = Parameter(
    "tc",
    0.0,
    "TC-model contact duration: a disc's collision within tc of its last one is elastic (0: off)",
    unit="time",
    low_included=True,
)
GAS_FPS = FPS.but(
    optional=True, help="frames per unit of simulated time (default: --frames frames spread over the run by collisions)"
)
FRAME_COUNT = Parameter(
    "frames",
    100,
    "frames over the run, where --fps is not given",
    kind="count",
    low=1,
    high=checks.MOST_FRAMES,
    group=RECORDING,
)
# 50 000 discs are each under a pixel: their speeds and the fields show the relaxation.
GAS_PICTURE = picture(color="speed", fields=True)


# Pair collisions per disc and unit time over kinetic theory's rate, beyond
# which a gas without the TC model is collapsing: 0.8-1.34 in every healthy run
# of the scenes (packing 0.04 to 0.45, xi = 1 to 0.8, frame by frame); 100-2000
# in the collapses of xi = 0 and 0.3. (With the TC model there is no collapse,
# but a cooled gas clusters, and its clusters collide 10 times faster than
# the mean density says: the engine's stall is the only sign then.)
COLLAPSE_RATE = 20.0


def dilute_rate(n, radius, speed):
    """Kinetic theory's collisions per disc and unit time in a dilute 2D gas
    (n discs per unit area of the unit box, mean speed `speed`)."""
    return 2.0 * math.sqrt(2.0) * n * 2.0 * radius * speed


def mean_free_time(n, radius, speed):
    """Kinetic-theory time between collisions of a disc (dilute 2D gas)."""
    return 1.0 / dilute_rate(n, radius, speed)


def collision_rate(n, radius, mean_speed):
    """Enskog's pair collisions per disc and unit time in the unit box."""
    return contact_value(n * math.pi * radius**2) * dilute_rate(n, radius, mean_speed)


# The TC model's default contact time in an inelastic gas, as a fraction of
# the mean free time at the start (Enskog's). Measured on the dissipation
# scene (N = 4 000, 8 seeds, the energy at t = 0.45; `gasviz tradeoff --knob
# cooling-tc`): t_c = 0 collapses from xi = 0.6 down (every seed at 0.5); at
# this fraction no seed collapses at any xi from 0 to 0.9, and the energy is
# that of t_c -> 0 (a fraction of 1e-7) within one standard error at every xi
# (0.8 % and under, 2 % at xi = 0) and that of t_c = 0 within 0.4 % where that
# does not collapse (xi of 0.7 and up). The elastic share is then 0.003 % of
# the collisions at xi = 0.9, 1.6 % at 0.5 and 8 % at 0.3 (41 % at xi = 0: the
# clusters' own collisions); the wall time does not change. A fraction of 1e-4
# shifts the energy by 0.8 % at xi = 0.9, 2.4 standard errors.
TC_FRACTION = 1e-5


def default_contact_time(n, radius, speed):
    """The TC model's t_c for a gas of n discs of `radius` in the unit box at `speed`: TC_FRACTION of its
    mean free time."""
    rate = collision_rate(n, radius, speed)
    return TC_FRACTION / rate if rate > 0 else 0.0


class EquilibriumScene(Scene):
    """Problem 1: equal speeds relax to the Maxwell-Boltzmann distribution."""

    name = "equilibrium"
    PARAMETERS = (N.but(default=50_000), SEED, RADIUS, MASS, V0, PER_DISC, GAS_FPS, FRAME_COUNT, *GAS_PICTURE)
    # Measured by benchmarks/presets.py: wall time of the whole command with its recording (1.2-1.5 s of it
    # starting Python and loading the kernels), and the KS distance of the final speeds from Maxwell.
    # precise: 4 x the discs halve the sampling noise; 200 000 discs a frame would make the file 10 x larger.
    PRESETS = {
        "draft": {"n": 5000, "collisions_per_disc": 10.0},
        "standard": {},
        "precise": {"n": 200_000, "box_every": 5},
    }
    MEASURED = {
        "draft": "1.9 s, 5 MB, KS distance from Maxwell 0.009",
        "standard": "5.2 s, 65 MB, KS 0.0034",
        "precise": "15 s, 53 MB, KS 0.0015",
    }
    species = {0: "discs"}
    plots = {"quality": "distance from Maxwell-Boltzmann (KS), energy drift"}
    series = {"quality/energy_drift": "relative energy drift"}

    def prepare(self):
        checks.placement(self.n, self.radius, 1.0, ("n", "radius"))
        checks.energy(0.5 * self.n * self.mean_mass() * self.v0**2, ("n", "mass", "v0"))
        # Frames spread over the run (by collisions: see Scene.frame_collisions) unless fps is given.
        if self.fps is None:
            self.fps = self.frames / self.expected_duration()  # what it comes to in an elastic gas
            self.frame_collisions = self.collisions_per_disc / self.frames
        else:
            checks.frames(self.fps * self.expected_duration(), ("fps",))

    def mean_mass(self):
        return self.mass

    def expected_duration(self):
        """Simulated time to the stop, by kinetic theory (a dilute gas: within a few per cent)."""
        return self.collisions_per_disc * mean_free_time(self.n, self.radius, 0.886 * self.v0)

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
        import sim

        rng = np.random.default_rng(self.seed)
        positions = sim.random_positions(self.n, self.radius, seed=rng)
        velocities = random_directions(self.n, self.v0, rng)
        return sim.Simulation(
            positions,
            velocities,
            self.radius,
            self.masses(),
            species=self.labels(),
            restitution=self.restitution(),
            tc=self.contact_time(),
        )

    @property
    def stop(self):
        return {"collisions_per_disc": self.collisions_per_disc}

    def initial_state(self, simulation):
        # last: (time, pair collisions) at the previous frame; collapsed: how the run collapsed, if it did.
        return {"last": None, "collapsed": None}

    def track(self, frame, run):
        """Watch for a collapse: collisions far faster than kinetic theory's rate."""
        if run.collapsed is None and self.contact_time() == 0.0 and run.last is not None:
            pairs, elapsed = frame.pair_collisions - run.last[1], frame.time - run.last[0]
            n = len(frame.masses)  # the discs there are now (a change may add or remove some)
            expected = collision_rate(n, self.radius, frame.speeds.mean()) * n / 2.0 * elapsed
            if pairs > COLLAPSE_RATE * expected and pairs > 0:
                sign = (
                    f"pair collisions at {pairs / expected:.0f} times kinetic theory's rate"
                    if expected > 0
                    else f"{pairs} pair collisions without the clock moving"
                )
                run.collapsed = {"simulated_time": frame.time, "sign": sign}
        run.last = (frame.time, frame.pair_collisions)

    def collapse(self, run):
        return super().collapse(run) or run.collapsed

    def observe(self, frame, run):
        """Distance of each species' speeds from its Maxwell-Boltzmann law at
        the run's kT (mean kinetic energy per disc)."""
        speeds = frame.speeds
        masses = frame.masses
        energy = frame.kinetic_energies.sum()
        kT = energy / len(masses)
        labels = frame.species
        quality = {
            f"quality/maxwell_ks/{name}": maxwell_ks(speeds[labels == s], masses[labels == s][0], kT)
            for s, name in self.species.items()
            if (labels == s).any()
        }
        if self.restitution() == 1.0:  # elastic: the energy must stay put, from the last change it made on
            e0 = run.energy_since(frame)
            quality["quality/energy_drift"] = (energy - e0) / e0
        return quality

    def summary(self, run):
        """kT (E / N), and, in an elastic gas, each species' distance from the Maxwell law at that kT."""
        import sim

        simulation = run.simulation
        kT = simulation.kinetic_energy() / simulation.n
        if self.restitution() != 1.0:  # a cooling gas is not Maxwellian: nothing to compare with
            return {"kT": kT}
        speeds, labels, masses = sim.speeds(simulation.velocities), simulation.species, simulation.masses
        return {
            "kT": kT,
            "maxwell": {
                name: maxwell_distance(speeds[labels == s], masses[labels == s][0], kT)
                for s, name in self.species.items()
                if (labels == s).any()
            },
        }


class MixtureScene(EquilibriumScene):
    """Problem 2: half the discs m0, half mass_ratio x m0: both reach the same kT."""

    name = "mixture"
    PARAMETERS = (
        N.but(default=50_000),
        SEED,
        RADIUS,
        LIGHT_MASS,
        MASS_RATIO,
        V0.but(default=5.0),
        PER_DISC,
        GAS_FPS,
        FRAME_COUNT,
        *GAS_PICTURE,
    )
    PRESETS = EquilibriumScene.PRESETS
    MEASURED = {
        "draft": "1.9 s, 5 MB, |T heavy / T light - 1| 0.016",
        "standard": "4.8 s, 65 MB, 0.010",
        "precise": "14 s, 54 MB, 0.008",
    }
    species = {0: "light", 1: "heavy"}

    def prepare(self):
        if not checks.MASSES[0] <= self.mass * self.mass_ratio <= checks.MASSES[1]:
            raise ParameterError(
                f"{{mass}} x {{mass_ratio}} = {self.mass * self.mass_ratio:g}: the heavy discs' "
                f"mass must be from {checks.MASSES[0]:g} to {checks.MASSES[1]:g}",
                "mass",
                "mass_ratio",
            )
        super().prepare()

    def mean_mass(self):
        return 0.5 * self.mass * (1.0 + self.mass_ratio)

    def labels(self):
        return np.arange(self.n) % 2

    def masses(self):
        return np.where(self.labels() == 0, self.mass, self.mass * self.mass_ratio)

    def summary(self, run):
        """As the equilibrium's, with the species' temperature ratio, and in an elastic gas what kinetic
        theory gives each species at equilibrium: the common kT, and a mean speed of sqrt(pi kT / 2m)."""
        import sim

        simulation = run.simulation
        out = super().summary(run)
        kT = out["kT"]
        out["temperature_ratio"] = finite(
            temperature_ratio(sim.kinetic_energies(simulation.velocities, simulation.masses), simulation.species)
        )
        if self.restitution() == 1.0:
            out["theory"] = {
                name: {"mean_kinetic_energy": kT, "mean_speed": math.sqrt(math.pi * kT / (2 * m))}
                for name, m in (("light", self.mass), ("heavy", self.mass * self.mass_ratio))
            }
        return out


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

    name = "dissipation"
    PARAMETERS = MixtureScene.PARAMETERS + (XI, TC)
    plots = {"temperature": "temperature ratio, heavy over light"}
    series = {"temperature/heavy_over_light": "T heavy / T light"}
    temperature = "species"

    def restitution(self):
        return self.xi

    def contact_time(self):
        return self.tc

    @property
    def title(self):
        return f"ξ = {self.xi:g}: "

    def observe(self, frame, run):
        return {"temperature/heavy_over_light": temperature_ratio(frame.kinetic_energies, frame.species)}


class DissipationScene(Scene):
    """Problem 3: the mixture losing energy in every collision, for several xi side by side.

    Restitution xi < 1 for every collision, walls included; one simulation for
    each xi, from the same seed, each under the entity subtree `xi_<value>/`.
    100 frames over the run, well under one collision per disc between frames."""

    name = "dissipation"
    # The energies are the result: every frame. The boxes of 4 000 discs cost
    # 10x the simulation per frame, so they are recorded every 5th.
    PARAMETERS = (
        N.but(default=4000),
        SEED,
        RADIUS.but(default=0.001),
        LIGHT_MASS.but(default=1.0),
        MASS_RATIO,
        V0.but(default=2.0),
        PER_DISC.but(default=15.0),
        XI.but(
            name="xis",
            default=(1.0, 0.9, 0.8),
            kind="numbers",
            option="--xi",
            help="restitution coefficient of every collision, walls included; repeat --xi for runs side by side",
        ),
        TC.but(
            default=None,
            optional=True,
            help=TC.help.replace(
                "(0: off)",
                "(0: off, and the gas "
                f"collapses from xi = 0.6 down). Default: {TC_FRACTION:g} of the mean free time at the start "
                "(2.2e-7 at the defaults): measured, the cooling curve of t_c -> 0 within its error at every "
                "xi, at no cost in time",
            ),
        ),
        GAS_FPS,
        FRAME_COUNT,
        *picture(color="speed", fields=True, box_every=5),
    )  # fields: it clusters
    PRESETS = {"draft": {"n": 1000}, "standard": {}, "precise": {"n": 16_000}}
    MEASURED = {
        "draft": "1.9 s, 1.5 MB, spread of the final T ratio over seeds 0.027",
        "standard": "2.0 s, 3.6 MB, 0.034",
        "precise": "2.9 s, 12 MB, 0.019",
    }
    species = MixtureScene.species
    plots = CoolingMixture.plots
    series = CoolingMixture.series
    temperature = CoolingMixture.temperature

    def prepare(self):
        if self.tc is None:
            self.tc = default_contact_time(self.n, self.radius, self.v0)
        shared = {name: value for name, value in self.parameters().items() if name != "xis"}
        self.runs = [CoolingMixture(**shared, xi=xi) for xi in self.xis]
        self.fps = self.runs[0].fps

    def parts(self):
        return [(f"xi_{run.xi:g}/", run) for run in self.runs]

    @property
    def stop(self):
        return self.runs[0].stop
