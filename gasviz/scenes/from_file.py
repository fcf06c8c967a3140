"""A scene described in a TOML file: a box, groups of discs (each a species),
the physics, the stop rule and the frames. `gasviz run SCENE.toml` runs one;
docs/scenes.md describes the format, and `KEYS` below is its one source.

Reading checks the whole file before anything is built: every key known,
every value of its type and range, the groups' discs inside the box and on
no other disc. A fault is a SceneFileError of one line that names the file,
the table (and the group) and the key, and the value found.
"""

import copy
import hashlib
import json
import math
import re
import tomllib
from pathlib import Path
from typing import NamedTuple

import numpy as np

from . import checks
from .base import BOX_EVERY, COLLISIONS, COLOR, FIELDS, SEED, FPS, Scene
from .gas import FRAME_COUNT, TC_FRACTION, collision_rate, default_contact_time
from .parameters import Parameter


class SceneFileError(checks.ParameterError):
    """A scene file that cannot run, in one line: where, which key, what value, what is wrong."""

    def __init__(self, message):
        super().__init__(braced(message))


class Key(NamedTuple):
    """One key of a table. kind: "positive", "non-negative", "fraction" (0 to 1), "count" (a whole number
    from 1), "seed" (from 0), "text", "choice:<a>|<b>", "pair" ([a, b] of positive numbers), "vector" ([a, b]),
    "region" ([x0, y0, x1, y1]), "points" ([[x, y], ...]), "indexes" ([k, ...], whole numbers from 0), "flag"
    or "flags" (one for both axes, or [x, y]), "table:<name>" (a table of KEYS[name]'s keys).
    default: its value when left out (None: none, or one derived, which `said` describes)."""

    kind: str
    default: object
    unit: str
    help: str
    said: str = ""


WALLS = ("left", "right", "bottom", "top")  # as sim.physics names them (not imported: --help should not wait for Numba)

