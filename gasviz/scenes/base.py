"""What every scene shares: build a Simulation, run it frame by frame to its
stop rule, hand each frame to a recorder, and sum up the run."""

import dataclasses
import datetime
import hashlib
import math
import time
from pathlib import Path

import numpy as np

import gasviz

from ..recording.picture import COLORINGS
from .checks import MOST_DISCS, ParameterError
from .parameters import RECORDING, RUN, Parameter, resolve, spelling

# The engine (Numba) is imported where it is used: the command line reads the
# scenes' declarations to build its options, and --help should not wait for it.

FAR = 1e300  # a frame interval no run reaches
# The collisions a frame keeps for the picture (about 60 bytes each): an
# inelastic collapse can make billions within one frame.
FRAME_EVENTS = 1 << 22
EVENT_BUDGET = 100_000
MIN_EVENT_BUDGET = 10_000_000

QUALITIES = ("draft", "standard", "precise")
# Where and when the presets' costs (each scene's MEASURED) were measured, by benchmarks/presets.py.
MEASURED_ON = "measured on 18 December 2026 on a 2-core Xeon (these machines vary 2-4 times from day to day)"

# Parameters every scene has; each scene gives its own defaults.
N = Parameter("n", 2000, "number of discs", kind="count", low=2, high=MOST_DISCS)
SEED = Parameter(
    "seed",
    0,
    "random seed: the same seed and parameters give the same run and recording",
    kind="count",
    high=math.inf,
    group=RUN,
)
FPS = Parameter("fps", None, "frames per unit of simulated time", unit="1 / time", group=RECORDING)
BOX_EVERY = Parameter(
    "box_every",
    1,
    "record the discs, fields and speed histograms every K-th frame, the energies and other scalars every frame",
    unit="frames",
    kind="count",
    low=1,
    group=RECORDING,
)
COLOR = Parameter(
    "color",
    "species",
    "what the discs' colours show: their species, their speed (viridis from 0 to "
    "3 rms speeds of their species at that frame: it follows a gas that cools or heats) or how far each "
    "has moved (0 to 10 radii)",
    kind="choice",
    choices=COLORINGS,
    group=RECORDING,
)
FIELDS = Parameter(
    "fields",
    False,
    "record coarse-grained fields as images: density, kinetic energy per disc and "
    "collision rate, each over the box's mean",
    kind="flag",
    group=RECORDING,
)
COLLISIONS = Parameter(
    "collisions",
    True,
    "record the pair collisions of each frame as points (at most 50 000, "
    "evenly spread over them) and a collision-rate field",
    kind="flag",
    group=RECORDING,
)
PICTURE = (BOX_EVERY, COLOR, FIELDS, COLLISIONS)


PICTURE_NAMES = tuple(p.name for p in PICTURE)


def picture(**defaults):
    """The picture's parameters, with a scene's own defaults."""
    return tuple(p.but(default=defaults[p.name]) if p.name in defaults else p for p in PICTURE)


