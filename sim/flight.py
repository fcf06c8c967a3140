"""Free flight: where a disc is at a time, and moving it there.

Each disc's record holds its position and velocity at its own local time
(disc.t); it is moved only when it takes part in an event or the state is
read. Between events it flies on a straight line, or under gravity (g not
None: sim.field) on a parabola, its velocity turning with it.
"""

import numpy as np

from .jit import inline_kernel, unsigned


@inline_kernel
def moving(disc, params, i, now, g):
    """Disc i's position at `now`, its velocity there and its radius (its
    record holds the position and velocity at the disc's own local time; under
    gravity, g not None, both move on along its parabola: sim.field)."""
    a = disc[unsigned(i)]
    ta = now - a.t
    x, y, vx, vy = a.x + a.vx * ta, a.y + a.vy * ta, a.vx, a.vy
    if g is not None:
        half = 0.5 * ta * ta
        x += params[0].gx * half
        y += params[0].gy * half
        vx += params[0].gx * ta
        vy += params[0].gy * ta
    return x, y, vx, vy, a.r


@inline_kernel
def advance_disc(disc, params, i, now, g):
    """Move disc i's record along its flight to time `now`."""
    d = disc[i]
    d.x, d.y, d.vx, d.vy, _ = moving(disc, params, i, now, g)
    d.t = now


@inline_kernel
def flown(disc, params, ident, now, g):
    """Every disc's position and velocity at `now`, each moved along its flight as advance_disc
    would move it (the records stay where they are), in the caller's order (`ident`: each record's
    caller index). One pass in compiled code: in numpy, the strided records and the reordering took a
    short run longer than its events did. It keeps the GIL (an inline_kernel, not a kernel): it is over
    in microseconds, and a thread that lets go of the GIL while the recorder's thread works waits up to
    the switch interval to get it back."""
    n = disc.shape[0]
    positions, velocities = np.empty((n, 2)), np.empty((n, 2))
    for i in range(n):
        x, y, vx, vy, _ = moving(disc, params, i, now, g)
        k = unsigned(ident[i])
        positions[k, 0], positions[k, 1] = x, y
        velocities[k, 0], velocities[k, 1] = vx, vy
    return positions, velocities
