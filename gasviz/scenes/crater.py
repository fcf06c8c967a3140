"""Problem 4: a heavy projectile hits a bed of discs at rest and digs a crater.

Bed: `n` equal discs (mass 1) placed at random in the lower `bed_depth` of a
box `width` wide and `bed_depth` + 0.5 high (the study's: the lower half of the
unit box), at packing fraction `packing`; their radius follows. Projectile:
`mass_ratio` x the mass and `radius_ratio` x the radius of a bed disc, from the
middle, 0.25 above the bed, at (0, -speed). A projectile whose bottom comes
within FLOOR_RADII of its radii of the floor is reported: the floor, not the
bed, stopped it, and its crater is no longer the bed's.
Restitution `xi` for every collision. The run stops when `energy_fraction` of
the initial kinetic energy remains, or at the simulated time `until_time` if given (a
scan in xi needs that: near xi = 1 the energy hardly falls, and the bed boils
long before it does).

The TC model is on: t_c = 1e-6 by default. Without it the bed collapses
(2 000 discs, xi = 0.5: the clock stalls at t = 0.19 after 2.1 million pair
collisions with 60 % of the energy left). Measured on the default bed: t_c from
1e-7 to 1e-4 all finish, after 29 000 - 51 000 pair collisions, with 721 - 867
discs displaced; 1e-6 changes the crater by under 2 % against 1e-7 and turns
3 % of the collisions elastic; 1e-3 doubles the crater (1 580 discs): too long.

With `gravity` g > 0 the bed has weight: its discs are first dropped from
where they were placed and settle for SETTLE_FALLS times the time a disc takes
to fall the bed's depth (kept on disk: see gasviz.scenes.beds), on a floor held
at `bed_temperature` (in units of a bed disc's weight times its diameter, m g d),
under a TC time of its own (SETTLE_TC).
A bed at rest on a plain floor cools for ever through its surface, and a packed
bed of hard discs collides the faster the colder it is: the warm floor keeps
the settling's cost per unit time bounded (docs/study.md, "Beds at rest"). The
run itself has the scene's t_c, under which the bed's inside is inelastic
again and slowly cools: its cost per unit time doubled over the 0.32 of the
default run at g = 10, which is why the run is kept that short. The projectile
then starts one of its radii above the settled bed's top, and the run stops at
`until_time` (the energy stop does not hold where energy goes into height). The
Froude number of the impact, Fr = v^2 / (g D) with v the speed at impact and D
the projectile's diameter, is in the summary.
"""

import math

import numpy as np

from ..analysis import crater_depth, displaced, excavated_area
from . import beds, checks
from .base import FPS, N, SEED, Scene, picture
from .checks import ParameterError
from .gas import TC, XI
from .parameters import Parameter, scannable

BED, PROJECTILE = 0, 1
ABOVE_BED = 0.5  # the box's height above the bed; the projectile starts half way up it
FLOOR_RADII = 3.0  # a gap under the projectile's lowest point of fewer of its radii: it reached the floor
ENERGY_FRACTION = 0.1  # the study's stop: a tenth of the kinetic energy left
BED_TEMPERATURE = 1e-3  # the floor's, in gravity: in bed disc weights x diameters
SETTLE_FALLS = 6.0  # a bed in gravity settles for this many times sqrt(2 depth / g) (its surface stops by 2)
# ... with t_c this many times sqrt(d / g), d a disc's diameter: long beside the time between a resting disc's
# collisions, so that inside the bed they are elastic and the warm floor holds it at its temperature (at the
# run's t_c of 1e-6 the bed's inside loses what the floor gives within a few rows: at g = 1 it cooled to
# 4e-5 m g d, colliding faster and faster, 1e8 pair collisions per unit time and rising).
SETTLE_TC = 0.02


def impact_time(speed, until_time):
    """The simulated time a run takes: `until_time`, or about 1.6 / speed for
    the energy to fall to a tenth (0.31 at the default speed of 5)."""
    return until_time if until_time is not None else 1.6 / speed