class Scene:
    """A scene: `build()` makes the Simulation; `stop` holds its stop rule (keyword
    arguments of Simulation.frames); `fps` frames per unit of simulated time;
    `species` names each species label; `observe()` adds the scene's own scalars
    to each frame; `summary()` its headline numbers. The class attributes say
    how a recording draws it (gasviz.recording.record, gasviz.recording.picture).

    `PARAMETERS` declares the scene's parameters (see `parameters.Parameter`);
    `Scene(quality="draft", n=3000)` takes each from the quality's preset
    (`PRESETS`), where one is not given, and from its default where the preset
    has none. `MEASURED` says what each preset costs and how close it comes."""

    name = "scene"
    title = ""  # what names this part of a scene made of several, in view titles
    PARAMETERS = (N, SEED, FPS, *PICTURE)
    PRESETS = {quality: {} for quality in QUALITIES}
    MEASURED = {}
    species = {0: "discs"}
    plots = {}  # entity root of the scene's own time series -> the title of its view
    series = {}  # scalar entity -> its name in the plot's legend (default: the entity's last part)
    profiles = {}  # profile -> the title of its view: bars against a coordinate, drawn from profile_bars
    maxwell = True  # whether the speed histograms are drawn beside the Maxwell-Boltzmann law
    temperature = "run"  # kT of that law: the run's ("run") or each species' own ("species")
    tracked = {}  # name -> index of a disc whose path and velocity are drawn
    fields_drawn = ("density", "energy", "collisions")  # the coarse-grained fields recorded with --fields
    flow = False  # whether --fields also draws the flow, as arrows
    timeline = "sim_time"  # the timeline the viewer opens on: sim_time, or frame (a cooling gas's clock runs away)
    periodic = (False, False)  # the box's kind, per axis: which kernels the run loads
    in_gravity = False  # whether its discs fall: which kernels the run loads
    thermal = False  # whether a wall is thermal: which kernels the run loads
    vibrating = False  # whether its floor vibrates (it needs gravity): which kernels the run loads
    changes = ()  # changes made as it runs ([[change]] tables, checked: see gasviz.changes)
    live = None  # a queue.Queue of changes asked for as it runs (the notebook's), made at the next frame
    no_removal = None  # why a change may not remove the scene's discs, where it may not (its measures need them)
    # Frames every `fps`-th of simulated time, or, where set, every this many
    # pair collisions per disc (a gas whose clock slows as it cools still gets
    # its frames spread over its run, not piled up at its end).
    frame_collisions = None

    def __init__(self, quality="standard", **given):
        for name, value in self.resolved(quality, given).items():
            setattr(self, name, value)
        self.quality = quality
        self.prepare()

    @classmethod
    def resolved(cls, quality, given):
        """Every parameter's value for `quality` and the values `given`, each checked (see `resolve`)."""
        if quality not in QUALITIES:
            raise ParameterError(f"{{quality}} must be one of {', '.join(QUALITIES)}, got {quality!r}", "quality")
        return resolve(cls.PARAMETERS, cls.PRESETS[quality], given, cls.__name__)

    def prepare(self):
        """Check the parameters together, and derive what the scene needs from them."""

    def parameters(self):
        """The run's parameters by name, the picture's apart (the summary's and the recording's)."""
        return {p.name: getattr(self, p.name) for p in self.PARAMETERS if p.name not in PICTURE_NAMES}

    def drawing(self):
        """How a recording draws the run: the picture's parameters, by name."""
        return {name: getattr(self, name) for name in PICTURE_NAMES}

    @classmethod
    def preset_help(cls):
        """What each quality preset sets, and what it was measured to cost."""
        flag = spelling(cls.PARAMETERS)

        def told(quality):
            values = (
                ", ".join(f"{flag(name)} {value:g}" for name, value in cls.PRESETS[quality].items()) or "the defaults"
            )
            return f"{quality}: {values}" + (f" ({cls.MEASURED[quality]})" if quality in cls.MEASURED else "")

        return (
            "; ".join(told(quality) for quality in QUALITIES) + f". Parameters given win over it. Times: the "
            f"whole command with its recording, {MEASURED_ON}"
        )

    def recording_name(self, quality, given):
        """The default recording's file name: the scene's name, the quality where
        it is not the standard one, each parameter `given` (in the order of the
        declaration, as its option and value) and the seed, so that runs that
        differ are named apart (a name past NAME_LENGTH keeps a digest of the rest)."""
        flag = spelling(self.PARAMETERS)
        words = [self.name] + ([quality] if quality != "standard" else [])
        words += [
            f"{flag(p.name)[2:]}{file_word(given[p.name])}"
            for p in self.PARAMETERS
            if p.name in given and p.name != "seed" and given[p.name] is not None
        ]
        return shortened("-".join(words), self.origin()) + ".rrd"

    def started_from(self):
        """What the run starts from, in words (the recording's name says it): its seed."""
        return f"seed {self.seed}"

    def origin(self):
        """What the run starts from, as the default file name ends (see started_from): seed0."""
        return self.started_from().replace(" ", "")

    def kernels(self):
        """What the engine's kernels are compiled for in this scene's runs (sim.load_kernels' arguments):
        the box's kind, and whether it has gravity, thermal walls and a vibrating floor."""
        return {
            "periodic": self.periodic,
            "gravity": self.in_gravity,
            "thermal": self.thermal,
            "vibrating": self.vibrating,
        }

    def parts(self):
        """(entity prefix, scene) for each simulation the scene runs: itself, by default."""
        return [("", self)]

    def build(self):
        """The scene's Simulation, at its start."""
        raise NotImplementedError

    def start(self):
        """A run of the scene: its Simulation built, and what the scene follows it by."""
        simulation = self.build()
        return Run(simulation, self.species, **self.initial_state(simulation))

    def initial_state(self, simulation):
        """What the scene follows a run by, at its start, as {name: value} (see Run)."""
        return {}

    @property
    def stop(self):
        raise NotImplementedError

    def expected_duration(self):
        """Simulated time the run is expected to take (an estimate, for sizes)."""
        raise NotImplementedError

    def track(self, frame, run):
        """Follow what the summary needs from every frame (recorded or not) in `run`'s state."""

    def added_at(self, x, y):
        """The discs a click in the box at (x, y) adds as the scene runs, as an add change's group table
        (see docs/scenes.md); None where a click picks or kicks a disc instead (a gas)."""
        return None

    def observe(self, frame, run):
        """The scene's scalars at a frame for the recording, as {name: value}.
        Called on the recorder's thread while the simulation goes on: read the
        frame (its discs, species and masses: a change may add or remove
        discs), and of the run's simulation only what never changes (box,
        initial_kinetic_energy)."""
        return {}

    def summary(self, run):
        """The scene's headline numbers at the end of `run`."""
        return {}

    def profile_bars(self, run):
        """Each of the scene's `profiles` as it stands in `run` (called after `track`, on the run's
        thread), as {profile: {"left": the bars' left ends, "width": their width, "values": the bars,
        "laws": {name: values of a law, drawn as thin bars inside them}}}."""
        return {}

    def collapse(self, run):
        """How the run collapsed, if it did (a cluster colliding ever faster at
        almost one instant: an inelastic collapse), as {simulated_time, sign};
        None if not. The engine's own sign: a window of events that left the
        clock where it was."""
        import sim

        simulation = run.simulation
        if simulation.stop_reason == sim.StopReason.STALLED:
            return {
                "simulated_time": simulation.time,
                "sign": "2^20 events without the clock moving: the run stopped there",
            }
        return None