KEYS = {
    "": {
        "name": Key(
            "text",
            None,
            "",
            said="the file's name without .toml",
            help="the scene's name: in the summary and the default recording's name",
        ),
        "seed": Key("seed", 0, "", "random seed of placement and velocities (--seed overrides it)"),
        "initial_state": Key(
            "text",
            None,
            "",
            "a state saved with --final-state (a path, relative to this file) to "
            "start from instead of groups, with its species' names",
        ),
    },
    "box": {
        "size": Key("pair", [1.0, 1.0], "length", "the box's sides [Lx, Ly]"),
        "periodic": Key(
            "flags",
            [False, False],
            "",
            "true for a periodic box (no walls: discs wrap across each "
            "side and meet across it), or one flag per axis, [x, y]: [true, false] is periodic in x with "
            "walls at y = 0 and Ly; false: walls all round",
        ),
    },
    "group": {
        "name": Key("text", None, "", "the group's name: its species in the recording, the report and the summary"),
        "n": Key("count", None, "", "number of discs (may be left out with positions: their number)"),
        "radius": Key("positive", None, "length", "disc radius"),
        "mass": Key("positive", 1.0, "mass", "disc mass"),
        "positions": Key("points", None, "length", "explicit centres [[x, y], ...], instead of region and placement"),
        "region": Key(
            "region", None, "length", said="the whole box", help="where the discs are placed: [x0, y0, x1, y1]"
        ),
        "placement": Key(
            "choice:random|lattice",
            "random",
            "",
            "random: random sequential addition (up to a "
            "packing of 0.54 of the region); lattice: a triangular lattice with random gaps (up to "
            "0.85)",
        ),
        "velocity": Key("vector", [0.0, 0.0], "length / time", "every disc's velocity [vx, vy]"),
        "speed": Key("non-negative", None, "length / time", "instead of velocity: this speed, in random directions"),
        "temperature": Key(
            "non-negative",
            None,
            "energy",
            "instead of velocity: Maxwell-Boltzmann velocities at this kT (each component normal, variance kT / m)",
        ),
    },
    "physics": {
        "restitution": Key("fraction", 1.0, "", "restitution coefficient of pair collisions"),
        "wall_restitution": Key(
            "fraction", None, "", said="restitution", help="restitution coefficient of wall collisions"
        ),
        "tc": Key(
            "non-negative",
            None,
            "time",
            "TC-model contact duration: a disc's collision within tc of its last one is elastic (0: off)",
            said=f"0 where every collision is elastic, else {TC_FRACTION:g} of the mean "
            "free time of a disc as fast as the fastest group's (in the box's mean density)",
        ),
        "gravity": Key(
            "vector",
            [0.0, 0.0],
            "length / time^2",
            "uniform gravity [gx, gy]: [0, -1] pulls towards the floor (y = 0); none along a periodic axis",
        ),
    },
    "walls": {
        name: Key(
            "table:wall",
            None,
            "",
            said="a plain wall",
            help=f"what drives the {name} wall: {{temperature}}" + (" or {vibration}" if name == "bottom" else ""),
        )
        for name in WALLS
    },
    "wall": {
        "temperature": Key(
            "positive",
            None,
            "energy",
            said="not thermal",
            help="a thermal wall at this kT: a disc "
            "leaves it with a velocity drawn from the flux-weighted Maxwell law at kT",
        ),
        "vibration": Key(
            "table:vibration",
            None,
            "",
            said="at rest",
            help="{amplitude, frequency}: the floor moves "
            "as y = amplitude sin(2 pi frequency t) (the floor alone, and under gravity towards it)",
        ),
    },
    "vibration": {
        "amplitude": Key("positive", None, "length", "how far the floor moves up and down"),
        "frequency": Key("positive", None, "1 / time", "cycles per unit of time"),
    },
    "stop": {
        "until_time": Key("positive", None, "time", "stop at this simulated time (counted from the first run's start)"),
        "collisions_per_disc": Key(
            "positive",
            None,
            "collisions",
            "stop at this many pair collisions per disc (2 x pairs / N, counted from the first run's start)",
        ),
        "energy_fraction": Key(
            "fraction", None, "", "stop when this fraction of the first run's initial kinetic energy is left"
        ),
        "max_events": Key("count", None, "events", "stop after this many events of any kind"),
    },
    "record": {
        "fps": Key(
            "positive",
            None,
            "1 / time",
            said="`frames` frames spread over the run",
            help="frames per unit of simulated time",
        ),
        "frames": Key("count", 100, "", "frames over the run, where fps is not given"),
        "box_every": Key("count", 1, "frames", BOX_EVERY.help),
        "color": Key("choice:species|speed|displacement", "species", "", COLOR.help),
        "fields": Key("flag", False, "", FIELDS.help),
        "collisions": Key("flag", True, "", COLLISIONS.help),
        "maxwell": Key(
            "flag",
            True,
            "",
            "draw each species' speed histogram beside the Maxwell-Boltzmann law at its own temperature",
        ),
    },
    "change": {
        "at": Key(
            "non-negative",
            None,
            "time",
            "when: the change takes effect at the first frame at or after this "
            "simulated time (a live session's changes are at frames)",
        ),
        "restitution": Key("fraction", None, "", "the pair collisions' restitution from then on"),
        "wall_restitution": Key("fraction", None, "", "the walls' restitution from then on"),
        "tc": Key("non-negative", None, "time", "the TC model's contact duration from then on"),
        "heat": Key(
            "table:heat", None, "", "{factor, group}: every disc's kinetic energy (or the group's) times factor"
        ),
        "kick": Key("table:kick", None, "", "{disc, factor}: one disc's velocity times factor"),
        "add": Key(
            "table:group",
            None,
            "",
            "new discs, described as a [[group]] is (a group's name, new or "
            "one the scene has, and its discs), placed clear of every disc there; numbered after them",
        ),
        "remove": Key(
            "table:remove",
            None,
            "",
            "{discs} or {group}: discs taken out; the others are numbered again from 0, in their order",
        ),
    },
    "heat": {
        "factor": Key(
            "non-negative", None, "", "what the kinetic energies are multiplied by (their speeds by its square root)"
        ),
        "group": Key("text", None, "", said="every disc", help="the group (species) heated"),
    },
    "kick": {
        "disc": Key("seed", None, "", "the disc, by its number (groups in order, from 0)"),
        "factor": Key("non-negative", None, "", "what its velocity is multiplied by"),
    },
    "remove": {
        "discs": Key("indexes", None, "", said="those of group", help="the discs, by their numbers now"),
        "group": Key("text", None, "", said="the discs listed", help="every disc of this group (species)"),
    },
}
STOPS = tuple(KEYS["stop"])
CHANGES = tuple(k for k in KEYS["change"] if k != "at")


