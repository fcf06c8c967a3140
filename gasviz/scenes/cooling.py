"""A granular gas cooling freely in a periodic box: the homogeneous cooling
state, and the clustering instability that ends it in a box wider than the
critical length L_c.

Units: the first species' discs are 1 across and of mass 1, and every disc
starts at temperature 1 (Maxwell's law, with no net momentum: the box has
no walls to take it). With `fraction` > 0 a second species of
`mass_ratio` x the mass and `radius_ratio` x the radius takes that share of
the discs. The box is square: `size` critical lengths wide (so many discs
follow at the packing), or as wide as `n` discs at the packing make it.

A cooling gas's clock runs away (Haff's law: t grows as 1 / sqrt(T)), so its
frames are spread by collisions, and the viewer opens on the frame timeline.
What each frame measures (gasviz.analysis, beside gasviz.theory): the
temperature against Haff's law with Enskog's rate, the fourth cumulant a2
against Sonine's, the species' temperature ratio against Garzo and Dufty's,
the longest shear wave over its noise against its linear growth, and the
coarse-grained density's variance over its start.
"""

import math

import numpy as np

from .. import analysis, theory
from ..recording.picture import FieldGrid
from . import checks
from .base import N, SEED, Scene, picture
from .checks import ParameterError
from .gas import FRAME_COUNT, PER_DISC, TC, TC_FRACTION, XI
from .parameters import Parameter

FIRST, SECOND = 0, 1
SIZE = 4.0  # the box's side in critical lengths, where neither it nor n is given
# From this many collisions per disc on, a gas started at Maxwell's law is in
# its scaling state: its a2 and its species' temperature ratio have settled.
SETTLED = 10.0
# A shear wave this far above its noise: the gas is no longer homogeneous (the
# noise itself gives 1, with a spread of about 0.5).
HOMOGENEOUS = 3.0
# A flow carrying every disc along the wave reads sqrt(N); the linear growth holds to about this share of it
# (measured: a box 2 L_c wide, packing 0.05, xi = 0.9, grows at the predicted rate to about 0.15 sqrt(N)).
GROWING = 0.15
LN10 = math.log(10.0)
# Thermal speeds (c = v / sqrt(2 T / m)) beyond which the tail is counted: Maxwell's law leaves exp(-c^2) of
# the discs there, 1.8 % and 0.19 %, enough to count in a gas of thousands.
TAIL = (2.0, 2.5)
# The fewest discs a box may hold: fewer have no temperature, a2 or shear wave to speak of.
FEWEST = 5
# The gas stops at the frame its temperature is down to this share of the start's. The round-off of the
# velocities' sum (the centre of mass moving at about 1e-16 of the thermal speed, for ever: no collision
# stops it) holds about 1e-32 of the start's energy; here it holds 1e-12 of the gas's, and below the
# gas's measures would be of round-off. (At xi = 0.5 the gas gets there in 130 collisions per disc; at
# the default 0.9 its 300 take it to 4e-13.) The temperature is read from the velocities at each frame:
# the engine's running kinetic energy, summed collision by collision, errs by round-off of the start's.
ROUND_OFF = 1e-20
# Batches the homogeneous frames are cut into to estimate how far a measure strays (batch means).
BATCHES = 4


def tail_key(c):
    """The entity path's part for the tail beyond c thermal speeds: beyond_2, beyond_2_5."""
    return f"beyond_{c:g}".replace(".", "_")


def species_names(mass_ratio, radius_ratio):
    """What the two species are called: by mass where they differ in mass, else by size."""
    if mass_ratio != 1.0:
        return ("light", "heavy") if mass_ratio > 1.0 else ("heavy", "light")
    if radius_ratio != 1.0:
        return ("small", "large") if radius_ratio > 1.0 else ("large", "small")
    return ("first", "second")