NAME_LENGTH = 100  # characters of a default file name, before its suffix


def file_word(value):
    """A parameter's value in a file name: a number as %g, a list joined by _, a flag as -on or -off."""
    if isinstance(value, bool):
        return "-on" if value else "-off"
    if isinstance(value, (list, tuple)):
        return "_".join(file_word(v) for v in value)
    if isinstance(value, float):
        return f"{value:g}"
    return "-" + str(value) if isinstance(value, str) else str(value)


def shortened(stem, tail):
    """`stem-tail`, with the stem cut to fit NAME_LENGTH and a digest of it appended where it does not."""
    name = f"{stem}-{tail}"
    if len(name) <= NAME_LENGTH:
        return name
    digest = hashlib.sha256(stem.encode()).hexdigest()[:8]
    return f"{stem[: NAME_LENGTH - len(tail) - len(digest) - 2]}-{digest}-{tail}"


class Run:
    """One run of a scene: its `simulation`, where it started (`start`: its
    clock and counters, and `species_start`: each species' speeds and
    energies; a run resumed from a saved state starts where that one ended),
    and the state the scene follows it by (attributes named by
    `Scene.initial_state`: the crater's bed at the start, say). The scene
    itself only describes; a run's state is the run's."""

    def __init__(self, simulation, species, **state):
        self.simulation = simulation
        self.start = counters(simulation)
        self.species = dict(species)  # the scene's, and the groups its changes add
        self.species_start = species_state(species, simulation)
        self.changes = []  # what the scene's changes did, in order (gasviz.changes.make)
        self.made = []  # the changes themselves, each at the time it was made: a session's [[change]] tables
        # (frame index, kinetic energy) where the energy was last set: at the start, then after each change.
        self.energies = [(-1, simulation.initial_kinetic_energy)]
        self.__dict__.update(state)

    def energy_since(self, frame):
        """The kinetic energy the run had after the last change made before `frame` (the first's
        initial, if none was): what an elastic run keeps from then on."""
        return next(energy for index, energy in reversed(self.energies) if index < frame.index)


