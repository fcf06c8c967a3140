"""Beds poured and settled under gravity, kept on disk so that the settling is paid once per bed.

A bed's discs are dropped from where they were placed and left to settle for a
fixed time; what they settle to depends on every number of the pour and on the
engine that ran it, so a settled bed is filed under a digest of both. The
folder is $GASVIZ_CACHE, else $XDG_CACHE_HOME/gasviz, else ~/.cache/gasviz
(under beds/). A bed that cannot be kept (a read-only disk) is settled again
the next time; one that cannot be read is settled again and replaced.
"""

import hashlib
import json
import os
import sys
from pathlib import Path

import numpy as np

STEPS = 10  # the settling runs in this many stretches, each told on the terminal


def folder():
    """Where settled beds are kept."""
    root = os.environ.get("GASVIZ_CACHE") or Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "gasviz"
    return Path(root) / "beds"


def settled(positions, radius, settle_time, **physics):
    """(positions, velocities) of the discs at `positions` (radius `radius`, mass 1, at rest), dropped into
    sim.Simulation(..., **physics) (box, gravity, restitution, tc, wall_temperature, seed) and run to
    `settle_time`: read from the folder where this very pour was settled before, else settled and kept."""
    import sim

    pour = {
        "positions": hashlib.sha256(np.ascontiguousarray(positions, dtype=float).tobytes()).hexdigest(),
        "radius": radius,
        "settle_time": settle_time,
        "engine": sim.jit.EngineSources.digest,
        **physics,
    }
    path = folder() / (hashlib.sha256(json.dumps(pour, sort_keys=True).encode()).hexdigest()[:24] + ".npz")
    if path.exists():
        try:
            bed = sim.Simulation.load(path)
            return bed.positions, bed.velocities
        except (OSError, ValueError):
            pass  # unreadable: settled again, and replaced
    bed = sim.Simulation(positions, np.zeros_like(positions), radius, 1.0, **physics)
    told = sys.stderr.isatty()  # a terminal sees it go; a log gets one line
    print(
        f"Settling the bed under gravity to t = {settle_time:.3g}, once (kept in {path.parent})",
        end="" if told else "\n",
        file=sys.stderr,
        flush=True,
    )
    for step in range(1, STEPS + 1):
        bed.run(until_time=settle_time * step / STEPS)
        if told:
            print(
                f"\rSettling the bed under gravity: t = {bed.time:.3g} of {settle_time:.3g}, "
                f"{bed.pair_collisions:,} pair collisions (once: kept in {path.parent})",
                end="",
                file=sys.stderr,
                flush=True,
            )
    if told:
        print(file=sys.stderr)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        bed.save(path)
    except OSError as error:
        print(
            f"The settled bed could not be kept in {path.parent} ({error.strerror or error}): the next run settles "
            "it again.",
            file=sys.stderr,
        )
    return bed.positions, bed.velocities
