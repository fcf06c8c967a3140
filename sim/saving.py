"""A simulation's whole state in one .npz file, and back: a loaded simulation
continues bit for bit as the saved one would have.

Bit for bit means the engine's own arrays, not a fresh start from positions
and velocities: the engine keeps each disc at its own local time, with its
scheduled event, its cell and its place in the cell's list, and re-bases the
clock at event counts. Starting over from the positions at one time would
round them differently and predict every event afresh. So the file holds the
engine's records as they are (under "engine/"), and beside them, in the
caller's disc order, what a reader wants without knowing the engine:
positions and velocities at the current time, radii, masses, species, the
box, restitutions, t_c, the time, the counters and the engine's settings.

Loading checks everything before anything is built: the format and its
version, every array's presence, shape and type, and that the two halves
agree (the positions the engine's records give are the ones stored, each
disc is listed once, in its own cell). The event tree is not stored: it is
rebuilt from the discs' event times, which gives the same tree.
"""

import math
import os
import secrets
import zipfile
from pathlib import Path

import numpy as np

from . import boundary, inputs, physics
from .queue import queue_build
from .state import (
    CLOCK,
    COUNTS,
    DISC_IN_PAIR,
    EVENT_IN_PAIR,
    EV_PAIR,
    PAIR,
    PARAMS,
    PARAMS_2,
    allocate,
    caller_order,
    discs_at,
)

FORMAT = "gasviz simulation state"
# Version 2 adds the box's kind (`periodic`, one flag per axis) and the discs'
# image counts (engine/image); a version 1 file is a walled box, every count 0.
# Version 3's parameters add gravity and the driven walls (sim.physics); a
# file of version 1 or 2 has neither.
VERSION = 3
READS = (1, 2, 3)

# The engine's arrays stored as they are, with their record types.
ENGINE_ARRAYS = {
    "pair": PAIR,
    "last_collision": np.dtype(np.float64),
    "head": np.dtype(np.int32),
    "ident": np.dtype(np.int64),
    "params": PARAMS,
    "counts": COUNTS,
    "clock": CLOCK,
}
# What a reader gets in the caller's order, and what loading checks them against.
COUNTERS = ("events", "pair", "wall", "cross", "stale", "tc_elastic", "sorts")
READABLE = (
    "positions",
    "velocities",
    "radii",
    "masses",
    "species",
    "box",
    "restitution",
    "tc",
    "time",
    "initial_kinetic_energy",
    "stop_reason",
    "counters",
    "engine_settings",
)
# What version 2 adds, and what a version 1 file stands for.
ADDED = {"periodic": lambda n: np.zeros(2, bool), "engine/image": lambda n: np.zeros((n, 2), np.int64)}


def state_arrays(simulation):
    """Everything `save` writes, by name."""
    st = simulation._st
    params = st.params[0]
    counters = {name: int(st.counts[0][name]) for name in COUNTERS}
    arrays = {
        "format": np.array(FORMAT),
        "version": np.array(VERSION),
        "positions": simulation.positions,
        "velocities": simulation.velocities,
        "radii": simulation.radii,
        "masses": simulation.masses,
        "species": simulation.species,
        "box": np.array(simulation.box),
        "periodic": np.array(simulation.periodic),
        "restitution": np.array(simulation.restitution),
        "tc": np.array(simulation.tc),
        "time": np.array(simulation.time),
        "initial_kinetic_energy": np.array(simulation.initial_kinetic_energy),
        "stop_reason": np.array("" if simulation.stop_reason is None else simulation.stop_reason.value),
        "counters": np.array(list(counters.values())),
        "counter_names": np.array(list(counters)),
        "engine_settings": np.array(
            [
                params["cell_width"],
                params["cell_height"],
                params["ncx"],
                params["ncy"],
                params["sort_interval"],
                params["lookahead"],
            ],
            dtype=float,
        ),
        "engine_setting_names": np.array(["cell_width", "cell_height", "ncx", "ncy", "sort_interval", "lookahead"]),
    }
    engine = {
        "pair": st.disc.view(PAIR),
        "last_collision": st.last_collision,
        "head": st.head,
        "ident": st.ident,
        "image": st.image,
        "params": st.params,
        "counts": st.counts,
        "clock": st.clock,
    }
    arrays.update({f"engine/{name}": np.ascontiguousarray(values) for name, values in engine.items()})
    return arrays