COUNTERS = ("events", "pair_collisions", "wall_collisions", "tc_elastic")


def counters(simulation):
    """Where a simulation's clock and counters stand: its time, kinetic energy and COUNTERS."""
    return {
        "simulated_time": simulation.time,
        "kinetic_energy": simulation.kinetic_energy(),
        **{name: getattr(simulation, name) for name in COUNTERS},
    }


def species_state(species, simulation):
    """Each species' (label -> name in `species`) discs, speeds and energies
    now: a group's mean speed, mean kinetic energy and temperature (in 2D its
    mean kinetic energy, k = 1: two degrees of freedom), a single disc's speed
    and kinetic energy (one disc has no temperature). Species with no disc are left out."""
    import sim

    speeds = sim.speeds(simulation.velocities)
    energy = sim.kinetic_energies(simulation.velocities, simulation.masses)
    labels = simulation.species
    out = {}
    for label, name in species.items():
        mask = labels == label
        count = int(mask.sum())
        if count == 1:
            out[name] = {"discs": 1, "speed": float(speeds[mask][0]), "kinetic_energy": float(energy[mask][0])}
        elif count:
            out[name] = {
                "discs": count,
                "mean_speed": float(speeds[mask].mean()),
                "mean_kinetic_energy": float(energy[mask].mean()),
                "temperature": float(energy[mask].mean()),
            }
    return out


def species_summary(run):
    """Each species' discs, and its speeds and energies at the run's start and end (see species_state)."""
    end = species_state(run.species, run.simulation)
    return {
        name: {
            "discs": state["discs"],
            "start": {k: v for k, v in run.species_start.get(name, {}).items() if k != "discs"},
            "end": {k: v for k, v in state.items() if k != "discs"},
        }
        for name, state in end.items()
    }


def event_budget(simulation):
    """Events a run may take before it is stopped as a runaway (stop reason
    max_events): EVENT_BUDGET per disc, at least MIN_EVENT_BUDGET. The study's
    runs take under 400 per disc; two discs losing all their speed at every
    bounce (xi near 0) can go on bouncing for ever at ever larger times."""
    return max(MIN_EVENT_BUDGET, EVENT_BUDGET * simulation.n)


def frames_of(scene, simulation, events, progress):
    """The frames of one run of `scene`, by its frame rule (see `Scene.frame_collisions`).
    A stop rule's max_events counts the events of the whole run, from its start."""
    import sim

    stop = dict(scene.stop)
    budget = min(event_budget(simulation), stop.pop("max_events", math.inf))
    if scene.frame_collisions is None:
        yield from simulation.frames(
            1.0 / scene.fps,
            events=events,
            frame_events=FRAME_EVENTS,
            progress=progress,
            max_events=max(budget - simulation.events, 1),
            **stop,
        )
        return
    target = stop["collisions_per_disc"]
    first, index = simulation.collisions_per_disc, 0  # a run resumed from a saved state starts where that one ended
    while True:
        # Counted from the first, not summed step by step: a sum of steps falls short of the target by
        # round-off, and the last frame would be one of a single collision.
        goal = min(first + (index + 1) * scene.frame_collisions, target)
        goal = target if target - goal <= 1e-12 * target else goal
        # One step: frames() yields the state it starts from (already yielded, but for the first), then the
        # step's end with the collisions since its start; its frame interval is beyond any run's length.
        steps = simulation.frames(
            FAR,
            events=events,
            frame_events=FRAME_EVENTS,
            progress=progress,
            max_events=max(budget - simulation.events, 1),
            collisions_per_disc=goal,
        )
        start = next(steps)
        if index == 0:
            yield start  # before the step runs: whoever looks at it sees the simulation at that frame
        (end,) = steps
        index += 1
        yield dataclasses.replace(end, index=index)
        if simulation.stop_reason != sim.StopReason.COLLISIONS or goal >= target:
            return


