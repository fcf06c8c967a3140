"""A group of discs as a scene file's [[group]] (or a change's add) describes
it, placed: its positions checked or drawn in its region clear of the discs
already there, and its velocities drawn."""

import math

import numpy as np

from .format import SceneFileError, table_name


def place(scene, seed, path):
    """Positions, velocities, radii, masses and species labels of every group, in
    order; each group's discs inside the box and clear of every disc before them."""
    box, periodic = scene["box"]["size"], tuple(scene["box"]["periodic"])
    rng = np.random.default_rng(seed)
    parts = []
    for label, group in enumerate(scene["groups"]):
        before = [np.concatenate([p[0] for p in parts]), np.concatenate([p[2] for p in parts])] if parts else None
        n = group["n"]
        positions = group_positions(group, before, box, periodic, rng, path, table_name("group", group["name"]))
        parts.append(
            (
                positions,
                velocities_of(group, rng),
                np.full(n, group["radius"]),
                np.full(n, group["mass"]),
                np.full(n, label, np.int64),
            )
        )
    return tuple(np.concatenate(column) for column in zip(*parts))


def group_positions(group, before, box, periodic, rng, path, where):
    """Where a group's discs go: its positions, checked, or placed in its region (drawn from `rng`); inside
    the box and clear of the discs `before` = (positions, radii), or a SceneFileError naming `where`."""
    import sim

    lx, ly = box
    n, r = group["n"], group["radius"]
    if group["positions"] is not None:
        positions = group["positions"]
        # Between walls a disc must lie wholly inside; across a periodic side, its centre in [0, L).
        outside = np.zeros(n, bool)
        for axis, (side, flag) in enumerate(zip((lx, ly), periodic)):
            low, high = (0.0, side) if flag else (r, side - r)
            outside |= (positions[:, axis] < low) | (positions[:, axis] > high)
            if flag:
                outside |= positions[:, axis] == side  # [0, L): L is 0 again
        if outside.any():
            k = int(np.flatnonzero(outside)[0])
            raise SceneFileError(
                f"{path}: {where}: positions[{k}] = {positions[k].tolist()}: a disc of radius "
                f"{r:g} there reaches outside the box [0, {lx:g}] x [0, {ly:g}]"
            )
        own, count = sim.overlapping_pairs(positions, np.full(n, r), (lx, ly), periodic=periodic)
        if count:
            a, b = own[0]
            raise SceneFileError(
                f"{path}: {where}: positions[{a}] and positions[{b}] overlap (discs of radius "
                f"{r:g} at {positions[a].tolist()} and {positions[b].tolist()})"
            )
        if before is not None:
            clear = sim.placement.clear_of(before, r)(positions)
            if not clear.all():
                k = int(np.flatnonzero(~clear)[0])
                raise SceneFileError(
                    f"{path}: {where}: positions[{k}] = {positions[k].tolist()} lies on a disc already there"
                )
        return positions
    region = group["region"] or [0.0, 0.0, lx, ly]
    if region[0] < 0 or region[1] < 0 or region[2] > lx or region[3] > ly:
        raise SceneFileError(f"{path}: {where}: region = {region}: must lie in the box [0, {lx:g}] x [0, {ly:g}]")
    random = group["placement"] == "random"
    packing = n * math.pi * r**2 / ((region[2] - region[0]) * (region[3] - region[1]))
    if random and packing > sim.placement.RSA_LIMIT:
        raise SceneFileError(
            f"{path}: {where}: n = {n} discs of radius = {r:g} would fill {packing:.3g} of "
            f'their region, and placement = "random" jams near '
            f'{sim.placement.RSA_LIMIT}: give placement = "lattice" (up to '
            f"{sim.placement.LATTICE_LIMIT}), fewer or smaller discs, or a larger region"
        )
    place_in = sim.random_positions if random else sim.lattice_positions
    try:
        return place_in(n, r, region=region, seed=rng, avoid=before)
    except ValueError:
        around = " beside the discs already there" if before is not None else ""
        advice = (
            'give placement = "lattice", fewer or smaller discs, or a larger region'
            if random
            else "give fewer or smaller discs, or a larger region"
        )
        raise SceneFileError(
            f"{path}: {where}: n = {n} discs of radius = {r:g} (a packing of {packing:.3g} "
            f'of their region) do not fit with placement = "{group["placement"]}"'
            f"{around}: {advice}"
        ) from None


def velocities_of(group, rng):
    n = group["n"]
    if group["velocities"] == "speed":
        angle = rng.uniform(0.0, 2.0 * np.pi, n)
        return group["speed"] * np.column_stack([np.cos(angle), np.sin(angle)])
    if group["velocities"] == "temperature":
        return rng.normal(scale=math.sqrt(group["temperature"] / group["mass"]), size=(n, 2))
    return np.tile(group["velocity"], (n, 1))


def mean_speed(group):
    """A group's mean speed at the start."""
    if group["velocities"] == "speed":
        return group["speed"]
    if group["velocities"] == "temperature":
        return math.sqrt(math.pi * group["temperature"] / (2 * group["mass"]))
    return math.hypot(*group["velocity"])
