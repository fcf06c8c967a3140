"""A recording's fixed content, logged once as it opens: its name and
properties (what was run, how it is drawn), and for each simulation the box's
frame, its walls, the discs' radii and species, legends and colour bars, and
how each series and followed disc is drawn."""

import datetime
import sys

import numpy as np
import rerun as rr

import gasviz

from . import picture
from .columns import Images
from .layout import LEGEND_DEPTH
from .part import counted, disc_looks


def describe(rec, scene, drawing, every, about, parts):
    """The recording's name and properties: what was run, and how it is drawn."""
    parameters = scene.parameters()
    rec.send_recording_name(" · ".join([scene.name, scene.started_from(), scene.quality]))
    rec.send_property(
        "scene",
        rr.AnyValues(name=scene.name, **{k: counted(scene.PARAMETERS, k, v) for k, v in parameters.items()}),
    )
    run = {
        "command": " ".join(sys.argv),
        "quality": scene.quality,
        **about,
        "disc_colors": drawing["color"],
        "fields": ", ".join(next(iter(parts.values())).fields) or "none",
        "collision_points": "drawn" if drawing["collisions"] else "not drawn",
        "box_every": every,
        "gasviz": gasviz.__version__,
        "date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
    }
    rec.send_property("run", rr.AnyValues(**run))


def annotate(rec, species):
    """Each species label's name and colour ({label: name}), for the whole recording."""
    rec.log(
        "/",
        rr.AnnotationContext(
            [
                rr.AnnotationInfo(id=label, label=name, color=picture.species_colour(label))
                for label, name in species.items()
            ]
        ),
        static=True,
    )


def draw_part(rec, part, bars, clickable):
    """Per part: the y-up frame, walls, disc radii and species, legends, styles."""
    p = part.prefix
    lx, ly = part.box
    rec.log(f"{p}box", rr.Transform3D(scale=[1.0, -1.0, 1.0]), static=True)
    strips, colours = picture.box_sides(part.box, part.simulation.periodic)
    rec.log(f"{p}box/walls", rr.LineStrips2D(strips, colors=colours), static=True)
    if not part.resizable:
        rec.log(f"{p}box/discs", rr.Points2D.from_fields(**disc_looks(part)), static=True)
    if clickable:  # two pixels a side, under everything drawn in the box
        rec.log(f"{p}box/background", rr.Transform3D(scale=[lx / 2.0, ly / 2.0, 1.0]), static=True)
        rec.log(
            f"{p}box/background",
            rr.Image(np.full((2, 2, 3), picture.BOX_BACKGROUND, np.uint8), draw_order=BACKGROUND_ORDER),
            static=True,
        )
    if part.floor is not None:
        rec.log(
            f"{p}box/floor",
            rr.LineStrips2D.from_fields(colors=[picture.FLOOR_COLOUR], radii=rr.components.Radius.ui_points(2.0)),
            static=True,
        )
    if part.collisions:
        rec.log(
            f"{p}box/collisions",
            rr.Points2D.from_fields(radii=rr.components.Radius.ui_points(0.6), colors=[picture.COLLISION_COLOUR]),
            static=True,
        )
    for name in part.tracked:
        track_style(rec, part, name)
    if part.color == "species":
        names = list(part.species.items())
        xs = [lx * (k + 0.5) / len(names) for k in range(len(names))]
        rec.log(
            f"{p}box/legend/swatches",
            rr.Points2D(
                [[x, -0.25 * LEGEND_DEPTH * ly] for x in xs],
                radii=rr.components.Radius.ui_points(5.0),
                class_ids=[s for s, _ in names],
                show_labels=False,
            ),
            static=True,
        )
        legend_labels(rec, f"{p}box/legend/labels", part, xs, [name for _, (name, _) in names])
    else:  # a colour bar: speed or displacement
        ends = {
            "speed": ("speed / rms now", picture.RANGE_RMS),
            "displacement": ("displacement in radii", picture.DISPLACEMENT_RADII),
        }
        words, top = ends[part.color]
        scale(rec, f"{p}box/legend", part, picture.colormap(picture.DISC_COLORMAP), ["0", words, f"{top:g}"])
    if part.grid is not None:
        part.images = Images(part.grid.shape)
        for name in part.fields:
            rec.log(f"{p}box/fields/{name}", rr.Transform3D(scale=[*part.grid.cell, 1.0]), static=True)
            rec.log(f"{p}box/fields/{name}", part.images.format, static=True)
        scale(
            rec,
            f"{p}box/fields/legend",
            part,
            picture.colormap(picture.FIELD_COLORMAP),
            ["0", "mean", f"{picture.FIELD_TOP:g} x"],
        )
    if part.flow:
        rec.log(
            f"{p}box/flow",
            rr.Arrows2D.from_fields(colors=[picture.FLOW_COLOUR], radii=rr.components.Radius.ui_points(0.8)),
            static=True,
        )
    for s, name, _ in part.histograms:
        rec.log(f"{p}speed/{name}", bars.color(picture.species_colour(s)), static=True)
        if part.scene.maxwell:
            rec.log(f"{p}speed/{name}/maxwell", bars.color(picture.LAW_COLOUR), static=True)


def track_style(rec, part, name):
    """How a tracked disc's path and velocity are drawn."""
    p = part.prefix
    rec.log(
        f"{p}box/{name}/path",
        rr.LineStrips2D.from_fields(colors=[picture.TRACK_COLOUR], radii=rr.components.Radius.ui_points(1.0)),
        static=True,
    )
    rec.log(f"{p}box/{name}/velocity", rr.Arrows2D.from_fields(colors=[picture.ARROW_COLOUR]), static=True)


def scale(rec, entity, part, colormap, labels):
    """A colour bar under the box, labelled at its start, middle and end."""
    lx, ly = part.box
    # Two rows: rerun reads an image of one row as a column.
    strip = colormap.image(np.tile(np.linspace(0.0, 1.0, colormap.levels), (2, 1)), 1.0)
    rec.log(
        f"{entity}/bar",
        rr.Transform3D(
            translation=[0.0, -0.3 * LEGEND_DEPTH * ly, 0.0],
            scale=[lx / colormap.levels, 0.1 * LEGEND_DEPTH * ly, 1.0],
        ),
        static=True,
    )
    rec.log(f"{entity}/bar", rr.Image(strip), static=True)
    # The end labels a little inside: a label is centred on its point, and views sit side by side.
    legend_labels(rec, f"{entity}/labels", part, [0.03 * lx, 0.5 * lx, 0.97 * lx], labels)


def legend_labels(rec, entity, part, xs, texts):
    """Texts under the box's legend, at `xs` (points of no size carry them)."""
    ly = part.box[1]
    rec.log(
        entity,
        rr.Points2D(
            [[x, -0.55 * LEGEND_DEPTH * ly] for x in xs],
            radii=0.0,
            labels=texts,
            show_labels=True,
            colors=[picture.WALL_COLOUR],
        ),
        static=True,
    )


BACKGROUND_ORDER = -100.0  # a clickable box's background: below the fields' images (rerun's default -10)
