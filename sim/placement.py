"""Placing discs without overlaps: random sequential addition, a triangular
lattice for dense packings, and the overlap check used to validate any start.

All of it works on a grid, so it costs O(n) expected rather than O(n^2).
"""

import math

import numpy as np

from . import boundary
from .cells import sort_by_label
from .jit import kernel

# Random sequential addition of equal discs jams near this packing fraction
# (about 0.547 in 2D); well before it, attempts per placed disc explode.
RSA_LIMIT = 0.54
LATTICE_LIMIT = 0.85


def _check_region(n, radius, region):
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 0:
        raise ValueError(f"n must be a non-negative integer, got {n!r}")
    radius = float(radius)
    if not math.isfinite(radius) or radius <= 0:
        raise ValueError(f"radius must be positive and finite, got {radius!r}")
    x0, y0, x1, y1 = (float(v) for v in region)
    if not all(math.isfinite(v) for v in (x0, y0, x1, y1)) or x1 <= x0 or y1 <= y0:
        raise ValueError(f"region must be (x0, y0, x1, y1) with x0 < x1 and y0 < y1, got {region!r}")
    if n > 0 and (x1 - x0 < 2 * radius or y1 - y0 < 2 * radius):
        raise ValueError(f"a disc of radius {radius} does not fit in region {region!r}")
    fraction = n * math.pi * radius**2 / ((x1 - x0) * (y1 - y0))
    return radius, (x0, y0, x1, y1), fraction


@kernel
def _add_random(candidates, r, x0, y0, head, following, ncx, ncy, cell, out, placed, n):
    """Accept each candidate centre that overlaps no placed disc, until n are placed.

    Placed centres are listed per grid cell (`head`, `following`); cells are at
    least 2 r wide, so a candidate need only be checked against the 3 x 3
    cells around it. Returns the number placed and the number of candidates used.
    """
    contact2 = 4.0 * r * r
    used = 0
    for k in range(candidates.shape[0]):
        if placed >= n:
            break
        used += 1
        x = candidates[k, 0]
        y = candidates[k, 1]
        cx = min(int((x - x0) / cell), ncx - 1)
        cy = min(int((y - y0) / cell), ncy - 1)
        free = True
        for gy in range(max(cy - 1, 0), min(cy + 2, ncy)):
            for gx in range(max(cx - 1, 0), min(cx + 2, ncx)):
                j = head[gy * ncx + gx]
                while j >= 0 and free:
                    dx = out[j, 0] - x
                    dy = out[j, 1] - y
                    free = dx * dx + dy * dy >= contact2
                    j = following[j]
        if free:
            out[placed, 0] = x
            out[placed, 1] = y
            following[placed] = head[cy * ncx + cx]
            head[cy * ncx + cx] = placed
            placed += 1
    return placed, used


@kernel
def _clear(points, radius, xs, ys, rs, start, cell, ncx, ncy):
    """Whether a disc of `radius` at each point overlaps none of the discs
    (xs, ys, rs), held in cell order (`start`: where each cell's run begins)
    on a grid of cells at least radius + max(rs) wide."""
    clear = np.ones(points.shape[0], np.bool_)
    for k in range(points.shape[0]):
        cx = min(max(int(points[k, 0] / cell), 0), ncx - 1)
        cy = min(max(int(points[k, 1] / cell), 0), ncy - 1)
        for gy in range(max(cy - 1, 0), min(cy + 2, ncy)):
            for gx in range(max(cx - 1, 0), min(cx + 2, ncx)):
                for j in range(start[gy * ncx + gx], start[gy * ncx + gx + 1]):
                    dx = xs[j] - points[k, 0]
                    dy = ys[j] - points[k, 1]
                    contact = radius + rs[j]
                    if dx * dx + dy * dy < contact * contact:
                        clear[k] = False
    return clear


def clear_of(avoid, radius):
    """A test of candidate centres: which of them put a disc of `radius`
    clear of the discs `avoid` = (positions, radii); None when there are none."""
    if avoid is None or len(avoid[0]) == 0:
        return None
    positions = np.asarray(avoid[0], dtype=float)
    radii = np.broadcast_to(np.asarray(avoid[1], dtype=float), (len(positions),))
    cell = max(radius + radii.max(), math.sqrt(np.ptp(positions[:, 0]) * np.ptp(positions[:, 1]) / len(positions)))
    ncx = max(1, math.ceil((positions[:, 0].max() + cell) / cell))
    ncy = max(1, math.ceil((positions[:, 1].max() + cell) / cell))
    labels = np.clip((positions[:, 1] / cell).astype(np.int64), 0, ncy - 1) * ncx + np.clip(
        (positions[:, 0] / cell).astype(np.int64), 0, ncx - 1
    )
    # In cell order, as _overlaps reads them: each cell's discs from consecutive memory.
    order, start = sort_by_label(labels, ncx * ncy)
    xs, ys, rs = positions[order, 0].copy(), positions[order, 1].copy(), radii[order].copy()
    return lambda points: _clear(
        np.ascontiguousarray(points, dtype=float), float(radius), xs, ys, rs, start, cell, ncx, ncy
    )


