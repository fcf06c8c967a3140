"""The layout a recording opens on: for each part (one simulation) the box
large, its fields beside it, then the energies, the speed histograms and the
scene's own plots. Every view is titled in words."""

import rerun.blueprint as rrb

from ..scenes.changes import SETTINGS
from .picture import BOX_BACKGROUND, FIELDS, FLOW_CELLS

LEGEND_DEPTH = 0.18  # room under the box, as a fraction of its height, for the colour legend


def box_bounds(box):
    """The box and its legend, in the view's coordinates: the box's frame flips
    y (rerun's 2D views put y down), so the box spans y from -Ly to 0."""
    lx, ly = box
    margin = 0.02 * max(lx, ly)
    return rrb.VisualBounds2D(x_range=[-margin, lx + margin], y_range=[-ly - margin, LEGEND_DEPTH * ly])


def box_views(part):
    """The box, and a view per field (walls and legend included)."""
    p, title = part.prefix, part.title
    origin = f"/{p}" if p else "/"
    bounds = box_bounds(part.box)
    scale = "" if part.to_scale else " (drawn larger than to scale)"
    views = [
        rrb.Spatial2DView(
            origin=origin,
            contents=[f"+ /{p}box/**", f"- /{p}box/fields/**", f"- /{p}box/flow"],
            name=f"{title}discs, coloured by {part.color}{scale}",
            visual_bounds=bounds,
            background=BOX_BACKGROUND,
        )
    ]
    for name in part.fields:
        views.append(
            rrb.Spatial2DView(
                origin=origin,
                contents=[f"+ /{p}box/walls", f"+ /{p}box/fields/{name}", f"+ /{p}box/fields/legend/**"],
                name=f"{title}{FIELDS[name]} / box mean",
                visual_bounds=bounds,
                background=BOX_BACKGROUND,
            )
        )
    if part.flow:
        views.append(
            rrb.Spatial2DView(
                origin=origin,
                contents=[
                    f"+ /{p}box/walls",
                    f"+ /{p}box/fields/density",
                    f"+ /{p}box/flow",
                    f"+ /{p}box/fields/legend/**",
                ],
                name=f"{title}flow (arrows: {FLOW_CELLS:g} cell at the thermal speed) over the density",
                visual_bounds=bounds,
                background=BOX_BACKGROUND,
            )
        )
    return views


# The plots span the whole run so far, from its start to its last frame (rerun's own default follows the
# time cursor with a window of its own width: a live run's start scrolls out of view).
WHOLE_RUN = rrb.TimeAxis(
    view_range=rrb.TimeRange(start=rrb.TimeRangeBoundary.infinite(), end=rrb.TimeRangeBoundary.infinite())
)


def plot_views(part, scene):
    """The energies (from 0 to just above the start's, unless something may take the gas above it: a
    change that heats it or adds discs, a notebook's run, walls that put energy in, or gravity, under
    which discs gain kinetic energy as they fall), the speed histograms, the scene's plots; with changes,
    their log and the settings they change."""
    p, title = part.prefix, part.title
    kinds = {change["what"] for change in scene.changes}
    physics = scene.kernels()
    falling_or_driven = any(physics[kind] for kind in ("gravity", "thermal", "vibrating"))
    rising = kinds & {"heat", "kick", "add"} or part.resizable or falling_or_driven
    top = None if rising else 1.05 * part.initial_energy
    views = [
        rrb.TimeSeriesView(
            origin=f"/{p}energy",
            name=f"{title}kinetic energy" + (" (markers: changes)" if kinds or part.live else ""),
            axis_y=None if top is None else rrb.ScalarAxis(range=[0.0, top]),
            axis_x=WHOLE_RUN,
        )
    ]
    # No legend (it hides the peak in a narrow view): the title says which bars are which.
    speeds = [
        rrb.BarChartView(
            origin=f"/{p}speed/{name}",
            plot_legend=rrb.PlotLegend(visible=False),
            name=f"{title}{name}: speeds"
            + (" (bars), Maxwell-Boltzmann (dark)" if scene.maxwell else " of the moving discs"),
        )
        for _, name, _ in part.histograms
    ]
    if speeds:
        views.append(rrb.Horizontal(*speeds))
    views += [
        rrb.TimeSeriesView(origin=f"/{p}{root}", name=f"{title}{name}", axis_x=WHOLE_RUN)
        for root, name in scene.plots.items()
    ]
    views += [
        rrb.BarChartView(
            origin=f"/{p}profiles/{profile}", name=f"{title}{name}", plot_legend=rrb.PlotLegend(visible=False)
        )
        for profile, name in scene.profiles.items()
    ]
    if kinds & set(SETTINGS) or part.settings:  # (a live run's: once one is changed, see Recorder.log_change)
        views.append(
            rrb.TimeSeriesView(origin=f"/{p}parameters", name=f"{title}settings the changes set", axis_x=WHOLE_RUN)
        )
    if kinds or part.live:
        views.append(rrb.TextLogView(origin=f"/{p}changes", name=f"{title}changes"))
    return views


def blueprint(scene, parts):
    """One part: the box, its fields in a column, the plots. Several: a column each."""
    if len(parts) == 1:
        part = parts[0]
        box, *fields = box_views(part)
        plots = rrb.Vertical(*plot_views(part, scene))
        layout = (
            rrb.Horizontal(box, rrb.Vertical(*fields), plots, column_shares=[3, 1.3, 2])
            if fields
            else rrb.Horizontal(box, plots, column_shares=[3, 2])
        )
    else:  # parts side by side, each a column
        columns = []
        for part in parts:
            box, *fields = box_views(part)
            top = rrb.Horizontal(box, rrb.Tabs(*fields)) if fields else box
            plots = plot_views(part, scene)
            columns.append(rrb.Vertical(top, *plots, row_shares=[3] + [2] * len(plots)))
        layout = rrb.Horizontal(*columns)
    # The selection panel stays open: with nothing selected it shows the recording's properties.
    return rrb.Blueprint(
        layout, rrb.TimePanel(state="collapsed", timeline=scene.timeline), rrb.BlueprintPanel(state="collapsed")
    )
