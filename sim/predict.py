"""Predicting a disc's next event: pair, wall and cell crossing.

All times are on the engine clock and never earlier than `now`.
"""

import math

import numpy as np

from .cells import cross_time
from .field import field_wall_time
from .flight import moving
from .jit import inline_kernel, prefetch, unsigned
from .queue import queue_update
from .state import EV_NONE, EV_PAIR, EV_WALL, WALL_BOTTOM, WALL_LEFT, WALL_RIGHT, WALL_TOP, prefetching


@inline_kernel
def pair_time(disc, params, i, j, now, g):
    """Time from `now` until discs i and j touch, or inf if they never do."""
    x, y, vx, vy, r = moving(disc, params, i, now, g)
    return time_to_meet(x, y, vx, vy, r, disc, params, j, now, g)


@inline_kernel
def time_to_meet(x, y, vx, vy, r, disc, params, j, now, g):
    """Time from `now` until a disc at (x, y) at `now`, of velocity (vx, vy) and
    radius r, touches disc j, or inf if they never do. A scan takes the
    first disc's position once, not again for every neighbour. Gravity pulls
    both alike: their relative motion is a straight line, as without it.

    Uses the cancellation-free root c / (-b + sqrt(d)). A pair that overlaps by
    round-off and is approaching gets 0: it collides at once, never skipped.
    Written without branches: a mispredicted branch costs more than the root.
    """
    ox, oy, ovx, ovy, o_r = moving(disc, params, j, now, g)
    dx = ox - x
    dy = oy - y
    dvx = ovx - vx
    dvy = ovy - vy
    b = dx * dvx + dy * dvy
    contact = r + o_r
    c = dx * dx + dy * dy - contact * contact
    # d = b^2 - |dv|^2 c by Lagrange's identity, without its cancellation when
    # the pair is predicted from far away (|dx| >> contact): that form errs by
    # eps (|dx| / contact)^2 of the contact distance, this one by eps |dx| / contact.
    cross = dx * dvy - dy * dvx
    d = (dvx * dvx + dvy * dvy) * (contact * contact) - cross * cross
    # With c < 0 (overlap) and b < 0, d > b^2 and the root is negative: clamp to 0.
    t = max(c / (math.sqrt(max(d, 0.0)) - b), 0.0)
    return t if (b < 0.0) & (d > 0.0) else np.inf


@inline_kernel
def wall_time(disc, params, i, lowest_row, horizon, px, py, g, vibrating):
    """Time at which disc i next reaches a wall, and which wall (-1 for none).

    The study's rule: (Lx - r - x) / vx for vx > 0, (r - x) / vx for vx < 0,
    never for vx = 0, and likewise in y; a periodic axis (px, py: see
    sim.boundary) has no walls. Under gravity (g) a disc's coordinate is a
    parabola that may turn back to the wall it left (sim.field), and a
    vibrating floor (vibrating not None: sim.driven; it needs gravity) is met
    where it is then by a disc of the lowest row of cells, searched up to
    `horizon` (the time the disc leaves its cell, beyond which it is
    predicted again).
    """
    d = disc[i]
    if g is not None:
        return field_wall_time(d, params, lowest_row, horizon, px, py, vibrating)
    best = np.inf
    wall = -1
    walls_x, walls_y = px is None, py is None  # constants, folded into the tests (sim.boundary)
    if walls_x & (d.vx > 0.0):
        best = (params[0].lx - d.r - d.x) / d.vx
        wall = WALL_RIGHT
    elif walls_x & (d.vx < 0.0):
        best = (d.r - d.x) / d.vx
        wall = WALL_LEFT
    if walls_y & (d.vy > 0.0):
        t = (params[0].ly - d.r - d.y) / d.vy
        if t < best:
            best = t
            wall = WALL_TOP
    elif walls_y & (d.vy < 0.0):
        t = (d.r - d.y) / d.vy
        if t < best:
            best = t
            wall = WALL_BOTTOM
    return d.t + max(best, 0.0), wall