def random_positions(n, radius, region=(0.0, 0.0, 1.0, 1.0), seed=None, max_attempts=None, avoid=None):
    """Centres of `n` non-overlapping discs of `radius`, uniformly at random and
    wholly inside `region` = (x0, y0, x1, y1), by random sequential addition;
    none overlapping the discs `avoid` = (positions, radii), if given.

    Reaches packing fractions up to about 0.54 of the region; use
    `lattice_positions` beyond. Raises ValueError when the packing cannot be
    reached or `max_attempts` (default 200 n + 10^5) candidates are used up.
    """
    radius, (x0, y0, x1, y1), fraction = _check_region(n, radius, region)
    if fraction > RSA_LIMIT:
        raise ValueError(
            f"{n} discs of radius {radius} fill {fraction:.3f} of region {region!r}; random "
            f"placement jams near {RSA_LIMIT}: use lattice_positions (up to {LATTICE_LIMIT})"
        )
    rng = np.random.default_rng(seed)
    out = np.empty((n, 2))
    # Cells of at least a contact distance, and no more cells than discs (tiny
    # discs in a large region would otherwise ask for a grid beyond any memory).
    cell = max(2.0 * radius, math.sqrt((x1 - x0) * (y1 - y0) / max(n, 1)))
    ncx = max(1, math.ceil((x1 - x0) / cell))
    ncy = max(1, math.ceil((y1 - y0) / cell))
    head = np.full(ncx * ncy, -1, np.int64)
    following = np.empty(n, np.int64)
    lo = np.array([x0 + radius, y0 + radius])
    span = np.array([x1 - x0 - 2 * radius, y1 - y0 - 2 * radius])
    budget = 200 * n + 100_000 if max_attempts is None else int(max_attempts)
    clear = clear_of(avoid, radius)
    placed = attempts = 0
    while placed < n and attempts < budget:
        batch = min(max(2 * (n - placed), 1024), budget - attempts)
        candidates = lo + span * rng.random((batch, 2))
        if clear is not None:  # those on an avoided disc count as attempts used
            free = clear(candidates)
            attempts += int(np.sum(~free))
            candidates = candidates[free]
        placed, used = _add_random(candidates, radius, x0, y0, head, following, ncx, ncy, cell, out, placed, n)
        attempts += used
    if placed < n:
        raise ValueError(
            f"placed only {placed} of {n} discs of radius {radius} in region {region!r} "
            f"after {attempts} attempts (packing fraction {fraction:.3f} asked); "
            f"use lattice_positions or fewer or smaller discs"
        )
    return out


def _lattice_shape(width, height, spacing):
    """Columns and rows of a triangular lattice of `spacing` in a width x height box
    of centres (every other row shifted by half a spacing)."""
    cols = int(math.floor((width - 0.5 * spacing) / spacing)) + 1 if width >= 0.5 * spacing else 1
    rows = int(math.floor(height / (spacing * math.sqrt(3) / 2))) + 1
    return cols, rows


def lattice_positions(n, radius, region=(0.0, 0.0, 1.0, 1.0), seed=None, avoid=None):
    """Centres of `n` discs of `radius` on a triangular lattice inside `region`,
    spaced as widely as the region allows, for packings up to 0.85.

    When the lattice has more sites than `n`, a random choice of sites (from
    `seed`) is left empty. With `avoid` = (positions, radii), sites on those
    discs are left out, and the lattice is as wide as leaves n others.
    Raises ValueError when `n` discs cannot fit.
    """
    radius, (x0, y0, x1, y1), fraction = _check_region(n, radius, region)
    if n == 0:
        return np.empty((0, 2))
    # A hair inside the region, so that round-off never puts a disc past its edge.
    width = (x1 - x0 - 2 * radius) * (1 - 1e-9)
    height = (y1 - y0 - 2 * radius) * (1 - 1e-9)
    contact = 2 * radius * (1 + 1e-9)

    clear = clear_of(avoid, radius)

    def lattice(a):
        cols, rows = _lattice_shape(width, height, a)
        dy = a * math.sqrt(3) / 2
        # Centred in the region.
        off_x = x0 + radius + 0.5 * (width - ((cols - 1) * a + (0.5 * a if rows > 1 else 0.0)))
        off_y = y0 + radius + 0.5 * (height - (rows - 1) * dy)
        row, col = np.divmod(np.arange(cols * rows), cols)
        pts = np.column_stack([off_x + col * a + 0.5 * a * (row % 2), off_y + row * dy])
        return pts if clear is None else pts[clear(pts)]

    def sites(a):
        if clear is not None:
            return len(lattice(a))
        cols, rows = _lattice_shape(width, height, a)
        return cols * rows

    if sites(contact) < n:
        raise ValueError(
            f"{n} discs of radius {radius} do not fit in region {region!r} even on a "
            f"triangular lattice (packing fraction {fraction:.3f} asked, at most about 0.9)"
        )
    lo, hi = contact, max(width, height, contact) * 2 + contact
    # Halvings of the spacing's range: 64 bring it to round-off; each costs a whole lattice where discs are avoided.
    for _ in range(200 if clear is None else 64):
        mid = 0.5 * (lo + hi)
        if sites(mid) >= n:
            lo = mid
        else:
            hi = mid
    pts = lattice(lo)
    if len(pts) > n:
        keep = np.sort(np.random.default_rng(seed).choice(len(pts), n, replace=False))
        pts = pts[keep]
    return pts