def key_rows(table):
    """The Markdown rows documenting `table`'s keys (docs/scenes.md holds them as written here)."""
    rows = []
    for key, spec in KEYS[table].items():
        default = spec.said or ("none" if spec.default is None else f"`{shown(spec.default)}`")
        rows.append(f"| `{key}` | {spec.unit or '-'} | {default} | {spec.help} |")
    return rows


VELOCITIES = ("velocity", "speed", "temperature")


def shown(value):
    """A value as the file spells it (true, "text", [1.0, 2.0])."""
    try:
        return json.dumps(value)
    except (TypeError, ValueError):
        return repr(value)


def table_name(table, group=None):
    if table == "group":
        return f'group "{group}"' if group else "group"
    return f"[{table}]" if table else "the top level"


def checked(value, kind, path, where, key):
    """`value` if it is of `kind` (see KEYS), as Python numbers; else SceneFileError."""

    def wrong(what):
        raise SceneFileError(f"{path}: {where}: {key} = {shown(value)}: {what}")

    def number(v):
        return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)

    if kind in ("positive", "non-negative", "fraction"):
        if not number(value):
            wrong("must be a finite number")
        if kind == "positive" and not value > 0:
            wrong("must be positive")
        if kind == "non-negative" and not value >= 0:
            wrong("must be 0 or more")
        if kind == "fraction" and not 0 <= value <= 1:
            wrong("must be from 0 to 1")
        return float(value)
    if kind in ("count", "seed"):
        if isinstance(value, bool) or not isinstance(value, int) or value < (0 if kind == "seed" else 1):
            wrong("must be a whole number " + ("of 0 or more" if kind == "seed" else "of 1 or more"))
        if value > checks.MOST_DISCS and kind == "count" and key == "n":
            wrong(f"at most {checks.MOST_DISCS:,} discs")
        return value
    if kind == "text":
        if not isinstance(value, str) or not value:
            wrong("must be a non-empty string")
        return value
    if kind.startswith("choice:"):
        choices = kind.split(":")[1].split("|")
        if value not in choices:
            wrong(f"must be one of {', '.join(repr(c) for c in choices)}")
        return value
    if kind == "flag":
        if not isinstance(value, bool):
            wrong("must be true or false")
        return value
    if kind == "flags":
        if isinstance(value, bool):
            return [value, value]
        if not isinstance(value, list) or len(value) != 2 or not all(isinstance(v, bool) for v in value):
            wrong("must be true, false, or [x, y] of true and false")
        return list(value)
    if kind in ("pair", "vector", "region"):
        size = 4 if kind == "region" else 2
        if not isinstance(value, list) or len(value) != size or not all(number(v) for v in value):
            wrong(f"must be a list of {size} finite numbers")
        if kind == "pair" and not all(v > 0 for v in value):
            wrong("must be positive")
        if kind == "region" and not (value[0] < value[2] and value[1] < value[3]):
            wrong("must be [x0, y0, x1, y1] with x0 < x1 and y0 < y1")
        return [float(v) for v in value]
    if kind == "indexes":
        if (
            not isinstance(value, list)
            or not value
            or not all(isinstance(v, int) and not isinstance(v, bool) and v >= 0 for v in value)
        ):
            wrong("must be a non-empty list of whole numbers of 0 or more")
        if len(set(value)) != len(value):
            wrong("lists a disc more than once")
        return list(value)
    if kind.startswith("table:"):
        sub = kind.split(":")[1]
        if not isinstance(value, dict):
            wrong(f"must be a table {{{', '.join(KEYS[sub])}}}")
        if sub == "group":
            return group_of(value, 0, path, where=f"{where}: {key}")
        got = table(value, sub, path, where=f"{where}: {key}")
        if sub == "remove" and (got["discs"] is None) == (got["group"] is None):
            wrong("give discs or group (one of them)")
        missing = [k for k, spec in KEYS[sub].items() if got[k] is None and spec.default is None and not spec.said]
        if missing:
            wrong(f"give {' and '.join(missing)}")
        return got
    # points
    if (
        not isinstance(value, list)
        or not value
        or not all(isinstance(p, list) and len(p) == 2 and all(number(v) for v in p) for p in value)
    ):
        wrong("must be a non-empty list of [x, y] pairs of finite numbers")
    return np.array(value, dtype=float)


