"""A granular atmosphere: discs in gravity above a thermal floor, the box
periodic from side to side.

Units: discs 1 across and of mass 1, the floor at temperature T_w = 1, so
that thermal speeds and times are of order 1. Gravity g = 1 / H along -y,
H the scale height kT / m g in diameters. The box is `width` wide and holds
`layers` x `width` discs: as many as would make `layers` rows resting on the
floor. The discs start at random in the lower part of the box at the floor's
temperature; the profiles are averaged from `settle` on.

Elastic (xi = 1), the gas is in equilibrium at T_w: its density of centres
follows the barometric law n(y) ~ exp(-y / H) where it is dilute, and
hydrostatic balance with Henderson's equation of state where it is not
(gasviz.theory); its temperature is T_w at every height. Inelastic, the
collisions cool it as it rises: the temperature falls with height, and with
enough layers a dense cold layer floats on a dilute hot one next to the floor
(the granular Leidenfrost state of Eshuis et al., PRL 95, 258001, 2005; they
shook the floor, here it is thermal).
"""

import math

import numpy as np

from .. import theory
from . import checks
from .base import FPS, N, SEED, Scene, picture
from .checks import ParameterError
from .gas import TC, XI
from .parameters import PHYSICS, Parameter

DIAMETER = 1.0
RADIUS = 0.5 * DIAMETER
KT_FLOOR = 1.0
# The profiles are measured in bins of a tenth of the scale height (at least a diameter), and compared
# with theory leaving out the layering of a dense fluid next to the floor (within WALL_LAYERS diameters
# of it), and heights where the density is under FEW of its largest (too few discs there to measure a
# few per cent). They are drawn up to DRAWN scale heights above the resting layers.
BINS_PER_SCALE_HEIGHT = 10.0
DRAWN = 6.0
WALL_LAYERS = 3.0
FEW = 0.1
# Where the densest layer lies more than LIFTED diameters above the floor, with the floor's density
# under FLOATING of it, the gas floats on its hot bottom: the Leidenfrost state (a density inversion).
LIFTED = 3.0
FLOATING = 0.8
# The box's height over the scale height, above the resting layers: the top holds exp(-12) of the gas.
HEADROOM = 12.0
# The packing the discs are placed at, in the lower part of the box.
PLACED_PACKING = 0.3
LAYERS = 2.0  # where neither n nor layers is given
# The theory's profiles are averaged over each bin from this many points in it (a bin of a scale
# height's tenth or more: the exponential's curvature over it is not negligible below H of a few).
POINTS_PER_BIN = 16


