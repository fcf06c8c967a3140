"""The scene file's format: every table's keys (`KEYS`, the one source of
docs/scenes.md), and each table read and checked against them. A fault is a
SceneFileError of one line that names the file, the table (and the group) and
the key, and the value found."""

import json
import math
import tomllib
from typing import NamedTuple

import numpy as np

from . import checks
from .base import BOX_EVERY, COLLISIONS, COLOR, FIELDS
from .gas import TC_FRACTION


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
    "session stop": {
        "frame": Key("seed", None, "", "the frame the run was stopped at (its index: the first frame is 0)"),
        "run": Key(
            "text",
            None,
            "",
            said="the scene's one run",
            help="in a scene of several runs, the one it was stopped in (by its name: xi_0.9); those after "
            "it never ran",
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


def braced(text):
    """`text` as literal text in a ParameterError's template."""
    return str(text).replace("{", "{{").replace("}", "}}")
