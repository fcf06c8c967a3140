"""What the viewer draws, computed from the frames: disc colours, speed
histograms beside the Maxwell-Boltzmann law, and coarse-grained fields.
Numbers only; `gasviz.recording.record` logs them.

The rules, as the docs state them:
- Speed histograms: BINS equal bins from 0 to 3 rms speeds of the species,
  sqrt(2 kT / m), at the temperature its Maxwell law is drawn at (the run's
  kT = E / N, or in a cooling gas the species' own mean kinetic energy).
  Maxwell puts exp(-9) = 1e-4 of the discs beyond; the last bin holds them.
  Where the temperature changes (a cooling gas, a crater), the bins follow
  it in steps: they move when that range has changed by more than BIN_STEP
  since they last moved. Discs at rest (speed exactly 0: a crater's bed
  before the impact reaches it) are left out.
- Colour by speed: viridis from 0 to 3 rms speeds of the disc's species at
  that frame, the top of its histogram (its steps included), so that a gas
  that cools or heats stays spread over the colours, each species on its own
  scale; a species too small for a histogram is scaled by the whole gas's
  temperature. By displacement: viridis from 0 to 10 radii of the smallest
  disc (as in the crater figure), saturating.
- Fields: the box cut into square cells holding about FIELD_DISCS discs each
  (8 to 64 along the longer side); each cell's number of discs, kinetic
  energy per disc and pair collisions since the last frame, over the box's
  mean, drawn from 0 to 2 (blue below the mean, white at it, red above).
  A cooling gas shows its temperature in place of the kinetic energy: each
  cell's energy in the frame of its own flow, so that a vortex is not read
  as heat; and its flow as arrows, each cell's mean velocity at its centre,
  FLOW_CELLS cells long at the gas's thermal speed sqrt(2 kT / m).
"""

import functools
import math

import numpy as np

SPECIES_COLOURS = ((80, 150, 230), (240, 140, 40), (90, 200, 120), (200, 80, 160))
TOTAL_COLOUR = (170, 170, 170)  # the sum over species: a neutral grey
BOX_BACKGROUND = (24, 24, 32)  # dark: viridis and the species' colours stand out on it
WALL_COLOUR = (200, 200, 200)
SEAM_COLOUR = (80, 80, 100)  # a periodic side: the box goes on across it
FLOOR_COLOUR = (240, 190, 60)  # a vibrating floor: warm, apart from the still walls
COLLISION_COLOUR = (255, 255, 255, 200)
TRACK_COLOUR = (255, 255, 255)
LAW_COLOUR = (50, 50, 50)
LAW_COLOURS = (LAW_COLOUR, (230, 140, 30))  # a profile's laws, in turn (Recorder.profiles)
ARROW_COLOUR = (255, 70, 70)

BINS = 40
RANGE_RMS = 3.0
BIN_STEP = 0.05
DISPLACEMENT_RADII = 10.0
# Discs under 1/500 of the box across are under a pixel or two in any view:
# they are drawn SMALL_DISC_POINTS wide in screen points, larger than to scale.
SMALLEST_TO_SCALE = 1 / 500
SMALL_DISC_POINTS = 1.0
FIELD_DISCS = 40
FIELD_CELLS = (8, 64)
FIELD_TOP = 2.0  # fields are drawn from 0 to twice the box's mean

COLORINGS = ("species", "speed", "displacement")
FIELDS = {
    "density": "density",
    "energy": "kinetic energy per disc",
    "temperature": "temperature (kinetic energy per disc, the cell's flow taken out)",
    "collisions": "collisions",
}
FLOW_COLOUR = (255, 255, 255, 230)
CHANGE_COLOUR = (255, 80, 80, 255)  # a change's marker on the energy plot
FLOW_CELLS = 1.0  # a cell's flow arrow at the thermal speed, in cells: thermal noise shows short, vortices long


def box_sides(box, periodic):
    """The box's outline as line strips and their colours: one strip of four
    sides where every side is a wall, else each side apart, a periodic one in
    SEAM_COLOUR."""
    lx, ly = box
    if not any(periodic):
        return [[[0, 0], [lx, 0], [lx, ly], [0, ly], [0, 0]]], [WALL_COLOUR]
    sides = [
        ([[0, 0], [lx, 0]], periodic[1]),
        ([[0, ly], [lx, ly]], periodic[1]),
        ([[0, 0], [0, ly]], periodic[0]),
        ([[lx, 0], [lx, ly]], periodic[0]),
    ]
    return [strip for strip, _ in sides], [SEAM_COLOUR if seam else WALL_COLOUR for _, seam in sides]