class AtmosphereScene(Scene):
    """Discs in gravity on a thermal floor: the barometric law, Henderson's hydrostatics, a Leidenfrost state."""

    name = "atmosphere"
    PARAMETERS = (
        N.but(
            default=None,
            optional=True,
            low=1,
            help="number of discs (default: --layers x --width; give one of the two)",
        ),
        SEED,
        Parameter(
            "width", 400.0, "the box's width, periodic from side to side", unit="disc diameters", low=3.0, high=1e5
        ),
        Parameter(
            "layers",
            None,
            f"rows of discs the gas would make resting on the floor (n = layers x width; "
            f"default {LAYERS:g}, where --n is not given)",
            unit="rows",
            optional=True,
            high=1e4,
            group=PHYSICS,
        ),
        Parameter(
            "scale_height",
            10.0,
            "the scale height kT / m g at the floor's temperature: gravity is 1 / scale_height",
            unit="disc diameters",
            low=0.01,
            high=1e5,
            group=PHYSICS,
        ),
        Parameter(
            "height",
            None,
            f"the box's height (default: {HEADROOM:g} scale heights above 2 x the resting "
            "layers, and at least twice the height the discs are placed in)",
            unit="disc diameters",
            optional=True,
            low=2.0,
            high=1e6,
        ),
        XI.but(help="restitution coefficient of pair collisions (the floor is thermal, the ceiling elastic)"),
        TC.but(
            default=1e-4,
            help=TC.help.replace("(0: off)", "(0: off; an inelastic gas in gravity then collapses onto the floor)"),
        ),
        Parameter("until_time", 2000.0, "simulated time of the run", unit="diameters / thermal speed", low=0.0),
        Parameter(
            "settle",
            None,
            "the profiles are averaged from this time on (default: a quarter of the run)",
            unit="diameters / thermal speed",
            optional=True,
            low_included=True,
        ),
        FPS.but(default=0.5, help="frames per unit of simulated time (recorded, and where the profiles are sampled)"),
        *picture(color="speed"),
    )
    PRESETS = {
        "draft": {"width": 200.0, "until_time": 500.0},
        "standard": {},
        "precise": {"width": 1000.0, "until_time": 8000.0, "box_every": 4},
    }
    # Measured by benchmarks/presets.py: the whole command with its recording, and the density's largest
    # deviation from hydrostatic balance (Henderson) over the heights compared, mean over 3 seeds.
    MEASURED = {
        "draft": "2.7 s, 2 MB, density within 8.5 % of Henderson's hydrostatics",
        "standard": "4.1 s, 12 MB, 2.6 %",
        "precise": "9.0 s, 29 MB, 1.6 %",
    }
    species = {0: "discs"}
    maxwell = True  # at each height the velocities are Maxwell's at T_w, elastic
    periodic = (True, False)
    in_gravity = True
    thermal = True
    plots = {
        "height": "centre of mass height: measured, and theory's (elastic)",
        "temperature": "temperature: the gas's, and the floor's",
    }
    series = {
        "height/measured": "measured",
        "height/theory": "hydrostatic, Henderson",
        "temperature/gas": "gas (mean kinetic energy per disc)",
        "temperature/floor": "floor",
    }
    profiles = {
        "density": "density by height: averaged (bars), barometric (dark), Henderson (orange)",
        "temperature": "temperature by height: averaged (bars), the floor's (dark)",
    }

    def prepare(self):
        self.n = checks.discs_in_rows(self.n, self.layers, LAYERS, self.width)
        self.layers = self.n / self.width
        self.placed_height = math.pi / 4.0 * self.layers / PLACED_PACKING + DIAMETER
        if self.height is None:
            self.height = max(HEADROOM * self.scale_height + 2.0 * self.layers, 2.0 * self.placed_height)
        if self.placed_height > self.height:
            raise ParameterError(
                f"{{height}} {self.height:g} is lower than the {self.placed_height:.3g} the discs are placed in",
                "height",
                "layers",
            )
        if self.xi < 1.0:  # no law to draw beside the density: the gas is not in equilibrium
            self.profiles = {**type(self).profiles, "density": "density by height: averaged (bars)"}
        if self.settle is None:
            self.settle = 0.25 * self.until_time
        if not self.settle < self.until_time:
            raise ParameterError(
                f"{{settle}} {self.settle:g} leaves nothing of the run ({{until_time}} {self.until_time:g}) to average",
                "settle",
                "until_time",
            )
        checks.frames(self.fps * self.until_time, ("fps", "until_time"))
        self.gravity = 1.0 / self.scale_height  # kT_w / (m H)
        self.bottom, self.top = RADIUS, self.height - RADIUS  # where a centre can be
        self.bin = max(DIAMETER, self.scale_height / BINS_PER_SCALE_HEIGHT)
        self.edges = self.bottom + np.arange(0.0, self.top - self.bottom + self.bin, self.bin)

    def parameters(self):
        return {**super().parameters(), "gravity": self.gravity}

    def expected_duration(self):
        return self.until_time

    def build(self):
        import sim

        rng = np.random.default_rng(self.seed)
        positions = sim.random_positions(self.n, RADIUS, region=(0.0, 0.0, self.width, self.placed_height), seed=rng)
        velocities = rng.normal(scale=math.sqrt(KT_FLOOR), size=(self.n, 2))
        return sim.Simulation(
            positions,
            velocities,
            RADIUS,
            1.0,
            box=(self.width, self.height),
            periodic=self.periodic,
            gravity=(0.0, -self.gravity),
            restitution=self.xi,
            wall_restitution=1.0,
            tc=self.tc,
            wall_temperature={"bottom": KT_FLOOR},
            seed=self.seed,
        )

    @property
    def stop(self):
        return {"until_time": self.until_time}

    def initial_state(self, simulation):
        # bin_counts, bin_energies: per bin of height, summed over the frames from `settle` on; frames: how
        # many; heights: the discs' mean heights summed over them.
        bins = len(self.edges) - 1
        return {"bin_counts": np.zeros(bins), "bin_energies": np.zeros(bins), "frames": 0, "heights": 0.0}

    def track(self, frame, run):
        if frame.time < self.settle:
            return
        heights = frame.positions[:, 1]
        run.bin_counts += np.histogram(heights, self.edges)[0]
        run.bin_energies += np.histogram(heights, self.edges, weights=frame.kinetic_energies)[0]
        run.heights += heights.mean()
        run.frames += 1

    # ---- theory ----
    def theory_density(self, heights):
        """Hydrostatic balance with Henderson's equation of state at T_w (elastic: the equilibrium)."""
        return theory.hydrostatic_density(heights, self.layers, self.scale_height, DIAMETER, self.bottom, self.top)

    def barometric_density(self, heights):
        return theory.barometric_density(heights, self.layers, self.scale_height, self.bottom, self.top)

    def binned(self, law, left):
        """`law` (a density against height) averaged over the bins starting at `left`, as the measured
        profile is."""
        offsets = (np.arange(POINTS_PER_BIN) + 0.5) / POINTS_PER_BIN * self.bin
        return law((np.asarray(left)[:, None] + offsets).ravel()).reshape(len(left), POINTS_PER_BIN).mean(axis=1)

    def theory_height(self):
        """The centre of mass's height in hydrostatic balance (elastic)."""
        if not hasattr(self, "_theory_height"):
            points = min(max(4001, int(200 * (self.top - self.bottom) / self.scale_height)), 400_001)
            y = np.linspace(self.bottom, self.top, points)
            n = self.theory_density(y)
            self._theory_height = float(np.trapezoid(n * y, y) / np.trapezoid(n, y))
        return self._theory_height

    def observe(self, frame, run):
        out = {
            "height/measured": float(frame.positions[:, 1].mean()),
            "temperature/gas": float(frame.kinetic_energies.mean()),
            "temperature/floor": KT_FLOOR,
        }
        if self.xi == 1.0:
            out["height/theory"] = self.theory_height()
        return out

    def profile(self, run):
        """(heights of the bins' middles, density of centres, temperature, counts) averaged over the
        frames so far from `settle` on; temperature NaN where no disc came."""
        middles = 0.5 * (self.edges[1:] + self.edges[:-1])
        density = run.bin_counts / (max(run.frames, 1) * self.width * self.bin)
        with np.errstate(invalid="ignore", divide="ignore"):
            temperature = np.where(run.bin_counts > 0, run.bin_energies / run.bin_counts, np.nan)
        return middles, density, temperature, run.bin_counts

    def profile_bars(self, run):
        """The density and temperature profiles so far against height, beside theory's (elastic: the
        barometric law, and Henderson's hydrostatics; the floor's temperature)."""
        heights, density, temperature, _ = self.profile(run)
        drawn = heights < self.bottom + DRAWN * self.scale_height + 2.0 * self.layers
        heights, density, temperature, left = heights[drawn], density[drawn], temperature[drawn], self.edges[:-1][drawn]
        if not hasattr(self, "_laws"):  # they hold at every frame: computed once
            self._laws = {"floor": np.full(len(left), KT_FLOOR)}
            if self.xi == 1.0:
                self._laws.update(
                    barometric=self.binned(self.barometric_density, left),
                    henderson=self.binned(self.theory_density, left),
                )
        density_laws = {k: v for k, v in self._laws.items() if k != "floor"}
        return {
            "density": {"left": left, "width": self.bin, "values": density, "laws": density_laws},
            "temperature": {
                "left": left,
                "width": self.bin,
                "values": np.nan_to_num(temperature),
                "laws": {"floor": self._laws["floor"]},
            },
        }

    def summary(self, run):
        """The averaged profiles against theory: elastic, the density's largest deviation from
        hydrostatic balance (Henderson) and from the barometric law over the heights compared (see
        BINS_PER_SCALE_HEIGHT), and the temperature's from T_w; inelastic, where the densest layer is and how
        dense the floor's is beside it (the Leidenfrost state), and the temperature at the floor and at
        the densest layer."""
        heights, density, temperature, counts = self.profile(run)
        out = {"frames_averaged": run.frames, "layers": self.layers, "scale_height": self.scale_height}
        if run.frames == 0:  # stopped before `settle`: nothing averaged
            return {"atmosphere": out}
        peak = int(np.argmax(density))
        compared = (heights > self.bottom + WALL_LAYERS * DIAMETER) & (density > FEW * density.max())
        out.update(
            {
                "floor_packing": float(density[0] * math.pi / 4.0),
                "densest_height": float(heights[peak]),
                "floor_over_densest": float(density[0] / density[peak]),
                "height": run.heights / run.frames,
            }
        )
        out["leidenfrost"] = bool(
            out["densest_height"] - self.bottom > LIFTED * DIAMETER and out["floor_over_densest"] < FLOATING
        )
        warm = counts > 0
        out["temperature_at_floor"] = float(temperature[0])
        out["temperature_at_densest"] = float(temperature[peak])
        if self.xi == 1.0 and compared.sum() >= 2:
            left = self.edges[:-1]
            hydrostatic = self.binned(self.theory_density, left)
            barometric = self.binned(self.barometric_density, left)
            out["theory_height"] = self.theory_height()
            out["density_deviation"] = {
                "henderson": float(np.max(np.abs(density[compared] / hydrostatic[compared] - 1.0))),
                "barometric": float(np.max(np.abs(density[compared] / barometric[compared] - 1.0))),
            }
            out["compared_heights"] = [float(heights[compared].min()), float(heights[compared].max())]
            # The barometric law's decay length, fitted to ln n over those heights (weighted by the counts).
            slope = np.polyfit(heights[compared], np.log(density[compared]), 1, w=np.sqrt(counts[compared]))[0]
            out["fitted_scale_height"] = float(-1.0 / slope)
            well = warm & (density > FEW * density.max())
            out["temperature_deviation"] = float(np.max(np.abs(temperature[well] / KT_FLOOR - 1.0)))
        return {"atmosphere": out}
