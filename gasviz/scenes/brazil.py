"""The Brazil-nut effect: a large disc (the intruder) at the bottom of a bed of
small discs on a vibrating floor rises to the top.

Units: the small discs are 1 across and of mass 1, gravity is 1 along -y. The
floor moves as y = A sin(w t), with A = `amplitude` and w set by the shaking
strength Gamma = A w^2 / g (`gamma`). The intruder is `size_ratio` times as
wide and `mass_ratio` times as heavy (by default as dense: size_ratio^2), and
starts on the floor in the middle of the box; the small discs are dropped at
random above and beside it, as many as make `layers` rows at rest across
the box's `width`. Walls all round, the ceiling high above the bed.

Measured at every frame: the intruder's height (its centre above the floor's
mean) and the bed's surface (where the top SURFACE_SHARE of the small discs'
centres begin, plus a radius). The intruder has risen when its top reaches
the surface; the summary gives when, in time and in cycles of the floor.
"""

import math

import numpy as np

from . import checks
from .base import FPS, N, SEED, Scene, picture
from .checks import ParameterError
from .gas import TC, XI
from .parameters import Parameter, scannable

SMALL, INTRUDER = 0, 1
RADIUS = 0.5  # a small disc's
SURFACE_SHARE = 0.05  # the surface: where the top 5 % of the small discs' centres begin
PLACED_PACKING = 0.3  # the small discs are dropped from a region filled this much
HEADROOM = 3.0  # the box's height over the dropped bed's
LAYERS = 10.0  # where neither n nor layers is given