def progress_of(scene):
    """Fraction of the run done, from the scene's stop rule."""
    stop = scene.stop
    if "collisions_per_disc" in stop:
        target = stop["collisions_per_disc"]
        return lambda s: s.collisions_per_disc / target, f"{target:g} collisions per disc"
    if "until_time" in stop:
        until = stop["until_time"]
        return lambda s: s.time / until, f"t = {until:g}"
    if "energy_fraction" not in stop:
        most = stop["max_events"]
        return lambda s: s.events / most, f"{most:,} events"
    left = stop["energy_fraction"]
    return (
        lambda s: (1.0 - s.kinetic_energy() / s.initial_kinetic_energy) / (1.0 - left),
        f"{left:.0%} of the energy left",
    )


def run_part(scene, run, recorder, observer, prefix, progress, tally, changes=(), live=None):
    """Run one simulation of `scene` to its stop rule, logging under `prefix`;
    `tally` counts as they pass (an interrupted run reports them too) its
    frames, the seconds of this thread's CPU the engine took (its kernels and
    the frames read from it) and the seconds the scene's own measures took
    (track, observer): without a recording they are the run's time. `changes` (the whole scene's) are
    made at the first frame at or after each one's time, and those put in `live` (a queue.Queue: the
    notebook's, as the run goes) at the first frame after they came; one of those the run cannot take
    (an add onto a disc) is handed to its `refused` callable, and the run goes on without it."""
    from ..changes import make

    events = recorder is not None and recorder.wants_events(prefix)
    frames = frames_of(scene, run.simulation, events, progress)
    pending = list(changes)
    while True:
        cpu = time.thread_time()
        frame = next(frames, None)
        tally["engine"] += time.thread_time() - cpu
        if frame is None:
            break
        t = time.perf_counter()
        scene.track(frame, run)
        if observer is not None:
            observer(frame, run, prefix)
        tally["measures"] += time.perf_counter() - t
        if recorder is not None:
            recorder.frame(frame, prefix, scene.profile_bars(run) if scene.profiles else None)
        tally["frames"] += 1  # last: a frame an interrupt cut off is neither recorded nor counted
        due = []
        while pending and pending[0]["at"] <= frame.time:
            due.append(pending.pop(0))
        while live is not None and not live.empty():  # asked for while the run goes on: made now
            due.append({**live.get(), "at": frame.time})
        for change in due:
            # An add's draws: from the seed and the change's place in the run, the same on every replay.
            rng = np.random.default_rng([getattr(scene, "seed", 0), len(run.changes)])
            try:
                run.changes.append(make(change, run.simulation, run.species, rng))
            except ValueError as error:  # a ParameterError too: refused, the run as it was
                if "refused" not in change:
                    raise
                change["refused"](error)  # a live change: the run goes on without it
                continue
            run.made.append({k: v for k, v in change.items() if k != "refused"})
            run.energies.append((frame.index, run.simulation.kinetic_energy()))
            if recorder is not None:
                recorder.change(run.changes[-1], run, frame, prefix)
    if recorder is not None:
        recorder.end_part(prefix)


# The units of every quantity a summary gives: the simulation's own.
UNITS = {
    "length": "the unit the box's sides are given in (the study's box is 1 x 1; 'box' gives the sides)",
    "mass": "the unit the scene's masses are given in (the crater's: a bed disc's mass)",
    "time": "a length over the unit of speed (a disc at speed 1 crosses the study's box in 1)",
    "energy": "mass x (length / time)^2",
}


