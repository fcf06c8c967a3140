"""Cell grid over the box: each disc is listed in the cell holding its centre.

Cells are at least as wide as the largest contact distance, so a disc can only
touch discs in its own and the 8 surrounding cells. A disc's cell is a logical
label changed only by cell-crossing events, never recomputed from a position
that round-off may have put a hair across a boundary.
"""

import numpy as np

from .jit import inline_kernel, kernel
from .state import L_CELL, L_NEXT, L_PREV, P_CELL_H, P_CELL_W, Q_NCX, Q_NCY, VX, VY, T, X, Y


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


@inline_kernel
def cell_insert(head, links, i, c):
    links[i, L_CELL] = c
    links[i, L_PREV] = -1
    first = head[c]
    links[i, L_NEXT] = first
    if first >= 0:
        links[first, L_PREV] = i
    head[c] = i


@inline_kernel
def cell_remove(head, links, i):
    prev = links[i, L_PREV]
    nxt = links[i, L_NEXT]
    if prev >= 0:
        links[prev, L_NEXT] = nxt
    else:
        head[links[i, L_CELL]] = nxt
    if nxt >= 0:
        links[nxt, L_PREV] = prev


@kernel
def cells_link(head, links):
    """Link every disc into the list of the cell it is labelled with."""
    head[:] = -1
    # Insert in reverse so each cell lists its discs in increasing index order.
    for i in range(links.shape[0] - 1, -1, -1):
        cell_insert(head, links, i, links[i, L_CELL])


@kernel
def cells_build(disc, head, links, fpar, ipar):
    """Label every disc with the cell of its current position and link the lists."""
    ncx = ipar[Q_NCX]
    ncy = ipar[Q_NCY]
    for i in range(disc.shape[0]):
        cx = min(max(int(disc[i, X] / fpar[P_CELL_W]), 0), ncx - 1)
        cy = min(max(int(disc[i, Y] / fpar[P_CELL_H]), 0), ncy - 1)
        links[i, L_CELL] = cy * ncx + cx
    cells_link(head, links)


@inline_kernel
def cross_time(disc, links, fpar, ipar, i):
    """Time at which disc i's centre leaves its cell, and through which side.

    Sides: 0 towards -x, 1 towards +x, 2 towards -y, 3 towards +y. Cells on the
    box boundary have no outer side (the wall turns the disc first).
    """
    ncx = ipar[Q_NCX]
    c = links[i, L_CELL]
    cx = c % ncx
    cy = c // ncx
    best = np.inf
    side = 0
    vx = disc[i, VX]
    vy = disc[i, VY]
    if vx > 0.0 and cx < ncx - 1:
        best = ((cx + 1) * fpar[P_CELL_W] - disc[i, X]) / vx
        side = 1
    elif vx < 0.0 and cx > 0:
        best = (cx * fpar[P_CELL_W] - disc[i, X]) / vx
    if vy > 0.0 and cy < ipar[Q_NCY] - 1:
        t = ((cy + 1) * fpar[P_CELL_H] - disc[i, Y]) / vy
        if t < best:
            best = t
            side = 3
    elif vy < 0.0 and cy > 0:
        t = (cy * fpar[P_CELL_H] - disc[i, Y]) / vy
        if t < best:
            best = t
            side = 2
    # Round-off can leave the centre a hair past the side it is heading for.
    return disc[i, T] + max(best, 0.0), side


@kernel
def cell_order(head, links):
    """Disc indices listed cell by cell: a permutation that puts neighbours near in memory."""
    order = np.empty(links.shape[0], np.int64)
    k = 0
    for c in range(head.shape[0]):
        i = head[c]
        while i >= 0:
            order[k] = i
            k += 1
            i = links[i, L_NEXT]
    return order
