"""Building the engine's state for a set of discs: the cell grid's shape and
the arrays in cell order, every first event predicted."""

import math

import numpy as np

from . import engine, physics
from .cells import cell_labels, grid_shape, sort_by_label
from .observables import kinetic_energies
from .state import allocate

# Discs per cell the default cell size aims at (measured best: benchmarks/engine.py).
CELL_OCCUPANCY = 0.4


def largest_contact(radii):
    """The largest contact distance two of the discs can have."""
    n = len(radii)
    largest = np.sort(radii)[-2:] if n else np.zeros(1)
    return float(largest.sum()) if n > 1 else 2.0 * float(largest.max())


def grid(radii, box, cell_size, periods, floor_amplitude=0.0):
    """Cells along x and y: as grid_shape makes them of the cell size asked for
    (see _cell_size), and on a periodic axis at least 3 (the nearest image of
    a neighbour is then in the 3 x 3 cells around a disc, and only there);
    a periodic side shorter than 3 contact distances is refused. Above a
    vibrating floor of amplitude A the cells are at least A + the largest
    radius tall: only discs of the lowest row then reach the floor. A floor
    that would squeeze the largest disc against the top wall at the top of its
    stroke is refused: the two would meet it again and again at one instant."""
    size = _cell_size(radii, box, cell_size)
    if floor_amplitude > 0:
        largest = float(np.max(radii)) if len(radii) else 0.0
        if floor_amplitude + 2.0 * largest >= box[1]:
            raise ValueError(
                f"floor_vibration's amplitude {floor_amplitude:g} leaves no room under the top wall for the "
                f"largest disc (diameter {2.0 * largest:g}) at the top of the floor's stroke: the box is "
                f"{box[1]:g} tall"
            )
        size = max(size, floor_amplitude + largest)
    ncx, ncy = grid_shape(box, size)
    cells = [ncx, ncy]
    contact = largest_contact(radii)
    for axis, (side, period) in enumerate(zip(box, periods)):
        if period is None or cells[axis] >= 3:
            continue
        if side < 3 * contact:
            raise ValueError(
                f"a periodic side must be at least 3 of the largest contact distance long, here "
                f"{3 * contact:.6g}, so that each disc meets the nearest image of another only: got "
                f"{'xy'[axis]} side {side:g}"
            )
        cells[axis] = 3
    return tuple(cells)


def _cell_size(radii, box, cell_size):
    """The cell size asked for, or the default; never below the largest contact distance."""
    n = len(radii)
    contact = largest_contact(radii)
    if cell_size is None:
        # Cells of about CELL_OCCUPANCY discs each: at low density, larger
        # cells than the contact distance save more crossings than they
        # cost in partners to check.
        return max(contact, math.sqrt(CELL_OCCUPANCY * box[0] * box[1] / n)) if n else max(box)
    cell_size = float(cell_size)
    if not (cell_size >= contact):
        raise ValueError(f"cell_size must be at least the largest contact distance {contact:.6g}, got {cell_size!r}")
    return cell_size


def engine_state(
    positions,
    velocities,
    radii,
    masses,
    box,
    xi,
    xi_wall,
    tc,
    cells,
    sort_interval,
    lookahead,
    periods,
    field,
    carried=None,
):
    """The engine's state for these discs (the caller's order), every first event predicted at engine
    time 0. `field`: the params record's fields of gravity and driven walls (sim.physics.settings).
    `carried`, for a run that goes on: each disc's counter, last collision and image counts
    (caller's order), and the counters and clock records to keep."""
    lx, ly = box
    ncx, ncy = cells
    st = allocate(len(positions), ncx * ncy)
    # The engine keeps its discs in cell order (re-basing renumbers them so): they start in it, else
    # the first predictions and events would read neighbours all over memory (placement is random).
    order, _ = sort_by_label(cell_labels(positions[:, 0], positions[:, 1], lx / ncx, ly / ncy, ncx, ncy), ncx * ncy)
    st.ident[:] = order
    st.disc["x"], st.disc["y"] = positions[order].T
    st.disc["vx"], st.disc["vy"] = velocities[order].T
    st.disc["r"] = radii[order]
    st.event["m"] = masses[order]
    st.last_collision[:] = -np.inf
    for name, value in dict(
        lx=lx,
        ly=ly,
        xi=xi,
        xi_wall=xi_wall,
        tc=tc,
        cell_width=lx / ncx,
        cell_height=ly / ncy,
        ncx=ncx,
        ncy=ncy,
        sort_interval=sort_interval,
        lookahead=lookahead,
        **field,
    ).items():
        st.params[0][name] = value
    if carried is not None:
        st.disc["counter"] = carried["counter"][order]
        st.last_collision[:] = carried["last_collision"][order]
        st.image[:] = carried["image"][order]
        st.counts[0] = carried["counts"]
        st.clock[0] = carried["clock"]
    g, vibrating, _ = physics.kinds(st.params[0])
    # The energy the collisions change and the clock carries: the kinetic, and the potential under gravity.
    st.clock[0]["kinetic_energy"] = kinetic_energies(velocities, masses).sum() + physics.potential_energy(
        positions, masses, g
    )
    engine.initialize(st, *periods, g, vibrating)
    return st