@kernel
def _overlaps(positions, radii, width, height, ncx, ncy, limit, tolerance, px, py, wrap_x, wrap_y):
    """Up to `limit` overlapping pairs (i < j), found through a grid of cells
    `width` x `height`, at the nearest image across a periodic axis (px, py:
    sim.boundary); the neighbour cells wrap across an axis of period wrap_x
    (wrap_y), and are clipped to the grid where that is None.

    The discs are first copied in cell order, so that each cell's neighbours
    are read from consecutive memory: placed at random, a million discs or
    more would otherwise cost a cache miss per neighbour."""
    n = positions.shape[0]
    labels = np.empty(n, np.int64)
    for i in range(n):
        cx = min(max(int(positions[i, 0] / width), 0), ncx - 1)
        cy = min(max(int(positions[i, 1] / height), 0), ncy - 1)
        labels[i] = cy * ncx + cx
    order, start = sort_by_label(labels, ncx * ncy)
    xs, ys, rs = np.empty(n), np.empty(n), np.empty(n)
    for k in range(n):
        i = order[k]
        xs[k], ys[k], rs[k] = positions[i, 0], positions[i, 1], radii[i]
    found = np.empty((limit, 2), np.int64)
    count = 0
    for cy in range(ncy):
        for cx in range(ncx):
            for a in range(start[cy * ncx + cx], start[cy * ncx + cx + 1]):
                gy0, gy1 = (max(cy - 1, 0), min(cy + 2, ncy)) if wrap_y is None else (cy - 1, cy + 2)
                gx0, gx1 = (max(cx - 1, 0), min(cx + 2, ncx)) if wrap_x is None else (cx - 1, cx + 2)
                for row in range(gy0, gy1):
                    gy = (row + ncy) % ncy
                    for column in range(gx0, gx1):
                        gx = (column + ncx) % ncx
                        for b in range(max(start[gy * ncx + gx], a + 1), start[gy * ncx + gx + 1]):
                            dx = xs[b] - xs[a]
                            dy = ys[b] - ys[a]
                            if px is not None:  # the nearest image (sim.boundary)
                                dx -= px * math.floor(dx / px + 0.5)
                            if py is not None:
                                dy -= py * math.floor(dy / py + 0.5)
                            contact = rs[a] + rs[b]
                            if math.sqrt(dx * dx + dy * dy) < contact * (1.0 - tolerance):
                                if count < limit:
                                    found[count, 0] = min(order[a], order[b])
                                    found[count, 1] = max(order[a], order[b])
                                count += 1
    return found[: min(count, limit)], count


def overlapping_pairs(positions, radii, box, limit=10, tolerance=1e-10, periodic=(False, False)):
    """Pairs of discs closer than their contact distance by more than
    `tolerance` of it: (up to `limit` pairs as an (k, 2) array, total count).
    On a periodic axis (`periodic`: one flag per axis) distances are taken to
    the nearest image, and positions must lie in [0, L)."""
    positions = np.ascontiguousarray(positions, dtype=float)
    radii = np.ascontiguousarray(radii, dtype=float)
    if len(positions) < 2:
        return np.empty((0, 2), np.int64), 0
    # Cells as wide as the largest contact distance, but not so many that a
    # few big discs among tiny ones allocate a huge grid.
    cell = max(2 * radii.max(), max(box) / 4096)
    ncx = max(1, int(box[0] / cell))
    ncy = max(1, int(box[1] / cell))
    periods = boundary.periods(box, periodic)
    # Cells that tile each side exactly (a periodic side's last cell meets its first), each at
    # least `cell` across. The neighbours of a cell wrap across a periodic side of 3 cells and
    # more; with fewer, every cell of the side is scanned (with 2, the cells on either side of
    # one would be the same), pairs still met at their nearest image.
    wraps = tuple(period if period is not None and count >= 3 else None for period, count in zip(periods, (ncx, ncy)))
    return _overlaps(positions, radii, box[0] / ncx, box[1] / ncy, ncx, ncy, limit, tolerance, *periods, *wraps)