def table(raw, name, path, group=None, where=None):
    """The keys of one table, checked, with the defaults of those left out (None: none)."""
    where = where or table_name(name, group)
    if not isinstance(raw, dict):
        raise SceneFileError(f"{path}: {where} must be a table, got {raw!r}")
    known = KEYS[name]
    for key in raw:
        if key not in known:
            raise SceneFileError(f"{path}: {where}: unknown key {key!r}; the keys are {', '.join(known)}")
    return {
        key: checked(raw[key], spec.kind, path, where, key) if key in raw else spec.default
        for key, spec in known.items()
    }


def driven_walls(scene, path):
    """The Simulation's keywords for the file's gravity and walls (gravity, wall_temperature,
    floor_vibration), checked together with its box, or SceneFileError naming what is wrong."""
    from sim import physics

    walls = scene["walls"]
    for name, wall in walls.items():
        if wall is None:
            continue
        if (wall["temperature"] is None) == (wall["vibration"] is None):
            raise SceneFileError(f"{path}: [walls] {name}: give temperature or vibration (one of them)")
        if wall["vibration"] is not None and name != "bottom":
            raise SceneFileError(f"{path}: [walls] {name}: vibration: only the floor (bottom) vibrates")
    gravity = scene["physics"]["gravity"]
    floor = walls["bottom"]["vibration"] if walls["bottom"] else None
    driven = {
        "gravity": tuple(gravity) if any(gravity) else None,
        "wall_temperature": {
            name: wall["temperature"]
            for name, wall in walls.items()
            if wall is not None and wall["temperature"] is not None
        }
        or None,
        "floor_vibration": (floor["amplitude"], 2.0 * math.pi * floor["frequency"]) if floor else None,
    }
    try:
        physics.settings(**driven, seed=0, periodic=tuple(scene["box"]["periodic"]))
    except ValueError as error:
        raise SceneFileError(f"{path}: [physics] gravity, [walls]: {error}") from None
    if driven["gravity"] is not None and scene["stop"]["energy_fraction"] is not None:
        raise SceneFileError(
            f"{path}: [stop] energy_fraction stops at a fraction of the kinetic energy, which "
            f"[physics] gravity trades with height: give until_time, collisions_per_disc or "
            f"max_events"
        )
    return driven


def load_toml(path):
    """The TOML file at `path` as a dict, or a SceneFileError saying why not."""
    try:
        return tomllib.loads(path.read_text())
    except OSError as error:
        raise SceneFileError(f"{path}: cannot be read: {error.strerror or error}") from None
    except UnicodeDecodeError as error:
        raise SceneFileError(f"{path}: is not text: {error}") from None
    except tomllib.TOMLDecodeError as error:
        raise SceneFileError(f"{path}: is not valid TOML: {error}") from None


