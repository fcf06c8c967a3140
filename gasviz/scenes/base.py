"""What every scene shares: build a Simulation, run it frame by frame to its
stop rule, hand each frame to a recorder, and sum up the run."""

import dataclasses
import datetime
import math
import time
from pathlib import Path

import numpy as np

import gasviz

from ..picture import COLORINGS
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

# Parameters every scene has; each scene gives its own defaults.
N = Parameter("n", 2000, "number of discs", kind="count", low=2, high=MOST_DISCS)
SEED = Parameter("seed", 0, "random seed: the same seed and parameters give the same run and recording",
                 kind="count", high=math.inf, group=RUN)
FPS = Parameter("fps", None, "frames per unit of simulated time", unit="1 / time", group=RECORDING)
BOX_EVERY = Parameter("box_every", 1, "record the discs, fields and speed histograms every K-th frame, the "
                      "energies and other scalars every frame", unit="frames", kind="count", low=1, group=RECORDING)
COLOR = Parameter("color", "species", "what the discs' colours show: their species, their speed (viridis over a "
                  "range fixed for the run) or how far each has moved (0 to 10 radii)", kind="choice",
                  choices=COLORINGS, group=RECORDING)
FIELDS = Parameter("fields", False, "record coarse-grained fields as images: density, kinetic energy per disc and "
                   "collision rate, each over the box's mean", kind="flag", group=RECORDING)
COLLISIONS = Parameter("collisions", True, "record the pair collisions of each frame as points (and a "
                       "collision-rate field)", kind="flag", group=RECORDING)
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
    how a recording draws it (gasviz.record, gasviz.picture).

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
    maxwell = True  # whether the speed histograms are drawn beside the Maxwell-Boltzmann law
    temperature = "run"  # kT of that law: the run's ("run") or each species' own ("species")
    tracked = {}  # name -> index of a disc whose path and velocity are drawn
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
            values = ", ".join(f"{flag(name)} {value:g}" for name, value in cls.PRESETS[quality].items()) or \
                "the defaults"
            return f"{quality}: {values}" + (f" ({cls.MEASURED[quality]})" if quality in cls.MEASURED else "")

        return "; ".join(told(quality) for quality in QUALITIES) + ". Parameters given win over it"

    def parts(self):
        """(entity prefix, scene) for each simulation the scene runs: itself, by default."""
        return [("", self)]

    def build(self):
        """The scene's Simulation, at its start."""
        raise NotImplementedError

    def start(self):
        """A run of the scene: its Simulation built, and what the scene follows it by."""
        simulation = self.build()
        return Run(simulation, **self.initial_state(simulation))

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

    def observe(self, frame, run):
        """The scene's scalars at a frame for the recording, as {name: value}.
        Called on the recorder's thread while the simulation goes on: read the
        frame, and of the run's simulation only what never changes (n, box,
        radii, masses, species, initial_kinetic_energy)."""
        return {}

    def summary(self, run):
        """The scene's headline numbers at the end of `run`."""
        return {}

    def collapse(self, run):
        """How the run collapsed, if it did (a cluster colliding ever faster at
        almost one instant: an inelastic collapse), as {simulated_time, sign};
        None if not. The engine's own sign: a window of events that left the
        clock where it was."""
        import sim

        simulation = run.simulation
        if simulation.stop_reason == sim.StopReason.STALLED:
            return {"simulated_time": simulation.time,
                    "sign": "2^20 events without the clock moving: the run stopped there"}
        return None


class Run:
    """One run of a scene: its `simulation`, and the state the scene follows it
    by (attributes named by `Scene.initial_state`: the crater's bed at the
    start, say). The scene itself only describes; a run's state is the run's."""

    def __init__(self, simulation, **state):
        self.simulation = simulation
        self.__dict__.update(state)