def part_name(scene, prefix):
    """A part's name in the summary: its prefix without the slash (xi_0.9), or the scene's name."""
    return prefix.strip("/") or scene.name


def part_summary(scene, part, prefix, run, tally, wall, recorded, interrupted=False):
    """What one simulation of `scene` (its part `part`, under `prefix`) did in `run`, counted from the run's
    own start (see docs/summary.md); `tally` holds its frames and times (see run_part). Where it was
    `recorded`, the time the recording added to it is at least what the engine and the measures leave of
    its wall time (the waiting for the recorder; the engine's slowing beside it shows as engine CPU)."""
    simulation = run.simulation
    now = counters(simulation)
    done = {name: now[name] - run.start[name] for name in COUNTERS}
    e0, e1 = run.start["kinetic_energy"], now["kinetic_energy"]
    summary = {
        "name": part_name(scene, prefix),
        "parameters": part.parameters(),
        "discs": simulation.n,
        "box": list(simulation.box),
        "start": {
            "simulated_time": run.start["simulated_time"],
            "pair_collisions": run.start["pair_collisions"],
            "events": run.start["events"],
        },
        "simulated_time": simulation.time,
        "duration": simulation.time - run.start["simulated_time"],
        "wall_time": wall,
        "engine_time": tally["engine"],
        "recording_time": max(wall - tally["engine"] - tally["measures"], 0.0) if recorded else 0.0,
        "frames": tally["frames"],
        **done,
        "collisions_per_disc": 2.0 * done["pair_collisions"] / simulation.n,
        "pair_collisions_per_second": done["pair_collisions"] / max(wall, 1e-12),
        "stop_reason": "interrupted" if interrupted else simulation.stop_reason.value,
        "energy": {"initial": e0, "final": e1, "fraction": e1 / e0 if e0 else None},
        "species": species_summary(run),
    }
    summary.update(part.summary(run))
    if run.changes:
        summary["changes"] = run.changes
    collapse = part.collapse(run)
    if collapse is not None:
        summary["collapse"] = collapse
    return summary


class RunInterrupted(KeyboardInterrupt):
    """A run cut short (Ctrl-C, or a signal turned into one): its recording is
    closed and kept, and `summary` says what was done, where it stopped
    ("interrupted": the part, its simulated time and frames)."""

    def __init__(self, summary):
        super().__init__("interrupted")
        self.summary = summary


def interrupt(error):
    """Whether `error` is an interrupt: a KeyboardInterrupt, or the SystemError
    Numba turns one into when it arrives while a kernel loads."""
    return isinstance(error, KeyboardInterrupt) or (
        isinstance(error, SystemError) and isinstance(error.__context__, KeyboardInterrupt)
    )


def state_paths(scene, path):
    """Where each part's final state goes: `path` for a scene of one simulation,
    else `path` with the part's name added (final-xi_0.9.npz)."""
    path = Path(path)
    prefixes = [prefix for prefix, _ in scene.parts()]
    if len(prefixes) == 1:
        return {prefixes[0]: path}
    return {prefix: path.with_name(f"{path.stem}-{prefix.strip('/')}{path.suffix or '.npz'}") for prefix in prefixes}


def save_states(built, paths, summary):
    """Save each built part's simulation where `paths` says, and name the file in its run's summary."""
    from ..files import OutputError

    for prefix, part, run in built:
        try:
            Path(paths[prefix]).parent.mkdir(parents=True, exist_ok=True)
            run.simulation.save(paths[prefix], species_names=part.species)
        except OSError as error:
            raise OutputError(f"--final-state {paths[prefix]}: {error.strerror or error}") from None
        for entry in summary["runs"]:
            if entry["name"] == part_name(part, prefix):
                entry["final_state"] = str(paths[prefix])


