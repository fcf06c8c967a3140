"""Cell grid over the box: each disc is listed in the cell holding its centre.

Cells are at least as wide as the largest contact distance, so a disc can only
touch discs in its own and the 8 surrounding cells. A disc's cell is a logical
label changed only by cell-crossing events, never recomputed from a position
that round-off may have put a hair across a boundary.
"""

import numpy as np

from .jit import inline_kernel, kernel
from .state import P_CELL_H, P_CELL_W, Q_NCX, Q_NCY, VX, VY, T, X, Y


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
def cell_of(x, y, fpar, ipar):
    """Cell index of a point inside the box."""
    ncx = ipar[Q_NCX]
    ncy = ipar[Q_NCY]
    cx = min(max(int(x / fpar[P_CELL_W]), 0), ncx - 1)
    cy = min(max(int(y / fpar[P_CELL_H]), 0), ncy - 1)
    return cy * ncx + cx


@inline_kernel
def cell_insert(head, nxt, prv, cell, i, c):
    cell[i] = c
    prv[i] = -1
    nxt[i] = head[c]
    if head[c] >= 0:
        prv[head[c]] = i
    head[c] = i


@inline_kernel
def cell_remove(head, nxt, prv, cell, i):
    if prv[i] >= 0:
        nxt[prv[i]] = nxt[i]
    else:
        head[cell[i]] = nxt[i]
    if nxt[i] >= 0:
        prv[nxt[i]] = prv[i]


@kernel
def cells_link(cell, head, nxt, prv):
    """Link every disc into the list of the cell it is labelled with."""
    head[:] = -1
    # Insert in reverse so each cell lists its discs in increasing index order.
    for i in range(cell.shape[0] - 1, -1, -1):
        cell_insert(head, nxt, prv, cell, i, cell[i])


@kernel
def cells_build(disc, cell, head, nxt, prv, fpar, ipar):
    """Label every disc with the cell of its current position and link the lists."""
    for i in range(disc.shape[0]):
        cell[i] = cell_of(disc[i, X], disc[i, Y], fpar, ipar)
    cells_link(cell, head, nxt, prv)


@inline_kernel
def cross_time(disc, cell, fpar, ipar, i):
    """Time at which disc i's centre leaves its cell, and through which side.

    Sides: 0 towards -x, 1 towards +x, 2 towards -y, 3 towards +y. Cells on the
    box boundary have no outer side (the wall turns the disc first).
    """
    ncx = ipar[Q_NCX]
    ncy = ipar[Q_NCY]
    c = cell[i]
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
        side = 0
    if vy > 0.0 and cy < ncy - 1:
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
def cell_order(head, nxt):
    """Disc indices listed cell by cell: a permutation that puts neighbours near in memory."""
    order = np.empty(nxt.shape[0], np.int32)
    k = 0
    for c in range(head.shape[0]):
        i = head[c]
        while i >= 0:
            order[k] = i
            k += 1
            i = nxt[i]
    return order