def read(path):
    """The scene described in `path`, checked: a dict of its tables ('groups': a list), or SceneFileError."""
    path = Path(path)
    raw = load_toml(path)
    tables = set(KEYS) - {"", "heat", "kick", "remove", "wall", "vibration"}
    top = {key: value for key, value in raw.items() if key not in tables}
    scene = table(top, "", path)
    scene["name"] = scene["name"] or path.stem
    for name in ("box", "physics", "walls", "stop", "record"):
        scene[name] = table(raw.get(name, {}), name, path)
    scene["driven"] = driven_walls(scene, path)
    groups = raw.get("group", [])
    if not isinstance(groups, list):
        raise SceneFileError(f"{path}: group must be an array of tables ([[group]]), got {groups!r}")
    scene["groups"] = [group_of(g, k, path) for k, g in enumerate(groups)]
    scene["changes"] = changes_of(raw.get("change", []), path)
    names = [g["name"] for g in scene["groups"]]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise SceneFileError(f"{path}: group names must differ; {', '.join(twice)} is used more than once")
    if scene["initial_state"] is not None:
        state = (path.parent / scene["initial_state"]).resolve()
        if not state.is_file():
            raise SceneFileError(
                f"{path}: initial_state = {shown(scene['initial_state'])}: "
                + (f"{state} is a directory" if state.is_dir() else f"{state} does not exist")
            )
        if scene["groups"]:
            raise SceneFileError(
                f"{path}: initial_state = {scene['initial_state']!r} starts from a saved state: "
                f"leave out the groups (or initial_state)"
            )
        if any(raw.get(name) for name in ("box", "physics", "walls")):
            raise SceneFileError(
                f"{path}: initial_state = {scene['initial_state']!r} brings its own box and "
                f"physics: leave out [box], [physics] and [walls]"
            )
        scene["state_file"] = str(state)
    elif not scene["groups"]:
        raise SceneFileError(f"{path}: no discs: give at least one [[group]], or initial_state")
    return scene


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


def session_of(path, raw):
    """A session file: a built-in scene (top-level `scene`), its [parameters] by their names (those of its
    options with _ for -) and its [[change]] tables, checked: (the scene's class, parameters, changes)."""
    from . import SCENES

    other = sorted(set(raw) - {"scene", "parameters", "change"})
    if other:
        raise SceneFileError(
            f"{path}: a session file holds scene, [parameters] and [[change]] alone, not {', '.join(other)}"
        )
    name = raw["scene"]
    if name not in SCENES:
        raise SceneFileError(f"{path}: scene = {shown(name)}: the built-in scenes are {', '.join(SCENES)}")
    cls = SCENES[name]
    parameters = raw.get("parameters", {})
    if not isinstance(parameters, dict):
        raise SceneFileError(f"{path}: [parameters] must be a table, got {parameters!r}")
    known = [p.name for p in cls.PARAMETERS]
    for key in parameters:
        if key not in known:
            raise SceneFileError(f"{path}: [parameters]: unknown key {key!r}; {name}'s are {', '.join(known)}")
    return cls, parameters, changes_of(raw.get("change", []), path)


def default_tc(scene):
    """t_c where a file gives none: 0 where every collision is elastic, else TC_FRACTION of the mean free
    time of a disc at the fastest group's mean speed in the box's mean density (a bed at rest struck by a
    projectile: the projectile's; 1.8e-7 for the study's crater, whose scene measured 1e-7 to 1e-6 to give
    the same crater within 2 %)."""
    physics, groups = scene["physics"], scene["groups"]
    if not groups or (physics["restitution"] == 1 and physics["wall_restitution"] == 1):
        return 0.0
    n = sum(g["n"] for g in groups)
    density = n / math.prod(scene["box"]["size"])
    radius = sum(g["n"] * g["radius"] for g in groups) / n
    return default_contact_time(density, radius, max(mean_speed(g) for g in groups))