class CoolingScene(Scene):
    """A granular gas cooling in a periodic box: Haff's law, then vortices and clusters."""

    name = "cooling"
    PARAMETERS = (
        N.but(
            default=None,
            optional=True,
            help="number of discs (default: as many as fill a box --size critical "
            "lengths wide at the packing; give one of the two)",
        ),
        SEED,
        Parameter(
            "size",
            None,
            f"the box's side in critical lengths L_c: below 1 the gas stays homogeneous, above "
            f"it vortices and then clusters form (default {SIZE:g}, where --n is not given)",
            unit="L_c",
            optional=True,
            high=1e6,
        ),
        Parameter("packing", 0.1, "packing fraction", high=checks.RANDOM_PACKING),
        XI.but(
            default=0.9,
            high=1.0,
            high_included=False,
            help="restitution coefficient of every collision (below 1: an elastic gas does not cool)",
        ),
        Parameter(
            "fraction",
            0.0,
            "number fraction of the second species (0: one species)",
            low_included=True,
            high=1.0,
            high_included=False,
        ),
        Parameter(
            "mass_ratio",
            1.0,
            "mass of the second species' discs over the first's",
            unit="first's mass",
            low=checks.MASS_RATIOS[0],
            high=checks.MASS_RATIOS[1],
            tested=checks.TESTED_MASS_RATIOS,
        ),
        Parameter(
            "radius_ratio",
            1.0,
            "radius of the second species' discs over the first's",
            unit="first's radius",
            low=0.01,
            high=100.0,
            low_included=True,
        ),
        TC.but(
            default=None,
            optional=True,
            help=TC.help + f"; default {TC_FRACTION:g} of the mean free time at the "
            "start, which keeps the clusters from collapsing",
        ),
        PER_DISC.but(default=300.0),
        FRAME_COUNT,
        *picture(color="speed", fields=True),
    )
    PRESETS = {
        "draft": {"size": 2.0, "collisions_per_disc": 150.0},
        "standard": {},
        "precise": {"size": 8.0, "collisions_per_disc": 400.0},
    }
    # A box wider than L_c is homogeneous only briefly, and its longest waves already slow the cooling:
    # the rate fitted before the vortices is a few per cent below Enskog's at every preset.
    MEASURED = {
        "draft": "3.2 s, 3.8 MB, Haff's rate before the vortices 5.0 % below Enskog's: the mean over seeds "
        "0-2, which spread by 2.4 % (one run shows one of them)",
        "standard": "4.2 s, 18 MB, 5.5 % below, spread 1.7 %",
        "precise": "15 s, 60 MB, 3.8 % below, spread 0.8 %",
    }
    MEASURED_ON = "22 December 2026"
    plots = {
        "cooling": "log10 T / T0: measured, and Haff's law at Enskog's rate",
        "shape": "fourth cumulant a2 of the velocities: measured, and Sonine's",
        "modes": "log10: shear wave over its noise, its linear growth, density variance over its start",
        "tail": "log10 of the discs beyond 2 and 2.5 thermal speeds over Maxwell's share (0: Maxwell's tail)",
        "temperature": "temperature ratio of the species: measured, and Garzó and Dufty's",
    }
    series = {
        "cooling/measured": "measured",
        "cooling/haff": "Haff's law",
        "shape/sonine": "Sonine",
        "modes/shear": "longest shear wave / noise",
        "modes/linear": "its linear growth",
        "modes/density": "density variance / its start",
        "temperature/measured": "measured",
        "temperature/theory": "Garzó-Dufty",
    }
    fields_drawn = ("density", "temperature", "collisions")
    flow = True
    timeline = "frame"
    periodic = (True, True)
    guards = {
        **Scene.guards,
        "round_off": f"the gas had cooled to {ROUND_OFF:g} of its starting temperature, where round-off "
        f"begins to count (its centre of mass drifts with about 1e-32 of its energy, which no collision takes "
        f"away): the cooling scene stops there, before the collisions per disc asked for",
    }

    def prepare(self):
        if self.fraction == 0.0 and (self.mass_ratio != 1.0 or self.radius_ratio != 1.0):
            raise ParameterError(
                "{mass_ratio} and {radius_ratio} describe the second species: give it a share "
                "of the discs with {fraction}",
                "mass_ratio",
                "radius_ratio",
                "fraction",
            )
        if self.n is not None and self.size is not None:
            raise ParameterError("{n} and {size} both set the box: give one of them", "n", "size")
        names = species_names(self.mass_ratio, self.radius_ratio)
        self.species = {FIRST: names[0], SECOND: names[1]} if self.fraction > 0 else {FIRST: "discs"}
        if self.fraction == 0:  # one species: no temperature ratio to plot
            self.plots = {k: v for k, v in type(self).plots.items() if k != "temperature"}
        self.series = {
            **type(self).series,
            **{f"tail/{name}/{tail_key(c)}": f"{name}, beyond {c:g}" for name in self.species.values() for c in TAIL},
        }
        self.temperature = "species" if self.fraction > 0 else "run"
        self.masses_of = (1.0, self.mass_ratio)
        self.diameters = (1.0, self.radius_ratio)
        self.fractions = (1.0 - self.fraction, self.fraction)
        mean_area = sum(x * math.pi * d**2 / 4.0 for x, d in zip(self.fractions, self.diameters))
        self.density = self.packing / mean_area  # discs per unit area
        self.critical = self.critical_length()
        self.asked_size = self.size
        if self.n is None:
            self.size = SIZE if self.size is None else self.size
            held = self.density * (self.size * self.critical) ** 2
            self.n = round(held)
            if not self.n <= checks.MOST_DISCS:
                raise ParameterError(
                    f"{{size}} {self.size:g} takes {self.n:.3g} discs, more than {checks.MOST_DISCS:,}", "size"
                )
            if self.n < FEWEST:
                least = math.sqrt(FEWEST / self.density) / self.critical
                raise ParameterError(
                    f"{{size}} {self.size:g}: a box {self.size:g} critical lengths wide "
                    f"({self.size * self.critical:.3g} "
                    f"diameters; L_c = {self.critical:.4g} at {{xi}} {self.xi:g}) holds {held:.2g} discs at "
                    f"{{packing}} {self.packing:g}, and a cooling gas needs at least {FEWEST}: give {{size}} "
                    f"{least:.2g} or more",
                    "size",
                    "xi",
                    "packing",
                )
        elif self.n < FEWEST:
            raise ParameterError(f"{{n}} {self.n}: a cooling gas needs at least {FEWEST} discs", "n")
        self.side = math.sqrt(self.n / self.density)
        self.size = self.side / self.critical
        self.second = round(self.fraction * self.n)
        if self.fraction > 0 and not 0 < self.second < self.n:
            raise ParameterError(
                f"{{fraction}} {self.fraction:g} of {self.n} discs leaves a species with none: "
                f"give more discs or another fraction",
                "fraction",
                "n",
            )
        widest = max(self.diameters[s] for s in self.species)
        if self.side < 3.0 * widest:  # the engine's cells: 3 along a periodic side, each a contact across
            raise ParameterError(
                f"{{n}} {self.n} at {{packing}} {self.packing:g} makes a box {self.side:.3g} wide, "
                f"under 3 of the widest discs ({3 * widest:g}) that a periodic box needs: give "
                f"more discs",
                "n",
                "size",
                "packing",
            )
        if self.tc is None:
            self.tc = TC_FRACTION / self.collision_frequency()
        self.zeta0 = self.initial_cooling_rate()
        self.frame_collisions = self.collisions_per_disc / self.frames
        self.fps = self.frames / self.expected_duration()

    def parameters(self):
        return {**super().parameters(), "critical_length": self.critical, "side": self.side}

    # ---- what theory says of this gas ----
    def effective(self):
        """(diameter, mass): the one species whose theory stands for the mixture's in the estimates of
        L_c and of the clock (the mean diameter and mass); the first species' where it is alone."""
        return (
            sum(x * d for x, d in zip(self.fractions, self.diameters)),
            sum(x * m for x, m in zip(self.fractions, self.masses_of)),
        )

    def critical_length(self):
        """L_c (theory.critical_length); for a mixture, that of one species of its mean diameter, an estimate."""
        return theory.critical_length(self.xi, self.density, self.effective()[0])

    def collision_frequency(self):
        diameter, mass = self.effective()
        return theory.collision_frequency(self.density, diameter, 1.0, mass)

    def temperature_ratio(self):
        """T_second / T_first in the homogeneous cooling state (Garzo and Dufty), 1 for one species."""
        if self.fraction == 0:
            return 1.0
        return theory.temperature_ratio(self.xi, self.density, self.masses_of, self.diameters, self.fractions)

    def initial_cooling_rate(self):
        """zeta at the start's temperature, 1: Enskog's (with Sonine's a2) for one species; for a mixture,
        Garzo and Dufty's at the species' ratio in the cooling state, the gas's temperature 1."""
        if self.fraction == 0:
            return theory.cooling_rate(self.xi, self.density, 1.0, 1.0, 1.0)
        ratio = self.temperature_ratio()
        first = 1.0 / (self.fractions[0] + self.fractions[1] * ratio)
        return theory.partial_cooling_rates(
            self.xi, self.density, self.masses_of, self.diameters, self.fractions, (first, ratio * first)
        )[0]

    def haff(self, t):
        """The temperature at time t by Haff's law, from 1 at t = 0."""
        return theory.haff_temperature(t, 0.0, 1.0, self.zeta0)

    def expected_duration(self):
        """Simulated time to the stop in a gas that stays homogeneous: T falls by
        exp(-zeta / omega) a collision per disc, and Haff's law gives the time."""
        per_collision = self.zeta0 / self.collision_frequency()
        return 2.0 / self.zeta0 * math.expm1(0.5 * per_collision * self.collisions_per_disc)

    # ---- the run ----
    def labels(self):
        return (np.arange(self.n) < self.second).astype(np.int64)

    def build(self):
        import sim

        rng = np.random.default_rng(self.seed)
        labels = self.labels()
        radii = np.where(labels == SECOND, 0.5 * self.diameters[1], 0.5)
        masses = np.where(labels == SECOND, self.masses_of[1], 1.0)
        positions = np.empty((self.n, 2))
        placed = (np.empty((0, 2)), np.empty(0))
        for label in sorted(self.species, key=lambda s: -self.diameters[s]):  # the larger first: they fit better
            mine = labels == label
            r = 0.5 * self.diameters[label]
            positions[mine] = sim.random_positions(
                int(mine.sum()),
                r,
                region=(0.0, 0.0, self.side, self.side),
                seed=rng,
                avoid=placed if len(placed[1]) else None,
            )
            placed = (np.vstack([placed[0], positions[mine]]), np.r_[placed[1], np.full(int(mine.sum()), r)])
        velocities = rng.normal(size=(self.n, 2)) / np.sqrt(masses)[:, None]
        velocities -= (masses[:, None] * velocities).sum(axis=0) / masses.sum()  # no net momentum
        velocities *= math.sqrt(1.0 / analysis.granular_temperature(velocities, masses))  # T = 1 exactly
        return sim.Simulation(
            positions,
            velocities,
            radii,
            masses,
            box=(self.side, self.side),
            periodic=True,
            restitution=self.xi,
            tc=self.tc,
            species=labels,
        )

    @property
    def stop(self):
        return {"collisions_per_disc": self.collisions_per_disc}

    def guarded(self, frame, run):
        measured = run.measures[frame.index]["kT"]
        if measured <= ROUND_OFF * run.measures[min(run.measures)]["kT"]:
            return "round_off"
        return super().guarded(frame, run)

    def initial_state(self, simulation):
        # measures: frame index -> what that frame measured (see measure); grid: the density's cells.
        return {"measures": {}, "grid": FieldGrid(simulation.box, simulation.n)}

    def measure(self, state, grid):
        """What one moment shows of the cooling state (see the module's docstring): `state` is a
        sim.Frame or the sim.Simulation itself (both have positions, velocities, masses, species, time
        and pair_collisions), `grid` the FieldGrid whose cells the density is counted in."""
        labels, velocities, masses = state.species, state.velocities, state.masses
        out = {
            "collisions_per_disc": 2.0 * state.pair_collisions / len(state.masses),
            "time": state.time,
            "kT": analysis.granular_temperature(velocities, masses),
            "shear": analysis.shear_amplitude(state.positions, velocities, masses, (self.side, self.side)),
            "density": analysis.density_variance(grid.counts(state.positions)),
            "a2": {name: analysis.fourth_cumulant(velocities[labels == s]) for s, name in self.species.items()},
            "tail": {name: analysis.beyond_thermal(velocities[labels == s], TAIL) for s, name in self.species.items()},
        }
        if self.fraction > 0:
            energies = 0.5 * masses * np.einsum("ij,ij->i", velocities, velocities)
            out["ratio"] = float(energies[labels == SECOND].mean() / energies[labels == FIRST].mean())
        return out

    def track(self, frame, run):
        run.measures[frame.index] = self.measure(frame, run.grid)

    def observe(self, frame, run):
        m = run.measures[frame.index]
        first = run.measures[min(run.measures)]
        cooled = math.log(1.0 / m["kT"])
        out = {
            "cooling/measured": math.log10(m["kT"]),
            "cooling/haff": math.log10(self.haff(m["time"])),
            "modes/shear": math.log10(m["shear"]),
            "modes/linear": theory.shear_growth(self.xi, self.side, self.critical) * cooled / LN10,
            "modes/density": math.log10(m["density"] / first["density"]),
        }
        out.update({f"shape/{name}": value for name, value in m["a2"].items()})
        for name, shares in m["tail"].items():  # log10 of nothing is left out: a gap, not a fall to -inf
            out.update(
                {
                    f"tail/{name}/{tail_key(c)}": math.log10(share / math.exp(-c * c))
                    for c, share in zip(TAIL, shares)
                    if share > 0
                }
            )
        if self.fraction == 0:
            out["shape/sonine"] = theory.sonine_a2(self.xi)
        else:
            out["temperature/measured"] = m["ratio"]
            out["temperature/theory"] = self.temperature_ratio()
        return out

    @staticmethod
    def homogeneous(measures):
        """Of `measures` (in order), those from SETTLED collisions per disc on, up to the first whose
        shear wave stands HOMOGENEOUS times above its noise: the cooling state, before vortices."""
        frames = []
        for m in measures:
            if m["shear"] > HOMOGENEOUS:
                break
            if m["collisions_per_disc"] >= SETTLED:
                frames.append(m)
        return frames

    def shear_growth(self, measures):
        """The longest shear wave's growth per ln(T0 / T), fitted over those of `measures` where it grows
        as linear theory has it: out of its noise (twice it) and short of saturation (GROWING x the
        sqrt(N) of a flow that carries every disc); None where fewer than 3 do."""
        growing = [m for m in measures if 2.0 < m["shear"] < GROWING * math.sqrt(self.n)]
        if len(growing) < 3:
            return None
        return analysis.growth_rate([-math.log(m["kT"]) for m in growing], [m["shear"] for m in growing])

    @staticmethod
    def density_rise(measures):
        """The coarse-grained density's largest variance over `measures` (in order), over its first's."""
        return max(m["density"] for m in measures) / measures[0]["density"]

    def cooling_rate_over_theory(self, calm):
        """The cooling rate of the homogeneous measures `calm` over Enskog's (Haff's law's slope)."""
        return 2.0 * analysis.haff_slope([m["time"] for m in calm], [m["kT"] for m in calm]) / self.zeta0

    def batch_rate_error(self, calm):
        """The standard error of cooling_rate_over_theory over `calm`: the spread of the rates fitted to
        BATCHES stretches of it (3 frames each at least) over sqrt(their number); None where two do not fit."""
        batches = min(BATCHES, len(calm) // 3)
        if batches < 2:
            return None
        rates = [self.cooling_rate_over_theory(list(part)) for part in np.array_split(np.array(calm), batches)]
        return float(np.std(rates, ddof=1) / math.sqrt(batches))

    def summary(self, run):
        """The box against L_c, and what the homogeneous frames measured beside theory: the cooling
        rate over Enskog's, a2, the temperature ratio, each with its standard error where the frames
        allow one (batch means over BATCHES stretches of them); the shear wave's growth, the density's
        variance. Only frames before the first change are measured (theory is the start's gas's)."""
        measures = [run.measures[k] for k in sorted(run.measures)]
        out = {
            "critical_length": self.critical,
            "box_over_critical": self.size,
            "kT": measures[-1]["kT"],
        }
        if self.asked_size is not None and abs(self.size / self.asked_size - 1.0) > 0.01:
            out["asked_size"] = self.asked_size  # the box holds a whole number of discs: its size moved
        if run.changes:  # the gas after a change is not the one theory was worked out for
            first = run.changes[0]
            measures = [m for m in measures if m["time"] <= first["time"]]
            out["measured_before"] = {"time": first["time"], "what": first["what"]}
        calm = self.homogeneous(measures)
        out["homogeneous_frames"] = len(calm)
        if len(calm) >= 3:
            out["cooling_rate_over_theory"] = self.cooling_rate_over_theory(calm)
            out["cooling_rate_error"] = self.batch_rate_error(calm)
            out["a2"] = {name: float(np.mean([m["a2"][name] for m in calm])) for name in self.species.values()}
            out["a2_error"] = {
                name: analysis.batch_error([m["a2"][name] for m in calm], BATCHES) for name in self.species.values()
            }
            if self.fraction > 0:
                out["temperature_ratio"] = {
                    "measured": float(np.mean([m["ratio"] for m in calm])),
                    "error": analysis.batch_error([m["ratio"] for m in calm], BATCHES),
                    "theory": self.temperature_ratio(),
                }
        if self.fraction == 0:
            out["sonine_a2"] = theory.sonine_a2(self.xi)
        out["shear"] = {
            "final": measures[-1]["shear"],
            "largest": max(m["shear"] for m in measures),
            "growth_theory": theory.shear_growth(self.xi, self.side, self.critical),
            "growth": self.shear_growth(measures),
        }
        out["density_variance_rise"] = self.density_rise(measures)
        return {"cooling": out}
