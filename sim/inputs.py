"""Checking what a caller hands the engine: the discs' arrays, the box and
the numbers of the collision laws. Each check raises a ValueError that names
the input and the value (and which discs), before anything is built.
"""

import math

import numpy as np

from . import boundary
from .placement import overlapping_pairs
from .state import fold


def per_disc(value, n, name, dtype=float):
    """A scalar broadcast to n discs, or an array of length n."""
    arr = np.asarray(value, dtype=dtype)
    if arr.ndim == 0:
        arr = np.full(n, arr, dtype=dtype)
    if arr.shape != (n,):
        raise ValueError(f"{name} must be a scalar or have shape ({n},), got shape {arr.shape}")
    return arr


def vectors(value, name):
    arr = np.asarray(value, dtype=float)
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise ValueError(f"{name} must have shape (N, 2), got shape {arr.shape}")
    return arr


def _first(mask):
    idx = np.flatnonzero(mask)
    shown = ", ".join(str(i) for i in idx[:10])
    return f"{shown}{', ...' if len(idx) > 10 else ''} ({len(idx)} in all)"


def check_finite(arr, name):
    bad = ~np.isfinite(arr)
    if arr.ndim > 1:
        bad = bad.any(axis=1)
    if bad.any():
        raise ValueError(f"{name} must be finite; not so for disc(s) {_first(bad)}")


def number(value, name):
    """`value` as a float, or a ValueError naming it (float('a') would name neither)."""
    try:
        return float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None


def check_fraction(value, name):
    value = number(value, name)
    if not 0.0 <= value <= 1.0:
        raise ValueError(f"{name} must be between 0 and 1, got {value!r}")
    return value


def check_tc(value):
    value = number(value, "tc")
    if not (math.isfinite(value) and value >= 0):
        raise ValueError(f"tc must be non-negative and finite, got {value!r}")
    return value


def periodic_flags(periodic):
    """(periodic in x, periodic in y) from `periodic`: one flag for both axes, or one per axis."""
    if isinstance(periodic, (bool, np.bool_)):
        return (bool(periodic),) * 2
    try:
        flags = tuple(periodic)
    except TypeError:
        flags = ()
    if len(flags) != 2 or not all(isinstance(f, (bool, np.bool_)) for f in flags):
        raise ValueError(f"periodic must be True, False or one of them per axis, (x, y), got {periodic!r}")
    return tuple(bool(f) for f in flags)


def validated(
    positions, velocities, radii, masses, box, restitution, wall_restitution, tc, species, periodic, floor=0.0
):
    """The inputs as arrays, or a ValueError naming what is wrong (and which discs). On a periodic
    axis positions are folded into [0, L) and a disc may straddle the seam. `floor`: where the
    floor is now (a vibrating one moves)."""
    positions = vectors(positions, "positions")
    n = len(positions)
    velocities = vectors(velocities, "velocities")
    if len(velocities) != n:
        raise ValueError(f"velocities has {len(velocities)} rows but positions has {n}")
    radii = per_disc(radii, n, "radii")
    masses = per_disc(masses, n, "masses")
    species = per_disc(0 if species is None else species, n, "species", dtype=np.int64)
    for arr, name in ((positions, "positions"), (velocities, "velocities"), (radii, "radii"), (masses, "masses")):
        check_finite(arr, name)
    if (radii <= 0).any():
        raise ValueError(f"radii must be positive; not so for disc(s) {_first(radii <= 0)}")
    if (masses <= 0).any():
        raise ValueError(f"masses must be positive; not so for disc(s) {_first(masses <= 0)}")
    try:
        lx, ly = (float(v) for v in box)
    except (TypeError, ValueError):
        raise ValueError(f"box must be (Lx, Ly), got {box!r}") from None
    if not (math.isfinite(lx) and math.isfinite(ly) and lx > 0 and ly > 0):
        raise ValueError(f"box sides must be positive and finite, got {box!r}")
    xi = check_fraction(restitution, "restitution")
    xi_wall = xi if wall_restitution is None else check_fraction(wall_restitution, "wall_restitution")
    tc = check_tc(tc)

    periods = boundary.periods((lx, ly), periodic)
    positions = np.array(positions)
    # A disc may touch a wall; round-off of a few ulps past it is tolerated.
    slack = 1e-12 * max(lx, ly)
    outside = np.zeros(n, bool)
    for axis, (side, period, low) in enumerate(zip((lx, ly), periods, (0.0, floor))):
        if period is None:
            outside |= (positions[:, axis] < low + radii - slack) | (positions[:, axis] > side - radii + slack)
        else:
            positions[:, axis] = fold(positions[:, axis], period)
    if outside.any():
        raise ValueError(f"disc(s) {_first(outside)} reach outside the box (0, 0)-({lx}, {ly})")
    pairs, count = overlapping_pairs(positions, radii, (lx, ly), periodic=periodic)
    if count:
        i, j = pairs[0]
        gap = np.hypot(*(positions[j] - positions[i])) - (radii[i] + radii[j])
        shown = ", ".join(f"({a}, {b})" for a, b in pairs)
        raise ValueError(
            f"{count} overlapping pair(s) of discs, e.g. {shown}; discs {i} and {j} "
            f"overlap by {-gap:.3g} (contact distance {radii[i] + radii[j]:.3g})"
        )
    return positions, velocities, radii, masses, species, (lx, ly), xi, xi_wall, tc, periods
