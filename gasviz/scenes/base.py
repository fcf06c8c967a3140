"""What every scene is: its parameters, how it builds its Simulation and what
it follows a run by (Scene), and one run's own state (Run). Running one is
gasviz.scenes.running's."""

import hashlib
import math

import numpy as np

from ..recording.picture import COLORINGS
from .checks import MOST_DISCS, MOST_FRAMES, ParameterError
from .parameters import RECORDING, RUN, Parameter, resolve, spelling

# The engine (Numba) is imported where it is used: the command line reads the
# scenes' declarations to build its options, and --help should not wait for it.


QUALITIES = ("draft", "standard", "precise")
# Where and when the presets' costs (each scene's MEASURED) were measured, by benchmarks/presets.py.
MEASURED_ON = "18 December 2026"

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
    MEASURED_ON = MEASURED_ON  # when MEASURED was measured (benchmarks/presets.py)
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
    changes = ()  # changes made as it runs ([[change]] tables, checked: see gasviz.scenes.changes)
    live = None  # a queue.Queue of changes asked for as it runs (the notebook's), made at the next frame
    no_removal = None  # why a change may not remove the scene's discs, where it may not (its measures need them)
    # Stops the scene makes itself, at a frame (see `guarded`; none asked for them): the reason the summary
    # gives -> why the scene stops there. Every scene stops after its frame MOST_FRAMES (more than a viewer
    # shows, files of many GB), whatever its stop rule: its frames are sized by how long kinetic theory
    # expects the run to take, and a gas of a few discs can take far longer.
    guards = {
        "frame_budget": f"it made {MOST_FRAMES:,} frames, the most a run makes (more than a viewer shows, and "
        f"files of many GB), long before its own stop rule came: fewer frames a unit of time (--fps, or "
        f"frames) run longer"
    }
    stop_frame = None  # {"run": a part's name or None, "frame": k}: a session's run stopped at frame k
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

        measured = (
            f" Times: the whole command with its recording, measured on {cls.MEASURED_ON} on a 2-core Xeon "
            f"(these machines vary 2-4 times from day to day)"
            if cls.MEASURED
            else ""
        )
        return "; ".join(told(quality) for quality in QUALITIES) + f". Parameters given win over it.{measured}"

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

    def guarded(self, frame, run):
        """Which of the scene's `guards` ends `run` at `frame` (after `track`), or None: it goes on."""
        return "frame_budget" if frame.index >= MOST_FRAMES else None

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
        self.changes = []  # what the scene's changes did, in order (gasviz.scenes.changes.make)
        self.made = []  # the changes themselves, each at the time it was made: a session's [[change]] tables
        self.not_made = []  # the changes never made, and why (see gasviz.scenes.running.not_made)
        self.stopped_at_frame = None  # the frame it stopped at, where a session's stop said so
        self.guard = None  # the scene's guard that stopped it, if one did (Scene.guards)
        self.event_budget = None  # the events it may take (gasviz.scenes.running.event_budget)
        # (frame index, kinetic energy) where the energy was last set: at the start, then after each change.
        self.energies = [(-1, simulation.initial_kinetic_energy)]
        clash = sorted(set(state) & set(vars(self)))
        if clash:  # a scene's name for its own state would hide the run's (and break its changes)
            raise TypeError(f"a scene's run state may not be named {', '.join(clash)}: the run's own names")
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


def random_directions(n, speed, rng):
    angle = rng.uniform(0.0, 2.0 * np.pi, n)
    return speed * np.column_stack([np.cos(angle), np.sin(angle)])
