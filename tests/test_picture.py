"""What the viewer draws, as numbers: histograms against Maxwell, fields, colours."""

import math

import numpy as np
import pytest

from gasviz.recording import picture


def maxwell_speeds(n, mass, kT, seed=0):
    """Speeds of n discs drawn from the 2D Maxwell-Boltzmann law at kT (Rayleigh)."""
    return np.random.default_rng(seed).rayleigh(math.sqrt(kT / mass), n)


def test_the_histogram_range_is_three_rms_speeds_of_the_species():
    assert picture.speed_top(4.0, 2.0) == pytest.approx(3.0 * math.sqrt(2 * 2.0 / 4.0))
    assert picture.speed_top(1.0, 0.0) == 1.0  # a gas at rest still gets bins


def test_maxwell_counts_are_what_sampling_the_law_gives():
    n, mass, kT = 200_000, 4.0, 2.0
    top = picture.speed_top(mass, kT)
    law = picture.maxwell_counts(n, mass, kT, top)
    counts = picture.speed_histogram(maxwell_speeds(n, mass, kT), top)
    assert law.sum() == pytest.approx(n) and counts.sum() == n  # the last bin holds the tail
    # Each bin within 5 standard deviations of its Poisson noise, and the shape right overall.
    assert np.all(np.abs(counts - law) < 5 * np.sqrt(law) + 5)
    chi2 = ((counts - law) ** 2 / np.maximum(law, 1)).sum()
    assert chi2 < 2 * picture.BINS
    # Three rms speeds hold all but exp(-9) of the law: the open last bin is nearly empty.
    assert law[-1] / n < 1e-3


def test_histograms_leave_out_discs_at_rest_and_keep_the_fast_ones_in_the_last_bin():
    speeds = np.r_[np.zeros(90), [0.5] * 7, [50.0] * 3]
    counts = picture.speed_histogram(speeds, 1.0)
    assert counts.sum() == 10 and counts[-1] == 3 and counts[20] == 7


@pytest.mark.parametrize("n, box", [(50_000, (1.0, 1.0)), (4000, (1.0, 1.0)), (2000, (2.0, 1.0)), (100, (1.0, 1.0))])
def test_field_cells_are_square_and_hold_about_forty_discs(n, box):
    grid = picture.FieldGrid(box, n)
    rows, cols = grid.shape
    assert grid.cell[0] == pytest.approx(grid.cell[1], rel=0.25)
    assert picture.FIELD_CELLS[0] <= max(rows, cols) <= picture.FIELD_CELLS[1]
    if max(rows, cols) not in picture.FIELD_CELLS:  # not held at a bound
        assert n / (rows * cols) == pytest.approx(picture.FIELD_DISCS, rel=0.3)


def test_fields_are_cell_values_over_the_box_mean_with_row_zero_at_the_bottom():
    grid = picture.FieldGrid((1.0, 1.0), 64 * 40)
    rows, cols = grid.shape
    # One disc at the centre of every cell, and four more in the bottom-left cell, all fast.
    centres = np.array([((j + 0.5) * grid.cell[0], (i + 0.5) * grid.cell[1]) for i in range(rows) for j in range(cols)])
    positions = np.vstack([centres, np.tile(centres[0], (4, 1))])
    energies = np.r_[np.ones(len(centres)), np.full(4, 6.0)]
    fields = grid.fields(positions, energies, collision_points=centres[-1:])
    density = fields["density"]
    assert density.mean() == pytest.approx(1.0)
    assert density[0, 0] == pytest.approx(5 * density[1, 1])  # the crowded cell is row 0: y = 0
    mean_energy = energies.mean()
    assert fields["energy"][0, 0] == pytest.approx(25.0 / 5 / mean_energy)
    assert fields["energy"][rows - 1, cols - 1] == pytest.approx(1.0 / mean_energy)
    hits = fields["collisions"]
    assert hits[rows - 1, cols - 1] == pytest.approx(rows * cols) and hits.sum() == pytest.approx(rows * cols)


def test_fields_of_empty_cells_and_of_frames_without_collisions_are_no_data():
    grid = picture.FieldGrid((1.0, 1.0), 400)
    fields = grid.fields(np.array([[0.01, 0.01]]), np.array([1.0]), collision_points=np.empty((0, 2)))
    assert np.isnan(fields["energy"]).sum() == fields["energy"].size - 1
    assert np.isnan(fields["collisions"]).all()
    image = picture.colormap(picture.FIELD_COLORMAP).image(fields["energy"], picture.FIELD_TOP)
    assert (image[..., 3] == 0).sum() == fields["energy"].size - 1  # no data is transparent


def test_colours_follow_the_colormap_and_saturate_at_the_range():
    cmap = picture.colormap(picture.VIRIDIS)
    colours = cmap(np.array([-1.0, 0.0, 0.5, 1.0, 7.0]), 1.0)
    assert colours[0] == colours[1] == cmap.table[0] and colours[3] == colours[4] == cmap.table[-1]
    assert colours[2] == cmap.table[cmap.levels // 2]
    assert picture.packed((1, 2, 3)) == 0x010203FF
    assert tuple(cmap.rgb[0]) == picture.VIRIDIS[0] and tuple(cmap.rgb[-1]) == picture.VIRIDIS[-1]


def test_displacement_is_in_radii():
    start = np.zeros((2, 2))
    assert np.allclose(picture.displacement(np.array([[0.3, 0.4], [0.0, 0.0]]), start, 0.1), [5.0, 0.0])