def group_of(raw, k, path, where=None):
    """A [[group]] table (the k-th), checked; `where` names it in messages instead (a change's add)."""
    name = raw.get("name") if isinstance(raw, dict) else None
    label = name if isinstance(name, str) and name else f"number {k + 1}"
    where = where or table_name("group", label)
    group = table(raw, "group", path, label, where=where)
    if group["name"] is None:
        raise SceneFileError(f"{path}: {where}: give it a name")
    if group["radius"] is None:
        raise SceneFileError(f"{path}: {where}: give its radius")
    given = [key for key in VELOCITIES if key in raw]
    if len(given) > 1:
        raise SceneFileError(f"{path}: {where}: give one of {', '.join(VELOCITIES)}, not {' and '.join(given)}")
    group["velocities"] = given[0] if given else "velocity"
    if group["positions"] is not None:
        for key in ("region", "placement"):
            if key in raw:
                raise SceneFileError(f"{path}: {where}: positions are explicit: leave out {key}")
        count = len(group["positions"])
        if group["n"] is not None and group["n"] != count:
            raise SceneFileError(f"{path}: {where}: n = {group['n']} but positions lists {count}")
        group["n"] = count
    elif group["n"] is None:
        raise SceneFileError(f"{path}: {where}: give n (or positions)")
    return group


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


# The command line's options for a scene file: each overrides the file.
def options():
    """The parameters `gasviz run` takes, each defaulting to the file's value."""
    from_file = "(default: the file's)"
    stops = [
        Parameter(
            key,
            None,
            f"{help} {from_file}; one given replaces the file's [stop]",
            unit=unit,
            kind="count" if kind == "count" else "number",
            optional=True,
            low=1 if kind == "count" else 0.0,
            high=1.0 if kind == "fraction" else math.inf,
            low_included=kind == "fraction",
        )
        for key, (kind, _, unit, help, _) in KEYS["stop"].items()
    ]
    return (
        SEED.but(default=None, optional=True, help=f"{SEED.help} {from_file}"),
        FPS.but(
            optional=True,
            help="frames per unit of simulated time (default: the file's; without one, "
            "--frames frames spread over the run)",
        ),
        FRAME_COUNT.but(default=None, optional=True, help=f"frames over the run, where --fps is not given {from_file}"),
        *stops,
        *(
            p.but(default=None, optional=True, help=f"{p.help} {from_file}")
            for p in (BOX_EVERY, COLOR, FIELDS, COLLISIONS)
        ),
    )


def group_parameters(description):
    """The physics of a file's discs as parameters, each defaulting to the file's
    value: for each group its number of discs (where positions do not fix it),
    radius, mass, and temperature or speed (named <group>_<key>, the group's
    name made a Python name: gas_radius), and the [physics] table's keys. What
    the notebook's controls change; `gasviz run` runs them as the file gives
    them. Returns (parameter, (group index, key)) pairs, "physics" for the
    index of the physics'. A file that starts from a saved state has none:
    the state brings its own."""
    if description["initial_state"] is not None:
        return []
    out, used = [], set()
    for k, g in enumerate(description["groups"]):
        name = re.sub(r"\W", "_", g["name"]).lower()
        name = name if name and not name[0].isdigit() and name not in used else f"group{k + 1}_{name}"
        used.add(name)
        about = f"group {g['name']!r}: "
        keys = (
            (["n"] if g["positions"] is None else [])
            + ["radius", "mass"]
            + ([g["velocities"]] if g["velocities"] in ("speed", "temperature") else [])
        )
        for key in keys:
            spec = KEYS["group"][key]
            limits = {
                "n": dict(kind="count", low=1, high=checks.MOST_DISCS),
                "radius": dict(low=checks.SMALLEST_RADIUS, low_included=True, tested=checks.TESTED_RADII),
                "mass": dict(low=checks.MASSES[0], high=checks.MASSES[1], low_included=True),
            }.get(key, dict(low_included=True))
            words = "number of discs" if key == "n" else spec.help.split(":")[-1].strip()
            out.append((Parameter(f"{name}_{key}", g[key], about + words, unit=spec.unit, **limits), (k, key)))
    physics = description["physics"]
    out.append(
        (
            Parameter(
                "restitution", physics["restitution"], KEYS["physics"]["restitution"].help, high=1.0, low_included=True
            ),
            ("physics", "restitution"),
        )
    )
    out.append(
        (
            Parameter(
                "wall_restitution",
                physics["wall_restitution"],
                KEYS["physics"]["wall_restitution"].help + " (default: the pair collisions')",
                high=1.0,
                low_included=True,
                optional=True,
            ),
            ("physics", "wall_restitution"),
        )
    )
    tc = KEYS["physics"]["tc"]
    out.append(
        (
            Parameter(
                "tc", physics["tc"], f"{tc.help}; default: {tc.said}", unit="time", low_included=True, optional=True
            ),
            ("physics", "tc"),
        )
    )
    return out


