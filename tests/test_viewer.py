"""The recordings as a user sees them: each scene opened in rerun's own web
viewer in headless Chromium (software WebGL), and the picture checked."""

import importlib.util
import os

import numpy as np
import pytest

from gasviz.recording import picture, webview

from .test_recording import record

if importlib.util.find_spec("playwright") is None or not os.path.exists(webview.BROWSER):
    pytest.skip(
        f"needs the playwright package and Chromium at {webview.BROWSER} (.ci/run installs both)",
        allow_module_level=True,
    )

pytestmark = pytest.mark.slow  # a software-rendered browser: 25-50 s a screenshot

SETTLE = 20.0  # seconds for the software-rendered viewer to load and draw every view


def screenshot(path, tmp_path):
    from PIL import Image  # matplotlib's dependency

    png = tmp_path / f"{path.stem}.png"
    webview.screenshot(path, png, settle=SETTLE)
    return np.asarray(Image.open(png).convert("RGB")).astype(float)


def inside_walls(image):
    """The screen region inside the walls of the leftmost box (light grey lines
    in a view with the box views' dark background), and the strip under it
    where the legend is."""
    background = np.all(image == picture.BOX_BACKGROUND, axis=-1)
    columns = np.nonzero(background.any(axis=0))[0]
    x0 = columns[0]
    x1 = x0 + np.argmax(np.diff(columns) > 1) if (np.diff(columns) > 1).any() else columns[-1]  # first view only
    rows = np.nonzero(background[:, x0 : x1 + 1].any(axis=1))[0]
    view = np.zeros_like(background)
    view[rows[0] : rows[-1] + 1, x0 : x1 + 1] = True
    walls = np.all(np.abs(image - picture.WALL_COLOUR) < 16, axis=-1) & view
    rows = np.nonzero(walls.sum(axis=1) > 0.4 * (x1 - x0))[0]
    top, bottom = rows[0], rows[-1]
    sides = np.nonzero(walls[top : bottom + 1].sum(axis=0) > 0.4 * (bottom - top))[0]
    left, right = sides[0], sides[-1]
    assert right - left > 100 and bottom - top > 100, (left, right, top, bottom)
    box = (slice(top + 4, bottom - 3), slice(left + 4, right - 3))
    legend = (slice(bottom + 4, bottom + 4 + int(0.15 * (bottom - top))), slice(left, right + 1))
    return box, legend


def coloured(image, rgb):
    """Pixels of the hue of `rgb` (discs are shaded: brightness varies, direction does not)."""
    colour = np.asarray(rgb, float) / np.linalg.norm(rgb)
    norm = np.linalg.norm(image, axis=-1)
    return ((image @ colour) > 0.995 * norm) & (norm > 80)


@pytest.mark.parametrize(
    "scene, options",
    [
        ("crater", ["--until-time", "0.02"]),  # before the impact: every frame shows the projectile in flight
        # The mixture at three restitutions: its two species as the mixture draws them (and the equilibrium's
        # one as they are), in three boxes side by side.
        ("dissipation", []),
    ],
)
def test_the_box_shows_the_species_in_the_legends_colours(tmp_path, scene, options):
    path, summary = record(tmp_path, scene, "--color", "species", *options)
    image = screenshot(path, tmp_path)
    box, legend = inside_walls(image)
    species = summary["runs"][0]["species"]
    for label, name in enumerate(species):
        colour = picture.species_colour(label)
        in_box, in_legend = coloured(image[box], colour), coloured(image[legend], colour)
        assert in_box.sum() > 50, f"{name}: no disc of its colour {colour} in the box"
        assert in_legend.sum() > 5, f"{name}: its colour {colour} is not in the legend under the box"
    if scene == "crater":
        rows = np.arange(image[box].shape[0])[:, None]
        bed, projectile = (coloured(image[box], picture.species_colour(s)) for s in (0, 1))
        height = image[box].shape[0]
        # Screen rows grow downwards: the projectile is drawn above the bed, the bed in the lower half.
        assert (rows * projectile).sum() / projectile.sum() < (rows * bed).sum() / bed.sum()
        assert (rows * bed).sum() / bed.sum() > 0.5 * height > (rows * projectile).sum() / projectile.sum()
