"""When a coordinate on a parabola reaches a line: the walls' and cells' times under gravity.

Under gravity a disc's coordinate is x(t) = x + v t + a t^2 / 2, and a wall or
a cell's side at `target` is reached at a root of

    a t^2 / 2 + v t + (x - target) = 0.

The textbook root (-v + sqrt(v^2 - 2 a (x - target))) / a loses every digit
when a t is small beside v (a fast disc, weak gravity: the two terms cancel),
so each root is taken in the form that adds like signs (Numerical Recipes
5.6): with q = -(v + sign(v) sqrt(D)) / 2, the roots are q / (a / 2) and
(x - target) / q. Neither form divides by a small difference.

Each of a disc's lines is one such root: the walls (field_wall_time; a
vibrating floor is met as sim.driven finds it) and its cell's four sides
(field_cross_time). These are the gravity-kind kernels' versions of
predict.wall_time and cells.cross_time, which call them where g is not None.
"""

import math

import numpy as np

from .driven import floor_time
from .jit import inline_kernel, kernel
from .state import WALL_BOTTOM, WALL_LEFT, WALL_RIGHT, WALL_TOP


@inline_kernel
def reach_time(x, v, a, target, toward):
    """The first time t >= 0 at which x + v t + a t^2 / 2 reaches `target`, which lies on the side
    `toward` (+1: above x, -1: below), moving towards it; inf if never. A coordinate at or a hair past
    `target` by round-off and moving on (or pushed on) gets 0: it is met now, never skipped."""
    h = toward * (target - x)  # the distance still to go
    u = toward * v  # the speed towards it
    b = toward * a  # the acceleration towards it
    if h <= 0.0:
        if u > 0.0 or (u == 0.0 and b > 0.0):
            return 0.0
        return -2.0 * u / b if b > 0.0 else np.inf  # leaving, pulled back to it
    d = u * u + 2.0 * b * h
    if d < 0.0:
        return np.inf  # turned back before it
    root = math.sqrt(d)
    if u >= 0.0:
        return 2.0 * h / (u + root) if u + root > 0.0 else np.inf
    return (root - u) / b if b > 0.0 else np.inf  # moving away, then pulled back


@kernel
def field_wall_time(d, params, lowest_row, horizon, px, py, vibrating):
    """predict.wall_time under gravity: each wall is reached at a root of a quadratic (reach_time), and a
    vibrating floor (vibrating not None: sim.driven) by a disc of the lowest row of cells, searched up
    to `horizon` (engine time)."""
    best = np.inf
    wall = -1
    if px is None:
        best = reach_time(d.x, d.vx, params[0].gx, params[0].lx - d.r, 1.0)
        wall = WALL_RIGHT if best < np.inf else -1
        t = reach_time(d.x, d.vx, params[0].gx, d.r, -1.0)
        if t < best:
            best, wall = t, WALL_LEFT
    if py is None:
        t = reach_time(d.y, d.vy, params[0].gy, params[0].ly - d.r, 1.0)
        if t < best:
            best, wall = t, WALL_TOP
        if vibrating is None:
            t = reach_time(d.y, d.vy, params[0].gy, d.r, -1.0)
        elif lowest_row:
            t = floor_time(d, params, params[0].gy, horizon)
        else:
            t = np.inf  # cells are taller than the floor's reach: only the lowest row meets it
        if t < best:
            best, wall = t, WALL_BOTTOM
    return d.t + best, wall


@kernel
def field_cross_time(d, params, cx, cy, px, py):
    """cells.cross_time under gravity: each of the four sides is reached at a root of a quadratic
    (reach_time), the outer sides of cells on a wall never."""
    open_x, open_y = px is not None, py is not None
    w, h = params[0].cell_width, params[0].cell_height
    gx, gy = params[0].gx, params[0].gy
    t = (
        reach_time(d.x, d.vx, gx, cx * w, -1.0) if (cx > 0) | open_x else np.inf,
        reach_time(d.x, d.vx, gx, (cx + 1) * w, 1.0) if (cx < params[0].ncx - 1) | open_x else np.inf,
        reach_time(d.y, d.vy, gy, cy * h, -1.0) if (cy > 0) | open_y else np.inf,
        reach_time(d.y, d.vy, gy, (cy + 1) * h, 1.0) if (cy < params[0].ncy - 1) | open_y else np.inf,
    )
    side = 0
    for k in range(1, 4):
        if t[k] < t[side]:
            side = k
    return d.t + t[side], side
