"""Changes to a running scene: a scene file's [[change]] tables, or those of
`--changes FILE.toml`, made at the scene's frames. Each is read and checked
as a table (`changes_of`), checked against the scene before the run starts
(`check`), made with the engine's own change methods (`make`) at the first
frame at or after its time, and reported where it happened."""

import math
from pathlib import Path

import numpy as np

from .checks import ParameterError
from .format import CHANGES, SceneFileError, load_toml, table
from .groups import group_positions, velocities_of


# What a change can set (the others heat, kick, add or remove discs); the recording draws each as a step in its value.
SETTINGS = ("restitution", "wall_restitution", "tc")
RESIZING = ("add", "remove")  # the changes that change the discs there are


def settings(simulation):
    """The SETTINGS' values in `simulation` now, by name."""
    xi, xi_wall = simulation.restitution
    return {"restitution": xi, "wall_restitution": xi_wall, "tc": simulation.tc}


def check(changes, scene):
    """Refuse, before anything runs, a change that names a group `scene` does not have (by then: an add
    brings its group) or a disc beyond its number of discs by then, or a removal the scene cannot take
    (each error names the change: its file and number). After a group's removal the number is known only as the run
    goes: `make` checks the discs named after it."""
    names, n = set(scene.species.values()), scene.n
    for change in changes:
        what, value, where = change["what"], change["value"], change["where"]
        groups = ", ".join(repr(name) for name in sorted(names))
        if what in ("heat", "remove") and value["group"] is not None and value["group"] not in names:
            raise ParameterError(f"{where}: {what}'s group = {value['group']!r}: the groups are {groups}")
        key = {"kick": "disc", "remove": "discs"}.get(what)
        if n is not None and key is not None and value[key] is not None and max(np.atleast_1d(value[key])) >= n:
            raise ParameterError(
                f"{where}: {what}'s {key} = {value[key]}: the discs are numbered from 0 to {n - 1} by then"
            )
        if what == "remove" and scene.no_removal:
            raise ParameterError(f"{where}: the {scene.name} scene takes no remove: {scene.no_removal}")
        if what == "add":
            names.add(value["name"])
            n = n + value["n"] if n is not None else None
        elif what == "remove":
            n = n - len(value["discs"]) if value["discs"] is not None and n is not None else None


def make(change, simulation, species, rng):
    """Make `change` to `simulation` at its current time; returns what it did, as the summary and the
    recording give it: {time, what, from, to}. `species` ({label: name}, the run's) gains the group an
    add brings; `rng` draws an add's placement and velocities."""
    from sim import kinetic_energies  # here: reading a file's changes (the command line's --help) needs no engine

    what, value = change["what"], change["value"]
    if what in SETTINGS:
        before, after = settings(simulation)[what], value
        if what == "tc":
            simulation.set_tc(value)
        elif what == "restitution":
            simulation.set_restitution(value)
        else:
            simulation.set_restitution(simulation.restitution[0], wall=value)
    elif what == "heat":
        discs = np.flatnonzero(np.isin(simulation.species, labels_of(species, value["group"])))

        def energy():
            return float(kinetic_energies(simulation.velocities[discs], simulation.masses[discs]).sum())

        before = energy()
        simulation.set_velocities(simulation.velocities[discs] * math.sqrt(value["factor"]), discs=discs)
        after = energy()
        what = f"heat {value['group'] or 'every disc'}: kinetic energy"
    elif what == "kick":
        disc = in_range([value["disc"]], simulation.n, change)[0]
        before = float(np.hypot(*simulation.velocities[disc]))
        simulation.set_velocities([simulation.velocities[disc] * value["factor"]], discs=[disc])
        after = float(np.hypot(*simulation.velocities[disc]))
        what = f"kick disc {disc}: speed"
    elif what == "add":
        before, after = add(value, simulation, species, rng, change["where"]), simulation.n
        what, numbers = f"add {value['name']}: discs", list(range(before, after))
    else:  # remove
        discs = (
            in_range(value["discs"], simulation.n, change)
            if value["discs"] is not None
            else np.flatnonzero(np.isin(simulation.species, labels_of(species, value["group"])))
        )
        before, numbers = simulation.n, sorted(int(k) for k in discs)
        simulation.remove_discs(discs)
        after = simulation.n
        what = f"remove {value['group'] or 'discs ' + ', '.join(map(str, value['discs']))}: discs"
    entry = {"time": simulation.time, "what": what, "from": before, "to": after}
    if change["what"] in RESIZING:
        entry["discs"] = numbers  # those added (numbered after the others), or those removed (numbered before)
    return entry


def labels_of(species, group):
    """The species labels of `group` (a name in `species`; None: every species)."""
    return [s for s, name in species.items() if group in (None, name)]


def in_range(discs, n, change):
    """`discs`, where each is below `n` (the discs now), else a ParameterError naming the change."""
    if max(discs) >= n:
        raise ParameterError(f"{change['where']}: disc {max(discs)}: the discs are numbered from 0 to {n - 1} now")
    return discs


def add(group, simulation, species, rng, where):
    """Add a group-like table's discs to `simulation` (see make); returns the number of discs before."""
    label = next((s for s, name in species.items() if name == group["name"]), max(species, default=-1) + 1)
    n = group["n"]
    positions = group_positions(
        group, (simulation.positions, simulation.radii), simulation.box, simulation.periodic, rng, where, "add"
    )
    before = simulation.n
    simulation.add_discs(
        positions,
        velocities_of(group, rng),
        np.full(n, group["radius"]),
        np.full(n, group["mass"]),
        species=np.full(n, label),
    )
    species[label] = group["name"]
    return before


def changes_of(raw, path):
    """The [[change]] tables of a file, checked, in order of their times: each a dict with `at` and
    one change (see KEYS["change"])."""
    if not isinstance(raw, list):
        raise SceneFileError(f"{path}: change must be an array of tables ([[change]]), got {raw!r}")
    out = []
    for k, entry in enumerate(raw):
        where = f"change number {k + 1}"
        change = table(entry, "change", path, where=where)
        if change["at"] is None:
            raise SceneFileError(f"{path}: {where}: give its time, at")
        given = [key for key in CHANGES if change[key] is not None]
        if len(given) != 1:
            raise SceneFileError(
                f"{path}: {where}: give one of {', '.join(CHANGES)}" + (f", not {' and '.join(given)}" if given else "")
            )
        # `given`: the change as written (a session file writes it back so).
        out.append(
            {
                "at": change["at"],
                "what": given[0],
                "value": change[given[0]],
                "given": entry[given[0]],
                "where": f"{path}: {where}",
            }
        )
    return sorted(out, key=lambda c: c["at"])


def read_changes(path):
    """A file of [[change]] tables alone (gasviz <scene> --changes FILE.toml), checked."""
    path = Path(path)
    raw = load_toml(path)
    other = sorted(set(raw) - {"change"})
    if other:
        raise SceneFileError(f"{path}: a changes file holds [[change]] tables alone, not {', '.join(other)}")
    return changes_of(raw.get("change", []), path)
