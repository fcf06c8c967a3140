"""Cell grid over the box: each disc is listed in the cell holding its centre.

Cells are at least as wide as the largest contact distance, so a disc can only
touch discs in its own and the 8 surrounding cells. A disc's cell is a logical
label changed only by cell-crossing events, never recomputed from a position
that round-off may have put a hair across a boundary. Each cell's list is
linked through disc["next"]; a disc's label is event["cell"] = cy * ncx + cx,
with its column and row beside it in event["cx"] and event["cy"].
"""

import numpy as np

from .field import field_cross_time
from .jit import inline_kernel, kernel, prefetch


def grid_shape(box, cell_size):
    """Number of cells along x and y for cells no narrower than `cell_size`."""
    ncx = max(1, int(box[0] // cell_size))
    ncy = max(1, int(box[1] // cell_size))
    # A quotient that rounds up could leave cells a hair too narrow.
    while ncx > 1 and box[0] / ncx < cell_size:
        ncx -= 1
    while ncy > 1 and box[1] / ncy < cell_size:
        ncy -= 1
    return ncx, ncy


@kernel
def sort_by_label(labels, count):
    """Indices 0..n-1 ordered by their label (0..count-1), stably: a counting
    sort. Returns the order and where each label's run starts in it (count + 1
    entries, the last n)."""
    start = np.zeros(count + 1, np.int64)
    for i in range(labels.shape[0]):
        start[labels[i] + 1] += 1
    for c in range(count):
        start[c + 1] += start[c]
    fill = start[:-1].copy()
    order = np.empty(labels.shape[0], np.int64)
    for i in range(labels.shape[0]):
        order[fill[labels[i]]] = i
        fill[labels[i]] += 1
    return order, start


def cell_labels(x, y, cell_width, cell_height, ncx, ncy):
    """Each centre's cell, cy * ncx + cx, as cells_build computes it."""
    cx = np.minimum((x / cell_width).astype(np.int64), ncx - 1)
    cy = np.minimum((y / cell_height).astype(np.int64), ncy - 1)
    return np.maximum(cy, 0) * ncx + np.maximum(cx, 0)


@inline_kernel
def cell_insert(disc, event, head, params, i, cx, cy):
    """List disc i in cell (cx, cy)."""
    c = cy * params[0].ncx + cx
    e = event[i]
    e.cell = c
    e.cx = cx
    e.cy = cy
    disc[i].next = head[c]
    head[c] = i


@inline_kernel
def cell_remove(disc, event, head, i):
    # Singly linked: walk the (short) list rather than keep back links, whose
    # upkeep would touch a neighbour's record at every insertion.
    c = event[i].cell
    k = head[c]
    if k == i:
        head[c] = disc[i].next
        return
    while disc[k].next != i:
        k = disc[k].next
    disc[k].next = disc[i].next


@kernel
def cells_build(disc, event, head, params):
    """List every disc in the cell of its current position."""
    ncx = params[0].ncx
    ncy = params[0].ncy
    head[:] = -1
    # Insert in reverse so each cell lists its discs in increasing index order.
    for i in range(disc.shape[0] - 1, -1, -1):
        cx = min(max(int(disc[i].x / params[0].cell_width), 0), ncx - 1)
        cy = min(max(int(disc[i].y / params[0].cell_height), 0), ncy - 1)
        cell_insert(disc, event, head, params, i, cx, cy)


@inline_kernel
def cross_time(disc, event, params, i, px, py, g):
    """Time at which disc i's centre leaves its cell, and through which side.

    Sides: 0 towards -x, 1 towards +x, 2 towards -y, 3 towards +y. Cells on a
    wall have no outer side (the wall turns the disc first); on a periodic
    axis (px, py: sim.boundary) the outer side leads across the seam. Under
    gravity (g: sim.field) a disc may turn back to the side it came in by.
    """
    ncx = params[0].ncx
    d = disc[i]
    cx = event[i].cx
    cy = event[i].cy
    if g is not None:
        return field_cross_time(d, params, cx, cy, px, py)
    vx = d.vx
    vy = d.vy
    # Selects, not branches: the signs of a disc's velocity are unpredictable.
    right = vx > 0.0
    up = vy > 0.0
    tx = ((cx + right) * params[0].cell_width - d.x) / vx
    ty = ((cy + up) * params[0].cell_height - d.y) / vy
    seam_x, seam_y = px is not None, py is not None
    tx = tx if (right & ((cx < ncx - 1) | seam_x)) | ((vx < 0.0) & ((cx > 0) | seam_x)) else np.inf
    ty = ty if (up & ((cy < params[0].ncy - 1) | seam_y)) | ((vy < 0.0) & ((cy > 0) | seam_y)) else np.inf
    side_x = 1 if right else 0
    side_y = 3 if up else 2
    side = side_y if ty < tx else side_x
    best = min(tx, ty)
    # Round-off can leave the centre a hair past the side it is heading for.
    return d.t + max(best, 0.0), side


@inline_kernel
def prefetch_cells(head, params, c):
    """Prefetch the list heads of the 3 x 3 cells around cell c (three rows;
    a prefetch past either end of the table has no effect)."""
    ncx = params[0].ncx
    for row in (c - ncx, c, c + ncx):
        prefetch(head, row - 1)
        prefetch(head, row + 1)