def save(simulation, path, species_names=None):
    """Write `simulation`'s state to `path`, whole or not at all (written
    beside it and renamed into place); `species_names` ({label: name}), if
    given, goes with it for whoever reads the file (loading ignores it)."""
    path = Path(path)
    arrays = state_arrays(simulation)
    if species_names:
        arrays["species_labels"] = np.array(list(species_names), dtype=np.int64)
        arrays["species_names"] = np.array([str(name) for name in species_names.values()])
    # Created as open() would create the file, with the usual permissions (mkstemp's are the owner's alone).
    name = path.parent / f"{path.stem}.partial-{secrets.token_hex(6)}.npz"
    fd = os.open(name, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
    try:
        with os.fdopen(fd, "wb") as f:
            np.savez(f, **arrays)
        os.replace(name, path)
    except BaseException:
        name.unlink(missing_ok=True)
        raise


class Refused(ValueError):
    """A file that is no state this version can continue; the message says why."""


def species_names(path):
    """{label: name} saved with a state file, or {} if it has none."""
    with np.load(path, allow_pickle=False) as data:
        if "species_labels" not in data.files or "species_names" not in data.files:
            return {}
        return dict(zip(data["species_labels"].tolist(), data["species_names"].tolist()))


def read(path):
    """The arrays of a state file, checked: {name: array}, or Refused."""
    path = Path(path)
    try:
        if not zipfile.is_zipfile(path):  # np.load would take it for a pickle, and say so
            raise Refused(f"{path} cannot be read as a state: it is no .npz file (truncated or damaged?)")
        with np.load(path, allow_pickle=False) as data:
            names = set(data.files)
            if "format" not in names or str(data["format"]) != FORMAT:
                raise Refused(f"{path} is no gasviz simulation state (no format {FORMAT!r} in it)")
            version = int(data["version"]) if "version" in names else None
            if version not in READS:
                raise Refused(
                    f"{path} is a state of format version {version}; this gasviz reads versions "
                    f"{', '.join(map(str, READS))}"
                )
            wanted = [*READABLE, "counter_names", "engine_setting_names", *(f"engine/{n}" for n in ENGINE_ARRAYS)]
            if version >= 2:
                wanted += list(ADDED)
            missing = [name for name in wanted if name not in names]
            if missing:
                raise Refused(f"{path} lacks {', '.join(missing)}")
            arrays = {name: data[name] for name in wanted}
            for name, default in ADDED.items():
                arrays.setdefault(name, default(len(arrays["engine/pair"])))
            if version < 3 and arrays["engine/params"].dtype == PARAMS_2:
                arrays["engine/params"] = _with_new_fields(arrays["engine/params"])
    except Refused:
        raise
    except (OSError, EOFError, ValueError, zipfile.BadZipFile) as error:
        raise Refused(f"{path} cannot be read as a state (truncated or damaged?): {error}") from None
    check(arrays, path)
    return arrays


def _with_new_fields(params):
    """Parameters of an older version in today's record: no gravity, no driven walls."""
    record = np.zeros(params.shape, PARAMS)
    for name in PARAMS_2.names:
        record[name] = params[name]
    return record


def check(arrays, path):
    """Refused unless every array has its shape and type and the engine's
    records agree with the readable copies."""

    def refuse(what):
        raise Refused(f"{path}: {what}")

    for name, dtype in ENGINE_ARRAYS.items():
        if arrays[f"engine/{name}"].dtype != dtype:
            refuse(f"engine/{name} has records of another layout (saved by another version of the engine)")
    pair = arrays["engine/pair"]
    n = len(pair)
    params = arrays["engine/params"]
    if params.shape != (1,) or arrays["engine/counts"].shape != (1,) or arrays["engine/clock"].shape != (1,):
        refuse("engine/params, engine/counts and engine/clock must hold one record each")
    ncx, ncy = int(params[0]["ncx"]), int(params[0]["ncy"])
    shapes = {
        "positions": (n, 2),
        "velocities": (n, 2),
        "radii": (n,),
        "masses": (n,),
        "species": (n,),
        "engine/last_collision": (n,),
        "engine/ident": (n,),
        "engine/image": (n, 2),
        "engine/head": (ncx * ncy,),
        "box": (2,),
        "restitution": (2,),
        "periodic": (2,),
    }
    for name, shape in shapes.items():
        if arrays[name].shape != shape:
            refuse(f"{name} has shape {arrays[name].shape}, where {n} discs and {ncx} x {ncy} cells need {shape}")
    disc, event = pair.view(DISC_IN_PAIR), pair.view(EVENT_IN_PAIR)  # viewed as a live state's are
    ident = arrays["engine/ident"]
    if not np.array_equal(np.sort(ident), np.arange(n)):
        refuse("engine/ident is not an ordering of the discs")
    clock = arrays["engine/clock"][0]
    if arrays["periodic"].dtype != bool or arrays["engine/image"].dtype != np.int64:
        refuse("periodic must be two flags and engine/image whole numbers")
    _check_physics(params[0], tuple(bool(flag) for flag in arrays["periodic"]), refuse)
    periods = boundary.periods((params[0]["lx"], params[0]["ly"]), arrays["periodic"])
    gravity, _, _ = physics.kinds(params[0])
    # Read back as Simulation reads its state: equal bit for bit to what it saved.
    positions, velocities = discs_at(disc, params, ident, clock["now"], periods, gravity)
    agree = {
        "positions": positions,
        "velocities": velocities,
        "radii": caller_order(disc["r"], ident),
        "masses": caller_order(event["m"], ident),
        "box": np.array([params[0]["lx"], params[0]["ly"]]),
        "restitution": np.array([params[0]["xi"], params[0]["xi_wall"]]),
        "tc": params[0]["tc"],
        "time": clock["base"] + clock["now"],
    }
    for name, values in agree.items():
        if not np.array_equal(arrays[name], values):
            refuse(f"{name} disagrees with the engine's records")
    if not np.all(np.isfinite(arrays["positions"])) or not np.all(np.isfinite(arrays["velocities"])):
        refuse("positions and velocities must be finite")
    _check_cells(disc, event, arrays["engine/head"], ncx, ncy, refuse)
    counts = arrays["engine/counts"][0]
    stored = dict(zip(arrays["counter_names"].tolist(), arrays["counters"].tolist()))
    if any(stored.get(name) != int(counts[name]) for name in COUNTERS):
        refuse("counters disagree with the engine's records")
    kind, partner = event["kind"], event["partner"]
    if np.any((kind == EV_PAIR) & ((partner < 0) | (partner >= n))):
        refuse("a pair event names a disc that is not there")


def _check_physics(params, periodic, refuse):
    """The laws' numbers as Simulation would take them: the restitutions, t_c, and gravity and the driven
    walls as sim.physics.settings checks them (they have no readable copy to agree with)."""
    try:
        inputs.check_fraction(params["xi"], "restitution")
        inputs.check_fraction(params["xi_wall"], "wall_restitution")
        inputs.check_tc(params["tc"])
        kT = params["wall_kT"]
        if not np.all(np.isfinite(kT) & (kT >= 0.0)):
            raise ValueError(f"the walls' temperatures must be finite and not below 0, got {kT.tolist()}")
        if not math.isfinite(params["floor_phase"]):
            raise ValueError(f"the floor's phase must be finite, got {params['floor_phase']!r}")
        vibrating = params["floor_amplitude"] != 0.0 or params["floor_omega"] != 0.0
        physics.settings(
            (params["gx"], params["gy"]) if params["gx"] != 0.0 or params["gy"] != 0.0 else None,
            {name: kT[wall] for name, wall in physics.WALLS.items() if kT[wall] > 0.0},
            (params["floor_amplitude"], params["floor_omega"]) if vibrating else None,
            int(params["seed"]),
            periodic,
        )
    except (ValueError, OverflowError) as error:
        refuse(f"engine/params: {error}")


def _check_cells(disc, event, head, ncx, ncy, refuse):
    """Every disc listed exactly once, in the cell its event record names."""
    n = len(disc)
    cell, nxt = event["cell"], disc["next"]
    if np.any((cell < 0) | (cell >= ncx * ncy)) or np.any(cell != event["cy"].astype(np.int64) * ncx + event["cx"]):
        refuse("a disc's cell is outside the grid or disagrees with its column and row")
    if np.any((head < -1) | (head >= n)) or np.any((nxt < -1) | (nxt >= n)):
        refuse("a cell list points at a disc that is not there")
    seen = np.zeros(n, np.int64)
    cells = np.flatnonzero(head >= 0)
    current = head[cells].astype(np.int64)
    for _ in range(n + 1):
        if not len(current):
            break
        if np.any(cell[current] != cells):
            refuse("a disc is listed in a cell other than its own")
        np.add.at(seen, current, 1)
        if seen[current].max() > 1:
            refuse("a cell list runs in a circle")
        following = nxt[current]
        keep = following >= 0
        cells, current = cells[keep], following[keep]
    if np.any(seen != 1):
        refuse(f"{int(np.sum(seen == 0))} disc(s) are listed in no cell")


def restore(arrays):
    """The engine's state from checked arrays (see `read`)."""
    pair = arrays["engine/pair"]
    n = len(pair)
    st = allocate(n, len(arrays["engine/head"]))
    st.disc.view(PAIR)[:] = pair
    for name in ("last_collision", "head", "ident", "image", "params", "counts", "clock"):
        getattr(st, name)[:] = arrays[f"engine/{name}"]
    st.counts[0]["logged"] = 0
    queue_build(st.tree_t, st.tree_i, st.tree_off, np.minimum(st.event["t"], st.event["t_cross"]))
    return st