def run_scene(scene, recorder=None, progress=None, observer=None, final_state=None):
    """Run `scene` to its stop rule; log every frame to `recorder` (or nothing),
    hand each to `observer(frame, run, prefix)` (on this thread, as the run
    goes) and return the summary (a JSON-ready dict of the shape docs/summary.md
    gives: the scene, and under "runs" a list of what each of its simulations
    did). A scene made of parts (one simulation each, see `Scene.parts`) runs
    them one after the other into one recording, each under its own entity
    subtree. On an interrupt the recording keeps the run so far and
    RunInterrupted carries its summary; on an error it is removed. With
    `final_state` (a path) each simulation's state is saved at the end, or
    where an interrupt stopped it, for `sim.Simulation.load` to continue
    (`state_paths` says where). The engine's kernels are loaded first, untimed."""
    import sim

    sim.load_kernels(**scene.kernels())
    start = time.perf_counter()
    date = datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")
    built, summaries = [], {}
    setup = 0.0
    recorded = {"opening_time": 0.0, "closing_time": 0.0} if recorder is not None else None
    current = None  # (prefix, part, run, start time, tally) of the part running
    try:
        built = [(prefix, part, part.start()) for prefix, part in scene.parts()]
        setup = time.perf_counter() - start
        if recorder is not None:
            t = time.perf_counter()
            recorder.begin(scene, built)
            recorded["opening_time"] = time.perf_counter() - t
        for prefix, part, run in built:
            current = (prefix, part, run, time.perf_counter(), {"frames": 0, "engine": 0.0, "measures": 0.0})
            run_part(part, run, recorder, observer, prefix, progress, current[4], scene.changes, scene.live)
            summaries[prefix] = part_summary(
                scene, part, prefix, run, current[4], time.perf_counter() - current[3], recorder is not None
            )
            current = None
    except BaseException as error:
        stopped = interrupt(error)
        if recorder is not None:
            recorder.end(keep=stopped)  # the run so far, after an interrupt
        if not stopped:
            raise
        if not built:  # before anything ran (while the kernels loaded, say)
            raise KeyboardInterrupt from None
        where = {"run": None, "simulated_time": None, "frames": 0}
        if current is not None:
            prefix, part, run, began, tally = current
            summaries[prefix] = part_summary(
                scene, part, prefix, run, tally, time.perf_counter() - began, recorder is not None, interrupted=True
            )
            where = {"run": part_name(scene, prefix), "simulated_time": run.simulation.time, "frames": tally["frames"]}
        summary = assemble(scene, built, summaries, time.perf_counter() - start, setup, recorded, date)
        summary["interrupted"] = where
        if final_state is not None:
            save_states(built, state_paths(scene, final_state), summary)
        raise RunInterrupted(summary) from None
    if recorder is not None:
        t = time.perf_counter()
        recorder.end()
        recorded["closing_time"] = time.perf_counter() - t
    summary = assemble(scene, built, summaries, time.perf_counter() - start, setup, recorded, date)
    if final_state is not None:
        save_states(built, state_paths(scene, final_state), summary)
    return summary


def assemble(scene, built, summaries, wall, setup, recorded, date):
    """The scene's summary from its parts' (those that ran, in order); `date` is when it started.
    With a recorder, `recorded` holds the seconds its opening and closing took; "recording" adds what
    it added to the runs (see part_summary)."""
    runs = [summaries[prefix] for prefix, _, _ in built if prefix in summaries]
    summary = {
        "gasviz": gasviz.__version__,
        "date": date,
        "scene": scene.name,
        "quality": scene.quality,
        "units": UNITS,
        "parameters": scene.parameters(),
        "wall_time": wall,
        "setup_time": setup,
        "frames": sum(r["frames"] for r in runs),
        "runs": runs,
    }
    if recorded is not None:
        summary["recording"] = {**recorded, "added_time": sum(r["recording_time"] for r in runs)}
    return summary


def random_directions(n, speed, rng):
    angle = rng.uniform(0.0, 2.0 * np.pi, n)
    return speed * np.column_stack([np.cos(angle), np.sin(angle)])