def species_summary(scene, simulation):
    import sim

    speeds = sim.speeds(simulation.velocities)
    energy = sim.kinetic_energies(simulation.velocities, simulation.masses)
    labels = simulation.species
    out = {}
    for label, name in scene.species.items():
        mask = labels == label
        out[name] = {
            "discs": int(mask.sum()),
            "mean_speed": float(speeds[mask].mean()) if mask.any() else None,
            "mean_kinetic_energy": float(energy[mask].mean()) if mask.any() else None,
            # In two dimensions each disc's mean kinetic energy is kT (k = 1): two degrees of freedom.
            "temperature": float(energy[mask].mean()) if mask.any() else None,
        }
    return out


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
        yield from simulation.frames(1.0 / scene.fps, events=events, frame_events=FRAME_EVENTS, progress=progress,
                                     max_events=max(budget - simulation.events, 1), **stop)
        return
    target = stop["collisions_per_disc"]
    goal, index = simulation.collisions_per_disc, 0  # a run resumed from a saved state starts where that one ended
    while True:
        goal = min(goal + scene.frame_collisions, target)
        # One step: frames() yields the state it starts from (already yielded, but for the first), then the
        # step's end with the collisions since its start; its frame interval is beyond any run's length.
        steps = simulation.frames(FAR, events=events, frame_events=FRAME_EVENTS, progress=progress,
                                  max_events=max(budget - simulation.events, 1), collisions_per_disc=goal)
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
    return (lambda s: (1.0 - s.kinetic_energy() / s.initial_kinetic_energy) / (1.0 - left),
            f"{left:.0%} of the energy left")


def run_part(scene, run, recorder, observer, prefix, progress, tally):
    """Run one simulation of `scene` to its stop rule, logging under `prefix`;
    `tally` counts its frames and the seconds spent waiting for the recorder
    as they pass (an interrupted run reports them too)."""
    events = recorder is not None and recorder.wants_events(prefix)
    for frame in frames_of(scene, run.simulation, events, progress):
        scene.track(frame, run)
        if observer is not None:
            observer(frame, run, prefix)
        if recorder is not None:
            t = time.perf_counter()
            recorder.frame(frame, prefix)
            tally["recording"] += time.perf_counter() - t
        tally["frames"] += 1  # last: a frame an interrupt cut off is neither recorded nor counted
    if recorder is not None:
        recorder.end_part(prefix)


# The units of every quantity a summary gives: the simulation's own.
UNITS = {"length": "the box's width ('box' gives its sides in it)",
         "mass": "the unit the scene's masses are given in (the crater's: a bed disc's mass)",
         "time": "a length over the unit of speed (a disc at speed 1 crosses the box in 1)",
         "energy": "mass x (length / time)^2"}


def part_summary(scene, run, frames, wall, recording, interrupted=False):
    simulation = run.simulation
    e0, e1 = simulation.initial_kinetic_energy, simulation.kinetic_energy()
    summary = {
        "scene": scene.name,
        "parameters": scene.parameters(),
        "discs": simulation.n,
        "box": list(simulation.box),
        "simulated_time": simulation.time,
        "wall_time": wall,
        "recording_time": recording,
        "frames": frames,
        "events": simulation.events,
        "pair_collisions": simulation.pair_collisions,
        "wall_collisions": simulation.wall_collisions,
        "collisions_per_disc": simulation.collisions_per_disc,
        "tc_elastic": simulation.tc_elastic,
        "pair_collisions_per_second": simulation.pair_collisions / max(wall - recording, 1e-12),
        "stop_reason": "interrupted" if interrupted else simulation.stop_reason.value,
        "energy": {"initial": e0, "final": e1, "fraction": e1 / e0 if e0 else None},
        "species": species_summary(scene, simulation),
    }
    summary.update(scene.summary(run))
    collapse = scene.collapse(run)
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
        isinstance(error, SystemError) and isinstance(error.__context__, KeyboardInterrupt))


def state_paths(scene, path):
    """Where each part's final state goes: `path` for a scene of one simulation,
    else `path` with the part's name added (final-xi_0.9.npz)."""
    path = Path(path)
    prefixes = [prefix for prefix, _ in scene.parts()]
    if len(prefixes) == 1:
        return {prefixes[0]: path}
    return {prefix: path.with_name(f"{path.stem}-{prefix.strip('/')}{path.suffix or '.npz'}") for prefix in prefixes}


def save_states(built, paths):
    """Save each built part's simulation where `paths` says; returns {part: path}."""
    from ..files import OutputError

    saved = {}
    for prefix, part, run in built:
        try:
            Path(paths[prefix]).parent.mkdir(parents=True, exist_ok=True)
            run.simulation.save(paths[prefix], species_names=part.species)
        except OSError as error:
            raise OutputError(f"--final-state {paths[prefix]}: {error.strerror or error}") from None
        saved[prefix.rstrip("/")] = str(paths[prefix])
    return saved