class BrazilNutScene(Scene):
    """A large disc at the bottom of a vibrated bed rises to the top."""

    name = "brazil-nut"
    PARAMETERS = (
        N.but(
            default=None,
            optional=True,
            help="number of small discs (default: --layers rows across --width; give one of the two)",
        ),
        SEED,
        Parameter("width", 20.0, "the box's width", unit="small diameters", low=2.0, high=1e4),
        Parameter(
            "layers",
            None,
            f"rows the small discs make at rest across the box (default {LAYERS:g}, where --n is not given)",
            unit="rows",
            optional=True,
            high=1e4,
        ),
        Parameter(
            "size_ratio",
            4.0,
            "the intruder's diameter over a small disc's",
            unit="small diameters",
            low=1.0,
            high=100.0,
            low_included=True,
        ),
        Parameter(
            "mass_ratio",
            None,
            "the intruder's mass over a small disc's (default: as dense, size_ratio^2)",
            unit="small disc masses",
            optional=True,
            low=checks.MASS_RATIOS[0],
            high=checks.MASS_RATIOS[1],
        ),
        Parameter(
            "gamma",
            3.0,
            "shaking strength A w^2 / g: the floor's greatest acceleration over gravity's",
            low=0.0,
            high=1e4,
        ),
        Parameter("amplitude", 1.0, "the floor's amplitude A", unit="small diameters", low=0.0, high=100.0),
        XI.but(
            default=0.7,
            help="restitution coefficient of every collision, the floor's included (at 0.9 the bed "
            "is a gas, and a heavy intruder stays at the bottom)",
        ),
        TC.but(
            default=1e-4, help=TC.help.replace("(0: off)", "(0: off; a bed in gravity then collapses onto the floor)")
        ),
        Parameter("until_time", 300.0, "simulated time of the run", unit="(small diameter / g)^1/2", low=0.0),
        FPS.but(default=2.0, help="frames per unit of simulated time (recorded, and where the heights are sampled)"),
        *picture(color="species"),
    )
    PRESETS = {"draft": {"until_time": 100.0}, "standard": {}, "precise": {"until_time": 1000.0}}
    # The rise comes within the draft's 100 time units: the presets differ in how long the bed is watched after.
    MEASURED = {
        "draft": "4.1 s, 6.9 MB, the intruder at the surface after 22 floor cycles: the mean over seeds 0-2, "
        "which spread by 5",
        "standard": "9.9 s, 21 MB, the same rise",
        "precise": "25 s, 71 MB, the same rise",
    }
    MEASURED_ON = "22 December 2026"
    species = {SMALL: "small", INTRUDER: "intruder"}
    maxwell = False  # a shaken bed is no gas in equilibrium
    in_gravity = True
    vibrating = True
    plots = {"height": "heights: the intruder's, the bed's surface, the floor"}
    series = {"height/intruder": "intruder (centre)", "height/surface": "bed surface", "height/floor": "floor"}
    no_removal = "its intruder is followed by its number"

    def prepare(self):
        self.intruder_radius = self.size_ratio * RADIUS
        if 2.0 * self.intruder_radius >= self.width:
            raise ParameterError(
                f"the intruder ({{size_ratio}} {self.size_ratio:g}) is as wide as the box ({{width}} {self.width:g})",
                "size_ratio",
                "width",
            )
        self.n = checks.discs_in_rows(self.n, self.layers, LAYERS, self.width, "small discs")
        self.layers = self.n / self.width
        if self.mass_ratio is None:
            self.mass_ratio = self.size_ratio**2
        self.omega = math.sqrt(self.gamma / self.amplitude)  # Gamma = A w^2 / g, g = 1
        area = self.n * math.pi * RADIUS**2 + math.pi * self.intruder_radius**2
        self.placed_height = area / (PLACED_PACKING * self.width) + 2.0 * self.intruder_radius
        self.height = HEADROOM * self.placed_height + self.amplitude
        checks.frames(self.fps * self.until_time, ("fps", "until_time"))

    def parameters(self):
        return {**super().parameters(), "omega": self.omega}

    def expected_duration(self):
        return self.until_time

    @property
    def tracked(self):
        return {"intruder": self.n}

    def build(self):
        import sim

        rng = np.random.default_rng(self.seed)
        # On the floor at its highest reach, so that the floor never starts inside it.
        intruder = np.array([[0.5 * self.width, self.amplitude + self.intruder_radius]])
        small = sim.random_positions(
            self.n,
            RADIUS,
            region=(0.0, self.amplitude, self.width, self.amplitude + self.placed_height),
            seed=rng,
            avoid=(intruder, np.array([self.intruder_radius])),
        )
        positions = np.vstack([small, intruder])
        velocities = 0.1 * rng.normal(size=(self.n + 1, 2))
        velocities[-1] = 0.0
        radii = np.r_[np.full(self.n, RADIUS), self.intruder_radius]
        masses = np.r_[np.ones(self.n), self.mass_ratio]
        return sim.Simulation(
            positions,
            velocities,
            radii,
            masses,
            box=(self.width, self.height),
            gravity=(0.0, -1.0),
            floor_vibration=(self.amplitude, self.omega),
            restitution=self.xi,
            tc=self.tc,
            species=np.r_[np.full(self.n, SMALL), INTRUDER],
            seed=self.seed,
        )

    @property
    def stop(self):
        return {"until_time": self.until_time}

    def initial_state(self, simulation):
        # risen: the time the intruder's top first reached the surface (None: not yet); heights: per frame.
        return {"risen": None, "heights": []}

    def heights(self, frame):
        """(the intruder's centre, the bed's surface) at `frame`, above the floor's mean height (0)."""
        small = frame.positions[: self.n, 1]
        surface = float(np.quantile(small, 1.0 - SURFACE_SHARE)) + RADIUS
        return float(frame.positions[self.n, 1]), surface

    def track(self, frame, run):
        intruder, surface = self.heights(frame)
        run.heights.append((frame.time, intruder, surface))
        if run.risen is None and intruder + self.intruder_radius >= surface:
            run.risen = frame.time

    def observe(self, frame, run):
        intruder, surface = self.heights(frame)
        return {
            "height/intruder": intruder,
            "height/surface": surface,
            "height/floor": self.amplitude * math.sin(self.omega * frame.time),
        }

    def summary(self, run):
        """When the intruder's top reached the bed's surface (time and floor cycles; None: it did not),
        where it ended and where it stayed on average from then on, as shares of the surface's height."""
        _, intruder, surface = run.heights[-1]
        cycles = None if run.risen is None else run.risen * self.omega / (2.0 * math.pi)
        after = [h / s for t, h, s in run.heights if run.risen is not None and t >= run.risen]
        return {
            "brazil_nut": {
                "risen": run.risen is not None,
                "rise_time": run.risen,
                "rise_cycles": cycles,
                "final_height": intruder / surface,
                "height_after_rise": float(np.mean(after)) if after else None,
                "surface": surface,
                "omega": self.omega,
            }
        }


SCANNED = scannable(BrazilNutScene.PARAMETERS)  # what a Brazil-nut scan may vary