class CraterScene(Scene):
    """Problem 4: a heavy projectile digs a crater in a bed of discs at rest."""

    name = "crater"
    PARAMETERS = (
        N.but(
            default=2000,
            low=1,
            help="number of bed discs (their radius follows from the packing and the bed's "
            "area: to deepen the bed with the same discs, raise n in proportion)",
        ),
        SEED,
        Parameter("width", 1.0, "the box's width, and the bed's", unit="length", low=1e-6, high=1e6, low_included=True),
        Parameter(
            "bed_depth",
            0.5,
            "the bed's depth; the box is 0.5 higher, the projectile starting 0.25 above the bed",
            unit="length",
            low=1e-6,
            high=1e6,
            low_included=True,
        ),
        Parameter(
            "packing", 0.5, "packing fraction of the bed (random placement jams near 0.547)", high=checks.RANDOM_PACKING
        ),
        Parameter(
            "mass_ratio",
            25.0,
            "projectile mass over a bed disc's",
            unit="bed disc masses",
            low=checks.MASS_RATIOS[0],
            high=checks.MASS_RATIOS[1],
            tested=checks.TESTED_MASS_RATIOS,
        ),
        Parameter(
            "radius_ratio",
            5.0,
            "projectile radius over a bed disc's",
            unit="bed disc radii",
            low=0.01,
            low_included=True,
        ),
        Parameter(
            "speed",
            5.0,
            "projectile speed, straight down",
            unit="length / time",
            low=checks.SPEEDS[0],
            high=checks.SPEEDS[1],
            low_included=True,
        ),
        Parameter(
            "gravity",
            0.0,
            "gravity's strength, straight down (0: the study's bed, without weight). Above 0 "
            "the bed is first poured and settled under it, paid once per bed (kept in $GASVIZ_CACHE, else "
            "~/.cache/gasviz), and the projectile starts one of its radii above the settled bed; a bed at "
            "rest collides often: a run costs minutes",
            unit="length / time^2",
            low=0.0,
            low_included=True,
            high=1e6,
        ),
        Parameter(
            "bed_temperature",
            BED_TEMPERATURE,
            "with --gravity, the floor's temperature, which keeps the bed at rest from "
            "cooling for ever (and colliding ever faster)",
            unit="bed disc weight x diameter",
            low=0.0,
            high=1.0,
        ),
        XI.but(default=0.5),
        TC.but(default=1e-6, help=TC.help.replace("(0: off)", "(0: off, and the bed collapses)")),
        Parameter(
            "energy_fraction",
            ENERGY_FRACTION,
            "stop when this fraction of the initial kinetic energy is left (not in gravity)",
            high=1.0,
            high_included=False,
            aliases=("energy_left",),
        ),
        Parameter(
            "until_time",
            None,
            "stop at this simulated time instead of at --energy-fraction (needed with --xi 1)",
            unit="time",
            optional=True,
            aliases=("until",),
        ),
        Parameter(
            "threshold",
            1.0,
            "a bed disc counts as displaced beyond this many radii",
            unit="bed disc radii",
            low_included=True,
        ),
        FPS.but(
            default=200.0,
            help="frames per unit of simulated time (recorded, and where the projectile's depth is sampled)",
        ),
        *picture(color="displacement"),
    )  # the crater's shape at a glance, as in the study's figure
    # The crater's spread over seeds is 3-5 % at any bed size (bed randomness, docs/tradeoffs.md), and
    # another bed size is another crater (the projectile scales with the bed's discs): the presets
    # keep the bed and change what is measured.
    PRESETS = {"draft": {"fps": 50.0, "box_every": 4}, "standard": {}, "precise": {"tc": 1e-7, "fps": 800.0}}
    MEASURED = {
        "draft": "1.6 s, 0.4 MB, energy curve between frames off by 1.4 %",
        "standard": "1.6 s, 1.2 MB, 0.6 %, t_c shifts the crater 0.8 %",
        "precise": "1.9 s, 3.1 MB, 0.2 %, t_c 0.4 %; the spread over seeds is 3-7 % in all three",
    }
    species = {BED: "bed", PROJECTILE: "projectile"}
    plots = {"crater": "bed discs displaced"}
    series = {"crater/displaced": "displaced by more than the threshold"}
    maxwell = False  # a bed struck from above is no gas in equilibrium
    no_removal = "its crater is measured disc by disc against where the bed's discs started"

    def prepare(self):
        self.in_gravity = self.thermal = self.gravity > 0  # its floor is held at the bed's temperature
        if not self.in_gravity and self.bed_temperature != BED_TEMPERATURE:
            raise ParameterError(
                "{bed_temperature} is the floor's temperature under {gravity}, where the bed is poured and "
                "settles; without gravity the bed is the study's, at rest, and has none: give {gravity} too",
                "bed_temperature",
                "gravity",
            )
        if self.in_gravity and self.energy_fraction != ENERGY_FRACTION:
            raise ParameterError(
                "{energy_fraction} does not hold with {gravity}: the bed's energy goes into height "
                "and back; the run stops at {until_time}",
                "energy_fraction",
                "gravity",
                "until_time",
            )
        if self.xi == 1 and self.until_time is None and not self.in_gravity:
            raise ParameterError(
                "with {xi} = 1 the bed never loses energy, so the {energy_fraction} stop never "
                "comes: give {until_time}",
                "xi",
                "energy_fraction",
                "until_time",
            )
        checks.energy(0.5 * self.mass_ratio * self.speed**2, ("speed", "mass_ratio"))
        checks.frames(self.fps * self.expected_duration(), ("fps",) + (("until_time",) if self.until_time else ()))
        self.radius = math.sqrt(self.packing * self.width * self.bed_depth / (self.n * math.pi))
        if 2.0 * self.radius > min(self.width, self.bed_depth):
            raise ParameterError(
                f"{{n}} = {self.n} bed discs at {{packing}} {self.packing:g} are {self.radius:.3g} in "
                f"radius: wider than the bed ({{width}} {self.width:g}, {{bed_depth}} "
                f"{self.bed_depth:g}); give more discs",
                "n",
                "packing",
                "width",
                "bed_depth",
            )
        room = min(0.5 * ABOVE_BED, 0.5 * self.width)
        if self.radius_ratio * self.radius >= room:
            raise ParameterError(
                f"the projectile (radius {self.radius_ratio * self.radius:.3g}, {{radius_ratio}} "
                f"{self.radius_ratio:g} bed radii) does not fit above the bed: at most "
                f"{room / self.radius:.3g}",
                "radius_ratio",
            )

    def parameters(self):
        return {
            **super().parameters(),
            "energy_fraction": None if self.stopped_in_time else self.energy_fraction,  # unused with a stop time
            "bed_radius": self.radius,
        }

    @property
    def stopped_in_time(self):
        """Whether the run stops at a time: one given, or, in gravity, the default one."""
        return self.until_time is not None or self.in_gravity

    def build(self):
        import sim

        r = self.radius
        rp = self.radius_ratio * r
        bed = sim.random_positions(self.n, r, region=(0.0, 0.0, self.width, self.bed_depth), seed=self.seed)
        velocities = np.zeros((self.n + 1, 2))
        if self.in_gravity:
            settle_time = SETTLE_FALLS * math.sqrt(2.0 * self.bed_depth / self.gravity)
            bed, velocities[: self.n] = beds.settled(
                bed,
                r,
                settle_time,
                restitution=self.xi,
                tc=SETTLE_TC * math.sqrt(2.0 * r / self.gravity),
                **self.physics,
            )
            start = bed[:, 1].max() + r + 2.0 * rp  # one projectile radius above the settled bed
        else:
            start = self.bed_depth + 0.5 * ABOVE_BED
        positions = np.vstack([bed, [[0.5 * self.width, start]]])
        velocities[-1] = (0.0, -self.speed)
        radii = np.r_[np.full(self.n, r), rp]
        masses = np.r_[np.ones(self.n), self.mass_ratio]
        species = np.r_[np.full(self.n, BED), PROJECTILE]
        return sim.Simulation(
            positions, velocities, radii, masses, restitution=self.xi, tc=self.tc, species=species, **self.physics
        )

    @property
    def physics(self):
        """The box, and in gravity the gravity, the floor's temperature and the seed its draws are keyed on."""
        if not self.in_gravity:
            return {"box": self.box}
        return {
            "box": self.box,
            "gravity": (0.0, -self.gravity),
            "seed": self.seed,
            "wall_temperature": {"bottom": self.bed_temperature * self.gravity * 2.0 * self.radius},
        }

    def impact(self):
        """In gravity, the projectile's speed when it reaches the settled bed (one of its radii below where it
        starts) and the impact's Froude number v^2 / (g D); None without gravity."""
        if not self.in_gravity:
            return None
        speed = math.sqrt(self.speed**2 + 2.0 * self.gravity * self.radius_ratio * self.radius)
        return {"speed": speed, "froude": speed**2 / (self.gravity * 2.0 * self.radius_ratio * self.radius)}

    @property
    def box(self):
        return (self.width, self.bed_depth + ABOVE_BED)

    def initial_state(self, simulation):
        # bed: where the bed's discs start; lowest: the projectile's deepest point at a frame so far.
        return {"bed": simulation.positions[: self.n], "lowest": simulation.positions[self.n, 1]}

    @property
    def stop(self):
        return (
            {"until_time": self.expected_duration()}
            if self.stopped_in_time
            else {"energy_fraction": self.energy_fraction}
        )

    def expected_duration(self):
        return impact_time(self.speed, self.until_time)

    @property
    def tracked(self):
        return {"projectile": self.n}

    def added_at(self, x, y):
        """A projectile like the first, falling from the clicked point, or from the height the first started
        at where the click is lower (kept inside the walls)."""
        radius = self.radius_ratio * self.radius
        top = self.box[1] - radius
        return {
            "name": "projectile",
            "radius": radius,
            "mass": self.mass_ratio,
            "velocity": [0.0, -self.speed],
            "positions": [
                [
                    min(max(float(x), radius), self.width - radius),
                    min(max(float(y), self.bed_depth + 0.5 * ABOVE_BED), top),
                ]
            ],
        }

    def displaced(self, run, positions):
        """Bed discs moved farther than the threshold from where they started."""
        return displaced(run.bed, positions[: self.n], self.threshold * self.radius)

    def track(self, frame, run):
        run.lowest = min(run.lowest, frame.positions[self.n, 1])  # the first projectile (others may follow)

    def observe(self, frame, run):
        return {"crater/displaced": self.displaced(run, frame.positions)}

    def floor_clearance(self, run):
        """The smallest gap between the projectile and the floor, at a frame, in projectile radii."""
        projectile = self.radius_ratio * self.radius
        return float((run.lowest - projectile) / projectile)

    def summary(self, run):
        positions = run.simulation.positions
        clearance = self.floor_clearance(run)
        return {
            "crater": {
                "size": self.displaced(run, positions),
                "depth": crater_depth(run.bed, self.radius, run.lowest - self.radius_ratio * self.radius),
                "area": excavated_area(run.bed, positions[: self.n], self.radius, self.width, self.surface(run)),
                "floor_clearance": clearance,
                "reached_floor": bool(clearance < FLOOR_RADII),
                "impact": self.impact(),
            }
        }

    def surface(self, run):
        """The bed's surface at the start: where it was placed, or, settled in gravity, its highest disc's top."""
        return run.bed[:, 1].max() + self.radius if self.in_gravity else self.bed_depth


SCANNED = scannable(CraterScene.PARAMETERS)  # what a crater scan may vary