def run_scene(scene, recorder=None, progress=None, observer=None, final_state=None):
    """Run `scene` to its stop rule; log every frame to `recorder` (or nothing),
    hand each to `observer(frame, run, prefix)` (on this thread, as the run
    goes) and return the summary (a JSON-ready dict). A scene made of parts (one
    simulation each, see `Scene.parts`) runs them one after the other into
    one recording, each under its own entity subtree, and its summary holds
    each part's under "runs". On an interrupt the recording keeps the run so
    far and RunInterrupted carries its summary; on an error it is removed.
    With `final_state` (a path) each simulation's state is saved at the end,
    or where an interrupt stopped it, for `sim.Simulation.load` to continue
    (`state_paths` says where). The engine's kernels are loaded first, untimed."""
    import sim

    sim.load_kernels()
    start = time.perf_counter()
    date = datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")
    built, summaries = [], {}
    setup = recording = 0.0
    current = None  # (prefix, part, simulation, start time, tally) of the part running
    try:
        built = [(prefix, part, part.start()) for prefix, part in scene.parts()]
        setup = time.perf_counter() - start
        if recorder is not None:
            t = time.perf_counter()
            recorder.begin(scene, built)
            recording += time.perf_counter() - t
        for prefix, part, run in built:
            current = (prefix, part, run, time.perf_counter(), {"frames": 0, "recording": 0.0})
            run_part(part, run, recorder, observer, prefix, progress, current[4])
            summaries[prefix] = part_summary(part, run, current[4]["frames"],
                                             time.perf_counter() - current[3], current[4]["recording"])
            recording += current[4]["recording"]
            current = None
    except BaseException as error:
        stopped = interrupt(error)
        if recorder is not None:
            recorder.end(keep=stopped)  # the run so far, after an interrupt
        if not stopped:
            raise
        if not built:  # before anything ran (while the kernels loaded, say)
            raise KeyboardInterrupt from None
        if current is not None:
            prefix, part, run, began, tally = current
            summaries[prefix] = part_summary(part, run, tally["frames"], time.perf_counter() - began,
                                             tally["recording"], interrupted=True)
            recording += tally["recording"]
            where = {"part": prefix.rstrip("/") or None, "simulated_time": run.simulation.time,
                     "frames": tally["frames"]}
        else:
            where = {"part": None, "simulated_time": None, "frames": 0}
        summary = assemble(scene, built, summaries, time.perf_counter() - start, setup, recording, date)
        summary["interrupted"] = where
        if final_state is not None:
            summary["final_state"] = save_states(built, state_paths(scene, final_state))
        raise RunInterrupted(summary) from None
    if recorder is not None:
        t = time.perf_counter()
        recorder.end()
        recording += time.perf_counter() - t
    summary = assemble(scene, built, summaries, time.perf_counter() - start, setup, recording, date)
    if final_state is not None:
        summary["final_state"] = save_states(built, state_paths(scene, final_state))
    return summary


def assemble(scene, built, summaries, wall, setup, recording, date):
    """The scene's summary from its parts' (those that ran); `date` is when it started."""
    about = {"gasviz": gasviz.__version__, "date": date, "units": UNITS, "quality": scene.quality}
    if len(built) == 1 and summaries:
        # One simulation: its summary is the scene's, with the scene's own name and parameters.
        summary = summaries[built[0][0]]
        summary.update(scene=scene.name, parameters=scene.parameters(), wall_time=wall, setup_time=setup,
                       recording_time=recording,
                       pair_collisions_per_second=summary["pair_collisions"] / max(wall - setup - recording, 1e-12))
        return {**about, **summary}
    return {**about, "scene": scene.name, "parameters": scene.parameters(), "wall_time": wall, "setup_time": setup,
            "recording_time": recording, "frames": sum(s["frames"] for s in summaries.values()),
            "runs": summaries}


def random_directions(n, speed, rng):
    angle = rng.uniform(0.0, 2.0 * np.pi, n)
    return speed * np.column_stack([np.cos(angle), np.sin(angle)])
