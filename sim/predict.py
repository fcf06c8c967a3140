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
def nearest_pair(disc, head, links, ipar, i, now, limit, cx0, cx1, cy0, cy1):
    """The earliest pair event of disc i with the discs in cells [cx0, cx1] x
    [cy0, cy1], if it comes less than `limit` after `now`: (time from now, partner),
    partner -1 if none. Reads only: callers write the result once."""
    ncx = ipar[Q_NCX]
    ncy = ipar[Q_NCY]
    best = limit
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
    return best, partner


@inline_kernel
def on_ring(ipar, cx, cy):
    """Whether cell (cx, cy) touches a wall. A centre reaches x = r only inside
    the first cell (cells are wider than any radius), so discs elsewhere meet
    a cell boundary before any wall and need no wall prediction."""
    return cx == 0 or cy == 0 or cx == ipar[Q_NCX] - 1 or cy == ipar[Q_NCY] - 1


@inline_kernel
def predict(disc, head, links, sched, info, counter, tree_t, tree_i, fpar, ipar, i, now):
    """Schedule disc i's next event from scratch: wall, pairs in the 3 x 3 cells
    around it, and the moment it leaves its cell. Disc i must be at `now`."""
    ncx = ipar[Q_NCX]
    c = links[i, L_CELL]
    cx = c % ncx
    cy = c // ncx
    best = np.inf
    kind = EV_NONE
    partner = -1
    if on_ring(ipar, cx, cy):
        best, partner = wall_time(disc, fpar, i)
        kind = EV_WALL if partner >= 0 else EV_NONE
    dt, j = nearest_pair(disc, head, links, ipar, i, now, best - now, cx - 1, cx + 1, cy - 1, cy + 1)
    if j >= 0:
        best = now + dt
        kind = EV_PAIR
        partner = j
        info[i, I_COUNT] = counter[j]
    t_cross, side = cross_time(disc, links, fpar, ipar, i)
    sched[i, S_EVENT] = best
    sched[i, S_CROSS] = t_cross
    info[i, I_KIND] = kind
    info[i, I_PARTNER] = partner
    info[i, I_SIDE] = side
    queue_update(tree_t, tree_i, i, min(best, t_cross))
