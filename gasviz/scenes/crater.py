"""Problem 4: a heavy projectile hits a bed of discs at rest and digs a crater.

Bed: `n` equal discs (mass 1) placed at random in the lower half of the unit
box at packing fraction `packing`. Projectile: `mass_ratio` x the mass and
`radius_ratio` x the radius of a bed disc, from (0.5, 0.75) at (0, -speed).
Restitution `xi` for every collision. The run stops when `energy_left` of the
initial kinetic energy remains, or at the simulated time `until` if given (a
scan in xi needs that: near xi = 1 the energy hardly falls, and the bed boils
long before it does).

The TC model is on: t_c = 1e-6 by default. Without it the bed collapses
(2 000 discs, xi = 0.5: the clock stalls at t = 0.19 after 2.1 million pair
collisions with 60 % of the energy left). Measured on the default bed: t_c from
1e-7 to 1e-4 all finish, after 29 000 - 51 000 pair collisions, with 721 - 867
discs displaced; 1e-6 changes the crater by under 2 % against 1e-7 and turns
3 % of the collisions elastic; 1e-3 doubles the crater (1 580 discs): too long.
"""

import math

import numpy as np

import sim

from . import checks
from .base import Scene
from .checks import ParameterError

BED, PROJECTILE = 0, 1


def check_parameters(n, fps, packing, mass_ratio, radius_ratio, speed, xi, tc, energy_left, threshold, until):
    """ParameterError naming the first parameter out of its range."""
    checks.count("n", n)
    checks.number("fps", fps)
    checks.number("packing", packing, high=checks.RANDOM_PACKING)
    checks.number("mass_ratio", mass_ratio, *checks.MASS_RATIOS)
    checks.number("radius_ratio", radius_ratio, 0.01, math.inf, low_included=True)
    checks.number("speed", speed, *checks.SPEEDS, low_included=True)
    checks.fraction("xi", xi)
    checks.number("tc", tc, low_included=True)
    checks.fraction("energy_left", energy_left, open_ends=True)
    checks.number("threshold", threshold, low_included=True)
    if until is not None:
        checks.number("until", until)
    if xi == 1 and until is None:
        raise ParameterError("with {xi} = 1 the bed never loses energy, so the {energy_left} stop never comes: "
                             "give {until}", "xi", "energy_left", "until")
    checks.energy(0.5 * mass_ratio * speed**2, ("speed", "mass_ratio"))
    checks.frames(fps * impact_time(speed, until), ("fps",) + (("until",) if until else ()))


def impact_time(speed, until):
    """The simulated time a run takes: `until`, or about 1.6 / speed for the
    energy to fall to a tenth (0.31 at the default speed of 5)."""
    return until if until is not None else 1.6 / speed


class CraterScene(Scene):
    name = "crater"
    species = {BED: "bed", PROJECTILE: "projectile"}
    plots = {"crater": "bed discs displaced"}
    series = {"crater/displaced": "displaced by more than the threshold"}
    color = "displacement"  # the crater's shape at a glance, as in the study's figure
    maxwell = False  # a bed struck from above is no gas in equilibrium

    def __init__(self, n=2000, seed=0, fps=200.0, packing=0.5, mass_ratio=25.0, radius_ratio=5.0,
                 speed=5.0, xi=0.5, tc=1e-6, energy_left=0.1, threshold=1.0, until=None):
        super().__init__(n, seed, fps)
        check_parameters(n=n, fps=fps, packing=packing, mass_ratio=mass_ratio, radius_ratio=radius_ratio,
                         speed=speed, xi=xi, tc=tc, energy_left=energy_left, threshold=threshold, until=until)
        self.packing = packing
        self.mass_ratio = mass_ratio
        self.radius_ratio = radius_ratio
        self.speed = speed
        self.xi = xi
        self.tc = tc
        self.energy_left = energy_left
        self.threshold = threshold  # displacement counted, in bed-disc radii
        self.until = until
        self.radius = math.sqrt(packing * 0.5 / (n * math.pi))
        if radius_ratio * self.radius >= 0.25:
            raise ParameterError(f"the projectile (radius {radius_ratio * self.radius:.3g}, {{radius_ratio}} "
                                 f"{radius_ratio:g} bed radii) does not fit above the bed: at most "
                                 f"{0.25 / self.radius:.3g}", "radius_ratio")
        self.lowest = np.inf

    def parameters(self):
        return {**super().parameters(), "packing": self.packing, "mass_ratio": self.mass_ratio,
                "radius_ratio": self.radius_ratio, "speed": self.speed, "xi": self.xi, "tc": self.tc,
                "energy_left": self.energy_left if self.until is None else None,  # unused with a stop time
                "threshold": self.threshold, "until": self.until,
                "bed_radius": self.radius}

    def build(self):
        r = self.radius
        rp = self.radius_ratio * r
        self.bed = sim.random_positions(self.n, r, region=(0.0, 0.0, 1.0, 0.5), seed=self.seed)
        positions = np.vstack([self.bed, [[0.5, 0.75]]])
        velocities = np.zeros((self.n + 1, 2))
        velocities[-1] = (0.0, -self.speed)
        radii = np.r_[np.full(self.n, r), rp]
        masses = np.r_[np.ones(self.n), self.mass_ratio]
        species = np.r_[np.full(self.n, BED), PROJECTILE]
        self.lowest = 0.75
        return sim.Simulation(positions, velocities, radii, masses, restitution=self.xi, tc=self.tc,
                              species=species)

    @property
    def stop(self):
        return {"energy_fraction": self.energy_left} if self.until is None else {"until_time": self.until}

    def expected_duration(self):
        return impact_time(self.speed, self.until)

    @property
    def tracked(self):
        return {"projectile": self.n}

    def displaced(self, positions):
        moved = np.linalg.norm(positions[: self.n] - self.bed, axis=1)
        return int((moved > self.threshold * self.radius).sum())

    def track(self, frame, simulation):
        self.lowest = min(self.lowest, frame.positions[-1, 1])  # the projectile's deepest point at a frame

    def observe(self, frame, simulation):
        return {"crater/displaced": self.displaced(frame.positions)}

    def excavated_area(self, positions):
        """Area of the grid cells (side 4 bed radii) of the bed that held bed
        discs at the start and hold none at the end."""
        side = 4 * self.radius
        shape = (math.ceil(1.0 / side), math.ceil(0.5 / side))

        def occupied(points):
            inside = points[:, 1] < 0.5
            counts, _, _ = np.histogram2d(points[inside, 0], points[inside, 1], bins=shape,
                                          range=((0, shape[0] * side), (0, shape[1] * side)))
            return counts > 0

        return float((occupied(self.bed) & ~occupied(positions[: self.n])).sum() * side * side)

    def summary(self, simulation):
        positions = simulation.positions
        surface = self.bed[:, 1].max() + self.radius
        rp = self.radius_ratio * self.radius
        return {"crater": {
            "size": self.displaced(positions),
            "displaced_threshold": self.threshold * self.radius,
            "depth": float(max(0.0, surface - (self.lowest - rp))),
            "area": self.excavated_area(positions),
        }}