def species_colour(label):
    return SPECIES_COLOURS[label % len(SPECIES_COLOURS)]


def packed(rgba):
    """An (r, g, b[, a]) colour as rerun's 0xRRGGBBAA."""
    r, g, b, a = (*rgba, 255) if len(rgba) == 3 else rgba
    return np.uint32((r << 24) | (g << 16) | (b << 8) | a)


# Colormaps as anchor colours, evenly spaced, interpolated linearly (matplotlib
# would cost each recording 0.17 s to import): viridis sampled at 17 points
# (within 6 of 255 of the full table anywhere), for speeds and displacements;
# ColorBrewer's RdBu, reversed, for fields: blue below the box's mean, white
# at it, red above.
VIRIDIS = (
    (68, 1, 84),
    (72, 24, 106),
    (71, 45, 123),
    (66, 64, 134),
    (59, 82, 139),
    (51, 99, 141),
    (44, 114, 142),
    (38, 130, 142),
    (33, 145, 140),
    (31, 160, 136),
    (40, 174, 128),
    (63, 188, 115),
    (94, 201, 98),
    (132, 212, 75),
    (173, 220, 48),
    (216, 226, 25),
    (253, 231, 37),
)
RED_BLUE = (
    (5, 48, 97),
    (32, 101, 171),
    (67, 147, 195),
    (144, 196, 221),
    (209, 229, 240),
    (247, 246, 246),
    (253, 219, 199),
    (243, 164, 129),
    (214, 96, 77),
    (177, 24, 43),
    (103, 0, 31),
)
DISC_COLORMAP, FIELD_COLORMAP = VIRIDIS, RED_BLUE


class Colormap:
    """A table of `levels` colours interpolated between `anchors`: the colour
    of each of N values is a multiply and a lookup (0.2 ms for 50 000 discs)."""

    def __init__(self, anchors, levels=256):
        anchors = np.asarray(anchors, float)
        where = np.linspace(0.0, 1.0, len(anchors))
        x = np.linspace(0.0, 1.0, levels)
        self.levels = levels
        self.rgb = np.column_stack([np.interp(x, where, anchors[:, k]) for k in range(3)]).round().astype(np.uint8)
        r, g, b = (self.rgb[:, k].astype(np.uint32) for k in range(3))
        self.table = (r << 24) | (g << 16) | (b << 8) | np.uint32(255)

    def index(self, values, top):
        scaled = np.nan_to_num(np.asarray(values, float) * (self.levels / top), nan=0.0)
        return np.clip(scaled, 0, self.levels - 1).astype(np.intp)

    def __call__(self, values, top):
        """Packed RGBA colours of `values` on [0, top], saturating at both ends."""
        return self.table[self.index(values, top)]

    def image(self, values, top):
        """An RGBA image of a 2D array of `values`; NaN (no data) transparent."""
        out = np.empty((*np.shape(values), 4), np.uint8)
        out[..., :3] = self.rgb[self.index(values, top)]
        out[..., 3] = np.where(np.isnan(values), 0, 255)
        return out


@functools.cache
def colormap(anchors):
    """The Colormap of `anchors`, made once."""
    return Colormap(anchors)


def rms_speed(mass, kT):
    return math.sqrt(2.0 * kT / mass) if kT > 0 else 0.0


def speed_top(mass, kT):
    """Upper end of a species' speed histogram (1 if the gas is at rest)."""
    return RANGE_RMS * rms_speed(mass, kT) or 1.0


def colour_tops(tops, species, kT):
    """The top of each species label's speed colours, as an array to index by
    label: its histogram's range in `tops` (label -> speed), else, for a
    species with no histogram ((name, mass) in `species`), 3 rms speeds at the
    whole gas's `kT`."""
    out = np.ones(max(species) + 1)
    for label, (_, mass) in species.items():
        out[label] = tops[label] if label in tops else speed_top(mass, kT)
    return out


def speed_histogram(speeds, top):
    """Counts in BINS equal bins on [0, top], the last one open-ended; discs at
    rest left out. Equal bins from 0 make the bin a division (np.histogram's
    search costs 5x more)."""
    moving = speeds[speeds > 0]
    index = (moving * (BINS / top)).astype(np.int64)
    return np.bincount(np.minimum(index, BINS - 1), minlength=BINS)


