"""Free flight under uniform gravity: when a coordinate on a parabola reaches a line.

Under gravity a disc's coordinate is x(t) = x + v t + a t^2 / 2, and a wall or
a cell's side at `target` is reached at a root of

    a t^2 / 2 + v t + (x - target) = 0.

The textbook root (-v + sqrt(v^2 - 2 a (x - target))) / a loses every digit
when a t is small beside v (a fast disc, weak gravity: the two terms cancel),
so each root is taken in the form that adds like signs (Numerical Recipes
5.6): with q = -(v + sign(v) sqrt(D)) / 2, the roots are q / (a / 2) and
(x - target) / q. Neither form divides by a small difference.
"""

import math

import numpy as np

from .jit import inline_kernel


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
