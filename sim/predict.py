"""Predicting a disc's next event: pair, wall and cell crossing.

All times are on the engine clock and never earlier than `now`.
"""

import math

import numpy as np

from .cells import cross_time
from .jit import inline_kernel
from .queue import queue_update
from .state import (
    EV_NONE,
    EV_PAIR,
    EV_WALL,
    I_COUNT,
    I_KIND,
    I_PARTNER,
    I_SIDE,
    L_CELL,
    L_NEXT,
    P_LX,
    P_LY,
    Q_NCX,
    Q_NCY,
    S_CROSS,
    S_EVENT,
    VX,
    VY,
    WALL_BOTTOM,
    WALL_LEFT,
    WALL_RIGHT,
    WALL_TOP,
    R,
    T,
    X,
    Y,
)


@inline_kernel
def pair_time(disc, i, j, now):
    """Time from `now` until discs i and j touch, or inf if they never do.

    Uses the cancellation-free root c / (-b + sqrt(d)). A pair that overlaps by
    round-off and is approaching gets 0: it collides at once, never skipped.
    Written without branches: a mispredicted branch costs more than the root.
    """
    ti = now - disc[i, T]
    tj = now - disc[j, T]
    dx = (disc[j, X] + disc[j, VX] * tj) - (disc[i, X] + disc[i, VX] * ti)
    dy = (disc[j, Y] + disc[j, VY] * tj) - (disc[i, Y] + disc[i, VY] * ti)
    dvx = disc[j, VX] - disc[i, VX]
    dvy = disc[j, VY] - disc[i, VY]
    b = dx * dvx + dy * dvy
    contact = disc[i, R] + disc[j, R]
    c = dx * dx + dy * dy - contact * contact
    d = b * b - (dvx * dvx + dvy * dvy) * c
    # With c < 0 (overlap) and b < 0, d > b^2 and the root is negative: clamp to 0.
    t = max(c / (math.sqrt(max(d, 0.0)) - b), 0.0)
    return t if (b < 0.0) & (d > 0.0) else np.inf


@inline_kernel
def wall_time(disc, fpar, i):
    """Time at which disc i next reaches a wall, and which wall (-1 for none).

    The exercise's rule: (Lx - r - x) / vx for vx > 0, (r - x) / vx for vx < 0,
    never for vx = 0, and likewise in y.
    """
    r = disc[i, R]
    best = np.inf
    wall = -1
    vx = disc[i, VX]
    vy = disc[i, VY]
    if vx > 0.0:
        best = (fpar[P_LX] - r - disc[i, X]) / vx
        wall = WALL_RIGHT
    elif vx < 0.0:
        best = (r - disc[i, X]) / vx
        wall = WALL_LEFT
    if vy > 0.0:
        t = (fpar[P_LY] - r - disc[i, Y]) / vy
        if t < best:
            best = t
            wall = WALL_TOP
    elif vy < 0.0:
        t = (r - disc[i, Y]) / vy
        if t < best:
            best = t
            wall = WALL_BOTTOM
    return disc[i, T] + max(best, 0.0), wall


@inline_kernel
def scan_cells(disc, head, links, sched, info, counter, ipar, i, now, cx0, cx1, cy0, cy1):
    """Look for a pair event of disc i with the discs in cells [cx0, cx1] x [cy0, cy1]
    that comes before its scheduled one, and schedule the earliest found."""
    ncx = ipar[Q_NCX]
    ncy = ipar[Q_NCY]
    best = sched[i, S_EVENT] - now
    partner = -1
    for cy in range(max(cy0, 0), min(cy1, ncy - 1) + 1):
        for cx in range(max(cx0, 0), min(cx1, ncx - 1) + 1):
            j = head[cy * ncx + cx]
            while j >= 0:
                dt = pair_time(disc, i, j, now)
                if dt < best and j != i:
                    best = dt
                    partner = j
                j = links[j, L_NEXT]
    if partner >= 0:
        sched[i, S_EVENT] = now + best
        info[i, I_KIND] = EV_PAIR
        info[i, I_PARTNER] = partner
        info[i, I_COUNT] = counter[partner]


@inline_kernel
def schedule_wall(disc, sched, info, fpar, ipar, i, cx, cy):
    """Schedule disc i's wall event if it comes first. Only discs in the outer
    ring of cells need one: a centre reaches x = r only inside the first cell
    (cells are wider than any radius), so elsewhere a crossing comes first."""
    if cx == 0 or cy == 0 or cx == ipar[Q_NCX] - 1 or cy == ipar[Q_NCY] - 1:
        t_wall, wall = wall_time(disc, fpar, i)
        if t_wall < sched[i, S_EVENT]:
            sched[i, S_EVENT] = t_wall
            info[i, I_KIND] = EV_WALL
            info[i, I_PARTNER] = wall


@inline_kernel
def schedule(sched, tree_t, tree_i, i):
    """Put disc i's earliest event (pair/wall or cell crossing) in the queue."""
    queue_update(tree_t, tree_i, i, min(sched[i, S_EVENT], sched[i, S_CROSS]))


@inline_kernel
def predict(disc, head, links, sched, info, counter, tree_t, tree_i, fpar, ipar, i, now):
    """Schedule disc i's next event from scratch: wall, pairs in the 3 x 3 cells
    around it, and the moment it leaves its cell. Disc i must be at `now`."""
    ncx = ipar[Q_NCX]
    c = links[i, L_CELL]
    cx = c % ncx
    cy = c // ncx
    sched[i, S_EVENT] = np.inf
    info[i, I_KIND] = EV_NONE
    schedule_wall(disc, sched, info, fpar, ipar, i, cx, cy)
    scan_cells(disc, head, links, sched, info, counter, ipar, i, now, cx - 1, cx + 1, cy - 1, cy + 1)
    sched[i, S_CROSS], info[i, I_SIDE] = cross_time(disc, links, fpar, ipar, i)
    schedule(sched, tree_t, tree_i, i)