def maxwell_counts(n, mass, kT, top):
    """Expected counts of n discs in the bins of `speed_histogram` under the 2D
    Maxwell-Boltzmann law at kT (whose CDF is 1 - exp(-m v^2 / 2kT)); the last
    bin holds the tail."""
    edges = np.linspace(0.0, top, BINS + 1)
    survival = np.exp(-mass * edges**2 / (2.0 * kT)) if kT > 0 else (edges == 0).astype(float)
    survival[-1] = 0.0
    return n * (survival[:-1] - survival[1:])


def temperatures(rule, energies, species, labels):
    """kT of each species label from the discs' kinetic energies, by `rule`:
    "run", the run's (energy per disc), or "species", each species' own."""
    if rule == "species" and labels:
        sums = np.bincount(species, weights=energies, minlength=max(labels) + 1)
        counts = np.bincount(species, minlength=max(labels) + 1)
        return {s: sums[s] / counts[s] if counts[s] else 0.0 for s in labels}
    return dict.fromkeys(labels, energies.mean() if len(energies) else 0.0)


def displacement(positions, start, radius):
    """Distance of each disc from where it started, in radii."""
    return np.hypot(*(positions - start).T) / radius


class FieldGrid:
    """The box cut into square-ish cells holding about FIELD_DISCS discs each.
    Row 0 is at y = 0: an image of a field is drawn with the box's own y axis."""

    def __init__(self, box, n):
        lx, ly = box
        lo, hi = FIELD_CELLS
        along = min(max(round(math.sqrt(n / FIELD_DISCS) * max(lx, ly) / math.sqrt(lx * ly)), lo), hi)
        self.shape = (max(1, round(along * ly / max(lx, ly))), max(1, round(along * lx / max(lx, ly))))
        self.cell = (lx / self.shape[1], ly / self.shape[0])

    def counts(self, points, weights=None):
        rows, cols = self.shape
        i = np.minimum((points[:, 1] * (1.0 / self.cell[1])).astype(np.intp), rows - 1)
        j = np.minimum((points[:, 0] * (1.0 / self.cell[0])).astype(np.intp), cols - 1)
        return np.bincount(i * cols + j, weights, minlength=rows * cols).reshape(rows, cols)

    def fields(self, positions, kinetic_energies, collision_points=None):
        """{name: cell values over the box's mean} (NaN where there is nothing to
        average: the energy of an empty cell; collisions in a frame with none)."""
        discs = self.counts(positions)
        with np.errstate(invalid="ignore", divide="ignore"):
            out = {
                "density": discs / discs.mean(),
                "energy": self.counts(positions, kinetic_energies) / discs / kinetic_energies.mean(),
            }
            if collision_points is not None:
                hits = self.counts(collision_points)
                out["collisions"] = hits / hits.mean() if len(collision_points) else np.full(self.shape, np.nan)
        return out

    def flow(self, positions, velocities, masses):
        """Each cell's mean velocity (its momentum over its mass; 0 where empty), (rows, cols, 2),
        and the cells' masses."""
        mass = self.counts(positions, masses)
        momentum = np.stack([self.counts(positions, masses * velocities[:, k]) for k in (0, 1)], axis=-1)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.nan_to_num(momentum / mass[..., None]), mass

    def temperature(self, positions, kinetic_energies, flow):
        """Each cell's kinetic energy per disc in the frame of its own `flow` (what `flow` returns), over
        the box's mean (NaN where empty): the energy less the flow's, M u^2 / 2."""
        u, mass = flow
        discs = self.counts(positions)
        thermal = self.counts(positions, kinetic_energies) - 0.5 * mass * (u**2).sum(axis=-1)
        with np.errstate(invalid="ignore", divide="ignore"):
            per_disc = thermal / discs
            return per_disc / (thermal.sum() / discs.sum())

    def arrows(self, flow, thermal_speed):
        """The `flow` (what `flow` returns) as arrows: (origins at the cells' centres, vectors FLOW_CELLS
        cells long at `thermal_speed`)."""
        u, _ = flow
        rows, cols = self.shape
        x, y = np.meshgrid((np.arange(cols) + 0.5) * self.cell[0], (np.arange(rows) + 0.5) * self.cell[1])
        scale = FLOW_CELLS * min(self.cell) / thermal_speed if thermal_speed > 0 else 0.0
        return np.column_stack([x.ravel(), y.ravel()]), u.reshape(-1, 2) * scale