def scene_class(path):
    """A Scene class for the file at `path` (read and checked now: SceneFileError),
    whose parameters default to the file's values and may be overridden by name."""
    description = read(path)
    record = description["record"]
    values = {"seed": description["seed"], **description["stop"], **record}
    # The file's values are the defaults; what the file always has (seed, frames) is no longer optional, and
    # the stop rules stay so (one given replaces the file's whole).
    declared = tuple(
        p.but(default=values[p.name], optional=values[p.name] is None or p.name in STOPS) for p in options()
    )
    settings = group_parameters(description)
    # The file's digest: two files of one name are two scenes (and two recording ids).
    digest = hashlib.sha256(Path(path).read_bytes()).hexdigest()[:16]
    return type(
        "FileScene",
        (FileScene,),
        {
            "PARAMETERS": declared + tuple(p for p, _ in settings),
            "settings": {p.name: where for p, where in settings},
            "description": description,
            "path": Path(path),
            "name": description["name"],
            "digest": digest,
        },
    )


class FileScene(Scene):
    """A scene read from a file (see `scene_class`, which makes one class per file)."""

    description = {}
    settings = {}  # parameter name -> (group index or "physics", key): see group_parameters
    path = None
    digest = None
    plots = {}
    temperature = "species"  # each group its own: two gases of different temperatures side by side
    PRESETS = {quality: {} for quality in ("draft", "standard", "precise")}

    @classmethod
    def resolved(cls, quality, given):
        if any(name in given for name in STOPS):  # a stop rule given replaces the file's whole
            given = {**{name: None for name in STOPS}, **given}
        return super().resolved(quality, given)

    def prepare(self):
        stops = {name: getattr(self, name) for name in STOPS if getattr(self, name) is not None}
        if not stops:
            raise checks.ParameterError(
                f"{braced(self.path)}: [stop] is empty: give one of {', '.join('{' + s + '}' for s in STOPS)}", *STOPS
            )
        self.stops = stops
        self.maxwell = self.description["record"]["maxwell"]
        self.effective = self.as_given()
        self.periodic = tuple(self.effective["box"]["periodic"])
        driven = self.description["driven"]
        self.engine_kinds = {
            "periodic": self.periodic,
            "gravity": driven["gravity"] is not None,
            "thermal": bool(driven["wall_temperature"]),
            "vibrating": driven["floor_vibration"] is not None,
        }
        self.changes = self.description["changes"]
        if self.description["initial_state"] is None:
            groups = self.effective["groups"]
            self.species = {k: g["name"] for k, g in enumerate(groups)}
            self.n = sum(g["n"] for g in groups)
            self.tracked = {g["name"]: sum(h["n"] for h in groups[:k]) for k, g in enumerate(groups) if g["n"] == 1}
        else:
            self._load()
        if self.fps is None:
            if set(stops) - {"max_events"} == {"collisions_per_disc"}:
                self.frame_collisions = (stops["collisions_per_disc"] - self.start_collisions) / self.frames
            elif "until_time" in stops:
                self.fps = self.frames / max(stops["until_time"] - self.start_time, 1e-300)
            else:
                raise checks.ParameterError(
                    f"{braced(self.path)}: the stop rule sets no time span for the frames: give {{fps}} ([record] fps)",
                    "fps",
                )
        if self.fps is None:
            self.fps = self.frames / self.expected_duration()
        checks.frames(self.fps * self.expected_duration(), ("fps",))
        from ..changes import check

        check(self.changes, self)

    start_time = 0.0
    start_collisions = 0.0

    def as_given(self):
        """The file's description with the groups' and the physics' parameters as given (see
        group_parameters), and t_c where neither gives one derived (see default_tc)."""
        effective = copy.deepcopy(self.description)
        for name, (k, key) in self.settings.items():
            (effective["physics"] if k == "physics" else effective["groups"][k])[key] = getattr(self, name)
        if effective["physics"]["wall_restitution"] is None:
            effective["physics"]["wall_restitution"] = effective["physics"]["restitution"]
        if effective["physics"]["tc"] is None:
            effective["physics"]["tc"] = default_tc(effective) if self.description["initial_state"] is None else 0.0
        return effective

    def _load(self):
        import sim

        try:  # checked whole now, so that a bad state is refused before anything runs; not kept (build loads it)
            initial = sim.Simulation.load(self.description["state_file"])
        except ValueError as error:
            raise SceneFileError(
                f"{self.path}: initial_state = {shown(self.description['initial_state'])}: {error}"
            ) from None
        named = sim.saving.species_names(self.description["state_file"])
        self.species = {int(s): named.get(int(s), f"species_{s}") for s in np.unique(initial.species)}
        self.n = initial.n
        self.periodic = initial.periodic
        self.engine_kinds = {
            "periodic": self.periodic,
            "gravity": initial.gravity is not None,
            "thermal": bool(initial.wall_temperature),
            "vibrating": initial.floor_vibration is not None,
        }
        self.tracked = {}
        self.start_time, self.start_collisions = initial.time, initial.collisions_per_disc

    def parameters(self):
        return {"file": str(self.path), "file_sha256": self.digest, **super().parameters()}

    def started_from(self):
        """A run from a saved state (its seed unused) is named after the state it continues."""
        state = self.description["initial_state"]
        return f"from {Path(state).name}" if state is not None else super().started_from()

    def origin(self):
        state = self.description["initial_state"]
        return f"from-{Path(state).stem}" if state is not None else super().origin()

    def build(self):
        import sim

        if self.description["initial_state"] is not None:
            return sim.Simulation.load(self.description["state_file"])
        positions, velocities, radii, masses, labels = place(self.effective, self.seed, self.path)
        physics = self.effective["physics"]
        return sim.Simulation(
            positions,
            velocities,
            radii,
            masses,
            box=self.effective["box"]["size"],
            periodic=tuple(self.effective["box"]["periodic"]),
            restitution=physics["restitution"],
            wall_restitution=physics["wall_restitution"],
            tc=physics["tc"],
            species=labels,
            **self.description["driven"],
            seed=self.seed,
        )

    def kernels(self):
        return self.engine_kinds

    @property
    def stop(self):
        return self.stops

    def expected_duration(self):
        """Simulated time the run should take: to until_time, else an estimate by kinetic theory."""
        if "until_time" in self.stops:
            return max(self.stops["until_time"] - self.start_time, 1e-300)
        if "collisions_per_disc" in self.stops and self.description["initial_state"] is None:
            groups = self.effective["groups"]
            area = math.prod(self.effective["box"]["size"])
            radius = sum(g["n"] * g["radius"] for g in groups) / self.n
            speed = sum(g["n"] * mean_speed(g) for g in groups) / self.n
            rate = collision_rate(self.n / area, radius, speed) if speed > 0 else 0.0
            if rate > 0:
                return (self.stops["collisions_per_disc"] - self.start_collisions) / rate
        return self.frames / self.fps if self.fps else 1.0


def braced(text):
    """`text` as literal text in a ParameterError's template."""
    return str(text).replace("{", "{{").replace("}", "}}")


def mean_speed(group):
    """A group's mean speed at the start."""
    if group["velocities"] == "speed":
        return group["speed"]
    if group["velocities"] == "temperature":
        return math.sqrt(math.pi * group["temperature"] / (2 * group["mass"]))
    return math.hypot(*group["velocity"])