@inline_kernel
def nearest_pair(disc, head, params, i, now, limit, cx0, cx1, cy0, cy1, exclude, px, py, g):
    """The earliest pair event of disc i with the discs in cells [cx0, cx1] x
    [cy0, cy1], if it comes less than `limit` after `now`: (time from now, partner),
    partner -1 if none, never `exclude`. Reads only: callers write the result once.
    Cells beyond the grid are none between walls, and on a periodic axis the
    cells across the seam, their discs met at their nearest image (sim.boundary).

    Right after a pair collides each excludes the other: in exact arithmetic the
    pair can only separate, and a touching pair whose normal approach is below
    round-off would otherwise collide again at the same instant, for ever."""
    ncx = params[0].ncx
    ncy = params[0].ncy
    best = limit
    partner = -1
    x, y, vx, vy, r = moving(disc, params, i, now, g)
    # The cells to scan: clipped to the grid between walls, across the seam on
    # a periodic axis (cx0 >= -1, cx1 <= ncx there), where `wrap` (+1 past the
    # last cell, -1 before the first, always 0 between walls) names the cell
    # it is and the query disc is shifted the other way, to meet the discs
    # listed there at their nearest image (sim.boundary).
    seam_x, seam_y = px is not None, py is not None
    sx0, sx1 = max(cx0, -seam_x), min(cx1, ncx - 1 + seam_x) + 1
    sy0, sy1 = max(cy0, -seam_y), min(cy1, ncy - 1 + seam_y) + 1
    # Ask for each cell's first disc before scanning: walking the lists would
    # otherwise wait for one cold record after another (an empty cell's -1
    # prefetches a line that is never read, harmlessly).
    if prefetching(disc):
        for row in range(sy0, sy1):
            cy = row - seam_y * ((row >= ncy) - (row < 0)) * ncy
            for column in range(sx0, sx1):
                cx = column - seam_x * ((column >= ncx) - (column < 0)) * ncx
                prefetch(disc, head[unsigned(cy * ncx + cx)])
    for row in range(sy0, sy1):
        wrap_y = seam_y * ((row >= ncy) - (row < 0))
        cy = row - wrap_y * ncy
        qy = y if wrap_y == 0 else y - wrap_y * params[0].ly
        for column in range(sx0, sx1):
            wrap_x = seam_x * ((column >= ncx) - (column < 0))
            cx = column - wrap_x * ncx
            qx = x if wrap_x == 0 else x - wrap_x * params[0].lx
            j = np.int64(head[unsigned(cy * ncx + cx)])  # int64 from the start, as disc.next is
            while j >= 0:
                dt = time_to_meet(qx, qy, vx, vy, r, disc, params, j, now, g)
                # Disc i meets itself never: their b is 0, their time inf.
                if dt < best and j != exclude:
                    best = dt
                    partner = j
                j = disc[unsigned(j)].next
    return best, partner


@inline_kernel
def on_ring(params, cx, cy, px, py):
    """Whether cell (cx, cy) touches a wall. A centre reaches x = r only inside
    the first cell (cells are wider than any radius), so discs elsewhere meet
    a cell boundary before any wall and need no wall prediction. A periodic
    axis has none."""
    walls_x, walls_y = px is None, py is None
    return (walls_x & ((cx == 0) | (cx == params[0].ncx - 1))) | (walls_y & ((cy == 0) | (cy == params[0].ncy - 1)))


@inline_kernel
def predict(disc, event, head, tree_t, tree_i, tree_off, params, i, now, exclude, px, py, g, vibrating):
    """Schedule disc i's next event from scratch: wall, pairs in the 3 x 3 cells
    around it (not with `exclude`, -1 for none), and the moment it leaves its
    cell, in a box of periods px, py (sim.boundary), under gravity g (sim.field)
    and over a vibrating floor or not (sim.driven). Disc i must be at `now`."""
    cx = np.int64(event[i].cx)  # as cross_cell's: one compiled on_ring for both
    cy = np.int64(event[i].cy)
    best = np.inf
    kind = EV_NONE
    partner = -1
    t_cross, side = cross_time(disc, event, params, i, px, py, g)
    if on_ring(params, cx, cy, px, py):
        best, partner = wall_time(disc, params, i, cy == 0, t_cross, px, py, g, vibrating)
        kind = EV_WALL if partner >= 0 else EV_NONE
    dt, j = nearest_pair(disc, head, params, i, now, best - now, cx - 1, cx + 1, cy - 1, cy + 1, exclude, px, py, g)
    e = event[i]
    if j >= 0:
        best = now + dt
        kind = EV_PAIR
        partner = j
        e.count = disc[j].counter
    e.kind = kind
    e.partner = partner
    schedule(event, tree_t, tree_i, tree_off, i, best, t_cross, side)


@inline_kernel
def schedule(event, tree_t, tree_i, tree_off, i, t, t_cross, side):
    """Disc i's next pair or wall event comes at t (its kind and partner written by the caller), its
    next cell crossing at t_cross through `side`: its leaf in the queue holds the earlier."""
    e = event[i]
    e.t = t
    e.t_cross = t_cross
    e.side = side
    queue_update(tree_t, tree_i, tree_off, i, min(t, t_cross))
