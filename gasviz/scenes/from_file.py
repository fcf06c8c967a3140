"""A scene described in a TOML file: a box, groups of discs (each a species),
the physics, the stop rule and the frames. `gasviz run SCENE.toml` runs one;
docs/scenes.md describes the format, and `format.KEYS` is its one source.

Reading checks the whole file before anything is built: every key known,
every value of its type and range (gasviz.scenes.format), the groups' discs
inside the box and on no other disc (gasviz.scenes.groups). A session file
(a built-in scene, its parameters and changes) is read here too.
"""

import copy
import hashlib
import math
import re
from pathlib import Path

import numpy as np

from . import checks
from .base import BOX_EVERY, COLLISIONS, COLOR, FIELDS, SEED, FPS, Scene
from .changes import changes_of
from .format import KEYS, STOPS, SceneFileError, braced, group_of, load_toml, shown, table
from .gas import FRAME_COUNT, collision_rate, default_contact_time
from .groups import mean_speed, place
from .parameters import Parameter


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
        if set(raw) == {"change"}:
            raise SceneFileError(
                f"{path}: holds [[change]] tables alone, no discs: a file of changes is made to a scene as it "
                f"runs: gasviz <scene> --changes {path}"
            )
        raise SceneFileError(f"{path}: no discs: give at least one [[group]], or initial_state")
    return scene


def session_of(path, raw):
    """A session file: a built-in scene (top-level `scene`), its [parameters] by their names (those of its
    options with _ for -), its [[change]] tables and, where its run was stopped, [stop] (the frame, and in
    a scene of several runs the run), each checked: (the scene's class, parameters, changes, stop or None)."""
    from . import SCENES
    from .checks import ParameterError
    from .parameters import declared

    other = sorted(set(raw) - {"scene", "parameters", "change", "stop"})
    if other:
        raise SceneFileError(
            f"{path}: a session file holds scene, [parameters], [stop] and [[change]] alone, not {', '.join(other)}"
        )
    name = raw["scene"]
    if name not in SCENES:
        raise SceneFileError(f"{path}: scene = {shown(name)}: the built-in scenes are {', '.join(SCENES)}")
    cls = SCENES[name]
    parameters = raw.get("parameters", {})
    if not isinstance(parameters, dict):
        raise SceneFileError(f"{path}: [parameters] must be a table, got {parameters!r}")
    known = [p.name for p in cls.PARAMETERS]
    for key, value in parameters.items():
        if key not in known:
            raise SceneFileError(f"{path}: [parameters]: unknown key {key!r}; {name}'s are {', '.join(known)}")
        try:
            declared(cls.PARAMETERS, key).check(value)
        except ParameterError as error:  # named as the file has it, not as an option
            raise SceneFileError(f"{path}: [parameters]: {error.spelled(str)}") from None
    stop = table(raw["stop"], "session stop", path, where="[stop]") if "stop" in raw else None
    if stop is not None and stop["frame"] is None:
        raise SceneFileError(f"{path}: [stop]: give frame, the frame the run was stopped at")
    return cls, parameters, changes_of(raw.get("change", []), path), stop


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
        from .changes import check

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
