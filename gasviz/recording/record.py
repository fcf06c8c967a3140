"""Streaming a scene to a rerun recording (.rrd) as it runs.

Entity paths (a scene made of several simulations logs each under its own
prefix, e.g. `xi_0.8/box/discs`):
- box                    the box's frame, drawn with y up (rerun's 2D views put y down)
- box/walls              the box outline (static): walls light, periodic seams dim
- box/floor              a vibrating floor where it is, at each snapshot
- box/discs              disc positions at each snapshot, and their colours unless
                         coloured by species; radii and species (class ids) static
- box/legend/...         what the disc colours mean, under the box (static)
- box/collisions         contact points of the pair collisions since the previous frame (at
                         most COLLISION_POINTS, evenly spread over them)
- box/<disc>/path, box/<disc>/velocity   a tracked disc's path so far and its
                         velocity (the crater's projectile)
- box/fields/<field>     coarse-grained fields as images (density, energy or
                         temperature, collisions: cell values over the box's mean);
                         legend under box/fields/legend
- box/flow               a cooling gas's flow: each cell's mean velocity as an arrow
- energy/total, energy/<species>   kinetic energy, every frame
- speed/<species>        speed histogram at each snapshot (its bins change with
                         the temperature); speed/<species>/maxwell the law beside it
- collisions_per_disc and the scene's own scalars (quality/..., crater/..., ...)
Timelines: `sim_time` (simulated time, as a duration in seconds) and `frame`.
Recording properties: the scene and its parameters, and the run (seed,
quality, what is drawn, gasviz version, command line, date).
The rules for colours, histograms and fields are in gasviz.recording.picture.

What keeps it cheap: the stream is opened, and frames are turned into
pictures and logged, on a thread of its own while the engine goes on
(gasviz.recording.pipeline), with room for a short run's every frame; rows are gathered
and sent as columns at each flush, every `flush_seconds` of wall time (a log
call costs about 70 us, a column of many rows little more).
"""

import datetime
import hashlib
import json
import math
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pyarrow.compute  # noqa: F401  rerun's annotation context needs it (0.06-0.09 s): loaded with rerun, not mid-run
import rerun as rr

import gasviz
import sim

from . import picture
from ..changes import RESIZING, SETTINGS, settings
from .columns import LATEST_TIME, Bars, Images, Rows, time_columns
from ..files import OutputError, Partial, check_target, free_bytes
from .layout import LEGEND_DEPTH, blueprint
from .pipeline import Pipeline
from ..resources import QUEUED_BYTES
from ..scenes.parameters import declared

FOLLOWED = "disc_"  # a disc followed from a frame on (the notebook's kicked one) is drawn as disc_<number>
BACKGROUND_ORDER = -100.0  # a clickable box's background: below the fields' images (rerun's default -10)
FLUSH_SECONDS = 0.5  # wall time between flushes: a live viewer updates twice a second; a killed run keeps all but these
COLLISION_POINTS = 50_000  # the most collision points a frame draws (the study's scenes make under 15 000)
MIN_HISTOGRAM = 10  # discs of a species below which it gets no speed histogram
# Streams whose file writer died, kept from the garbage collector until the process ends.
ABANDONED = []
STUCK_FLUSH_SECONDS = 5.0  # a flush that writes nothing for this long never will (healthy ones write at disk speed)
# Frames that may wait for the recorder's thread: as many as QUEUED_BYTES hold
# (FRAME_BYTES a disc: positions, velocities, speeds, energies), from 8 to 64.
# The frames of a short run then never wait for the recorder to catch up (the
# crater's 2 001 discs: 64, its whole run) while large gases keep 8 in memory.
# A hard kill loses these and the unflushed.
FRAME_BYTES = 48
PIPELINE_DEPTHS = (8, 64)
STEM = 0.3  # width of the Maxwell law's bars, in bins: drawn inside the histogram's
ARROW_LENGTH = 0.1  # a tracked disc's velocity arrow at its initial speed, in box widths
VIEWER_PORT = 9876  # rerun's default


def counted(parameters, key, value):
    """A property's value with one type per name, as its declaration among
    `parameters` says (a whole number for a count, else a float): rerun keeps
    the first type a name is logged with in a process (fps = 200 after fps =
    200.0 is refused)."""
    if isinstance(value, (int, float, np.number)) and not isinstance(value, bool):
        parameter = declared(parameters, key)
        return int(value) if parameter is not None and parameter.kind == "count" else float(value)
    return value


def moved(last, value):
    """Whether `value` differs from the `last` one logged (None: nothing yet) beyond round-off."""
    return last is None or abs(value - last) > 1e-9 * abs(last)


def frame_scalars(scene, species, frame, run):
    """What is logged at every frame of `run`: the kinetic energy in all and of
    each species in `species` (label -> name), the collisions per disc and the
    scene's own scalars (Scene.observe)."""
    energy = np.bincount(frame.species, weights=frame.kinetic_energies, minlength=max(species) + 1)
    scalars = {
        "energy/total": energy.sum(),
        "collisions_per_disc": 2.0 * frame.pair_collisions / len(frame.masses),
        **scene.observe(frame, run),
    }
    for s, name in species.items():
        scalars[f"energy/{name}"] = energy[s]
    return scalars


def launch_viewer(port=VIEWER_PORT, timeout=20.0):
    """Start a native rerun viewer listening on 127.0.0.1 only (rr.spawn's
    binds every interface), or find the one already on `port`; return the URL
    to stream to. The viewer is the user's: it outlives the run."""
    from .webview import port_in_use

    if not port_in_use(port):
        subprocess.Popen(
            [sys.executable, "-m", "rerun", "--bind", "127.0.0.1", "--port", str(port), "--expect-data-soon"],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            start_new_session=True,
        )
        deadline = time.monotonic() + timeout
        while not port_in_use(port):
            if time.monotonic() > deadline:
                raise OSError(f"the rerun viewer did not start listening on 127.0.0.1:{port} within {timeout:g} s")
            time.sleep(0.1)
    return f"rerun+http://127.0.0.1:{port}/proxy"


def recording_id(scene, name=None):
    """The same scene, parameters and drawing options (and `name`) give the same recording id."""
    named = {} if name is None else {"name": name}
    key = json.dumps({"scene": scene.name, **scene.parameters(), **scene.drawing(), **named}, sort_keys=True)
    return hashlib.sha256(key.encode()).hexdigest()[:32]


class Part:
    """What the recorder keeps of one simulation of a scene while it runs."""

    def __init__(self, prefix, scene, run, color, fields, collisions, changes=(), live=False):
        simulation = run.simulation
        self.prefix, self.scene, self.run, self.simulation = prefix, scene, run, simulation
        # The settings the scene's changes set, at their values now (before the run; a live run's, from
        # its first change of each), and the first and last frames seen.
        now = settings(simulation)
        self.live = live
        self.settings = {what: now[what] for what in SETTINGS if what in {change["what"] for change in changes}}
        self.first = self.previous = self.last = None
        self.title = scene.title
        self.box = simulation.box
        self.floor = simulation.floor_vibration  # (A, w) of a vibrating floor, drawn where it is; else None
        self.labels = simulation.species
        self.radii = simulation.radii
        self.n = simulation.n
        # Where discs may come and go, their radii and species are logged at the frames they hold from
        # (`restyle`: at the next snapshot), not once for all time.
        self.resizable = self.restyle = live or any(change["what"] in RESIZING for change in changes)
        self.initial_energy = simulation.initial_kinetic_energy
        self.color = color
        self.collisions = collisions
        self.fields = [f for f in scene.fields_drawn if fields and (f != "collisions" or collisions)]
        self.flow = fields and scene.flow
        self.grid = picture.FieldGrid(self.box, self.n) if self.fields else None
        masses = simulation.masses
        present = {int(s): float(masses[self.labels == s][0]) for s in np.unique(self.labels)}
        self.species = {s: (name, present[s]) for s, name in scene.species.items() if s in present}
        self.histograms = [
            (s, name, m) for s, (name, m) in self.species.items() if (self.labels == s).sum() >= MIN_HISTOGRAM
        ]
        self.start = simulation.positions
        self.radius = float(simulation.radii.min())
        self.to_scale = self.radius >= picture.SMALLEST_TO_SCALE * max(self.box)
        velocities = simulation.velocities
        kT = picture.temperatures(
            scene.temperature, sim.kinetic_energies(velocities, masses), self.labels, list(self.species)
        )
        self.speed_range = max(picture.speed_top(m, kT[s]) for s, (_, m) in self.species.items())
        self.tracked = dict(scene.tracked)
        self.paths = {name: [] for name in self.tracked}
        self.arrow_scale = {
            name: ARROW_LENGTH * self.box[0] / (np.hypot(*velocities[i]) or self.speed_range)
            for name, i in self.tracked.items()
        }
        self.tops, self.laws = {}, {}  # last logged histogram range and law temperature per species
        self.images = None  # the fields' image builder
        self.unrecorded = None  # the last frame, if it got no snapshot
        self.profiles = None  # the scene's profiles at the latest frame (Scene.profile_bars)
        self.placed = set()  # the profiles whose bars' places and colours are logged


def disc_looks(part):
    """The discs' radii (to scale, or a few points where too small to see) and species labels."""
    radii = part.radii if part.to_scale else rr.components.Radius.ui_points(picture.SMALL_DISC_POINTS)
    return {"radii": radii, "class_ids": part.labels}


class Recorder:
    """Logs a scene to `path` (and to a live viewer with `spawn`): the scalars at
    every frame, the discs, fields and histograms at every `box_every`-th frame,
    drawn as the scene's picture parameters say (`Scene.drawing`); `about` adds
    recording properties (the command line).

    The file is written beside `path` and moved there by `end()`: a run that
    fails, or whose recording cannot be written, leaves `path` as it was."""

    def __init__(
        self, path=None, spawn=False, about=None, flush_seconds=FLUSH_SECONDS, viewer=None, name=None, clickable=False
    ):
        self.path = None if path is None else Path(path)
        # A notebook's viewer (rerun.notebook.Viewer) to stream to, in place of
        # a file and a spawned viewer; `name` tells the recording apart from
        # another of the same scene and parameters in it (see recording_id).
        self.viewer, self.name = viewer, name
        # A box that reports a click anywhere in it (a background behind the discs), for the notebook's
        # clicks on empty space: rerun's viewer gives a position only where something was picked.
        self.clickable = clickable
        if viewer is not None and (path is not None or spawn):
            raise ValueError(
                "a recording streamed to a notebook's viewer is neither saved nor spawned: give viewer alone"
            )
        if self.path is not None:
            check_target(self.path, "the recording")  # before the run, so that a bad path costs nothing
        self.partial = None
        self.started = False
        self.spawn = spawn
        self.about = dict(about or {})
        self.flush_seconds = flush_seconds
        self.frames = 0
        self.beyond = 0  # frames past LATEST_TIME: on the frame timeline alone

    # ---- on the caller's thread ----
    def begin(self, scene, parts):
        """Open the recording for `scene`, whose parts are (entity prefix, scene
        of the part, its Run). rerun's stream, its file and the recording's
        fixed content are made on the recorder's thread, while the run starts."""
        self.scene = scene
        drawing = scene.drawing()
        self.every = drawing.pop("box_every")
        self.drawing = drawing
        self.parts = {
            prefix: Part(prefix, part, run, changes=scene.changes, live=scene.live is not None, **drawing)
            for prefix, part, run in parts
        }
        if self.path is not None:
            self.partial = Partial(self.path, "the recording")
        self.rec = None
        self.bars = Bars()
        self.rows = Rows()
        self.scalars = []
        self.styled = set()
        self.flushed = -math.inf  # the first frame goes out at once: a live viewer shows the start without waiting
        self.urgent = False  # whether the next frame goes out at once (see log_change)
        discs = max(part.n for part in self.parts.values())
        self.pipeline = Pipeline(
            self.handle, depth=min(max(QUEUED_BYTES // (FRAME_BYTES * discs), PIPELINE_DEPTHS[0]), PIPELINE_DEPTHS[1])
        )
        self.pipeline.put(("open", None, None))
        self.started = True

    def open(self):
        scene = self.scene
        self.rec = rr.RecordingStream("gasviz", recording_id=recording_id(scene, self.name))
        layout = blueprint(scene, list(self.parts.values()))
        if self.viewer is not None:
            self.viewer.add_recording(self.rec, blueprint=layout)
        else:
            # One set of sinks: save() and spawn() each replace the sinks before them.
            sinks = [rr.FileSink(str(self.partial.path))] if self.partial is not None else []
            if self.spawn:
                sinks.append(rr.GrpcSink(launch_viewer()))
            self.rec.set_sinks(*sinks, default_blueprint=layout)
        self.describe()
        self.annotate(scene.species)
        for part in self.parts.values():
            self.statics(part)

    def wants_events(self, prefix):
        return self.parts[prefix].collisions

    def frame(self, frame, prefix="", profiles=None):
        """Hand a frame over to the recorder's thread (waits while that is PIPELINE_DEPTHS frames behind),
        with the scene's profiles as they stand at it (Scene.profile_bars), if it draws any.
        A frame past LATEST_TIME is counted in `beyond` (see columns.time_columns)."""
        if not frame.time < LATEST_TIME:
            self.beyond += 1
        self.pipeline.put(("frame", prefix, (frame, profiles)))
        self.frames += 1

    def change(self, entry, run, frame, prefix=""):
        """A change made to `run` at `frame` (gasviz.changes.make's `entry`): logged after that frame, on
        the recorder's thread, as a line of the changes log, a marker on the energy plot at the kinetic
        energy after it and, for a setting, a step in its value (parameters/<setting>). Discs added or
        removed are drawn from the next frame on, with their radii and species as they are now."""
        simulation = run.simulation
        resized = None
        if "discs" in entry:
            resized = {
                "radii": simulation.radii,
                "species": simulation.species,
                "masses": simulation.masses,
                "names": dict(run.species),
                "positions": simulation.positions[entry["discs"]] if entry["to"] > entry["from"] else None,
            }
        # The energy after it: the run's last noted (gasviz.scenes.base.Run.energies), not summed again.
        self.pipeline.put(("change", prefix, (frame, entry, run.energies[-1][1], resized)))

    def follow(self, disc, prefix=""):
        """Draw disc `disc`'s path and velocity from the next frame on, as the scene's followed discs
        are (named FOLLOWED + its number); the notebook's kicked disc."""
        self.pipeline.put(("follow", prefix, disc))

    def end_part(self, prefix=""):
        """A part's run is over: its last frame gets a snapshot even off the box_every grid."""
        self.pipeline.put(("end", prefix, None))

    def end(self, keep=True):
        """Wait for the frames still being logged and close the recording. With
        `keep` its file goes into place (the whole run, or after an interrupt the
        run so far), without it the file is removed; a recording with no frame is
        never kept. Raises OutputError if the file could not be written (it is
        removed then, and whatever was at `path` stays)."""
        if not self.started:
            if self.partial is not None:
                self.partial.discard()
            return
        self.started = False
        dead = None  # rerun's file writer gave up (a full disk)
        error = None  # anything else raised in the recorder's thread
        try:
            self.pipeline.close()
        except RuntimeError as raised:
            dead = raised
        except Exception as raised:
            error = raised
        if self.rec is not None:  # None: the stream itself could not be made
            try:
                if dead is None:
                    self.flush()
                    self.rec.disconnect()
            except RuntimeError as raised:
                dead = raised
            if dead is not None:
                # Disconnecting the stream, collecting it, or rerun's own shutdown when Python exits
                # would wait for the dead writer for ever (every other stream is flushed as it ends).
                ABANDONED.append(self.rec)  # the command then ends without Python's teardown (gasviz.cli.main)
                rr.unregister_shutdown()
            self.rec = None
        if self.partial is None:
            if dead is not None or error is not None:
                raise error or dead
            return
        if dead is not None or error is not None or not keep or not self.frames:
            message = self.write_failure(dead) if dead is not None else None  # while the disk is still full
            self.partial.discard()
            if message is not None:
                raise OutputError(message) from None
            if error is not None:
                raise error
            return
        self.partial.commit()

    def write_failure(self, error):
        """What went wrong writing the recording, in one line."""
        folder, written = self.path.absolute().parent, self.partial.size()
        if free_bytes(self.path) < max(1 << 20, written // 100):
            return (
                f"the disk holding {folder} is full: the recording had written {written / 1e6:.1f} MB; it "
                f"was removed, and {self.path} is as it was"
            )
        return f"could not write the recording {self.path}: {error}"

    # ---- the recording's fixed content ----
    def describe(self):
        """The recording's name and properties: what was run, and how it is drawn."""
        scene, rec = self.scene, self.rec
        parameters = scene.parameters()
        rec.send_recording_name(" · ".join([scene.name, scene.started_from(), scene.quality]))
        rec.send_property(
            "scene",
            rr.AnyValues(name=scene.name, **{k: counted(scene.PARAMETERS, k, v) for k, v in parameters.items()}),
        )
        run = {
            "command": " ".join(sys.argv),
            "quality": scene.quality,
            **self.about,
            "disc_colors": self.drawing["color"],
            "fields": ", ".join(next(iter(self.parts.values())).fields) or "none",
            "collision_points": "drawn" if self.drawing["collisions"] else "not drawn",
            "box_every": self.every,
            "gasviz": gasviz.__version__,
            "date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        }
        rec.send_property("run", rr.AnyValues(**run))

    def statics(self, part):
        """Per part: the y-up frame, walls, disc radii and species, legends, styles."""
        p, rec = part.prefix, self.rec
        lx, ly = part.box
        rec.log(f"{p}box", rr.Transform3D(scale=[1.0, -1.0, 1.0]), static=True)
        strips, colours = picture.box_sides(part.box, part.simulation.periodic)
        rec.log(f"{p}box/walls", rr.LineStrips2D(strips, colors=colours), static=True)
        if not part.resizable:
            rec.log(f"{p}box/discs", rr.Points2D.from_fields(**disc_looks(part)), static=True)
        if self.clickable:  # two pixels a side, under everything drawn in the box
            rec.log(f"{p}box/background", rr.Transform3D(scale=[lx / 2.0, ly / 2.0, 1.0]), static=True)
            rec.log(
                f"{p}box/background",
                rr.Image(np.full((2, 2, 3), picture.BOX_BACKGROUND, np.uint8), draw_order=BACKGROUND_ORDER),
                static=True,
            )
        if part.floor is not None:
            rec.log(
                f"{p}box/floor",
                rr.LineStrips2D.from_fields(colors=[picture.FLOOR_COLOUR], radii=rr.components.Radius.ui_points(2.0)),
                static=True,
            )
        if part.collisions:
            rec.log(
                f"{p}box/collisions",
                rr.Points2D.from_fields(radii=rr.components.Radius.ui_points(0.6), colors=[picture.COLLISION_COLOUR]),
                static=True,
            )
        for name in part.tracked:
            self.track_style(part, name)
        if part.color == "species":
            names = list(part.species.items())
            xs = [lx * (k + 0.5) / len(names) for k in range(len(names))]
            rec.log(
                f"{p}box/legend/swatches",
                rr.Points2D(
                    [[x, -0.25 * LEGEND_DEPTH * ly] for x in xs],
                    radii=rr.components.Radius.ui_points(5.0),
                    class_ids=[s for s, _ in names],
                    show_labels=False,
                ),
                static=True,
            )
            self.labels(f"{p}box/legend/labels", part, xs, [name for _, (name, _) in names])
        elif part.color == "speed":
            self.scale(
                f"{p}box/legend",
                part,
                picture.colormap(picture.DISC_COLORMAP),
                ["0", "speed / rms now", f"{picture.RANGE_RMS:g}"],
            )
        else:
            self.scale(
                f"{p}box/legend",
                part,
                picture.colormap(picture.DISC_COLORMAP),
                ["0", "displacement in radii", f"{picture.DISPLACEMENT_RADII:g}"],
            )
        if part.grid is not None:
            part.images = Images(part.grid.shape)
            for name in part.fields:
                rec.log(f"{p}box/fields/{name}", rr.Transform3D(scale=[*part.grid.cell, 1.0]), static=True)
                rec.log(f"{p}box/fields/{name}", part.images.format, static=True)
            self.scale(
                f"{p}box/fields/legend",
                part,
                picture.colormap(picture.FIELD_COLORMAP),
                ["0", "mean", f"{picture.FIELD_TOP:g} x"],
            )
        if part.flow:
            rec.log(
                f"{p}box/flow",
                rr.Arrows2D.from_fields(colors=[picture.FLOW_COLOUR], radii=rr.components.Radius.ui_points(0.8)),
                static=True,
            )
        for s, name, _ in part.histograms:
            rec.log(f"{p}speed/{name}", self.bars.color(picture.species_colour(s)), static=True)
            if part.scene.maxwell:
                rec.log(f"{p}speed/{name}/maxwell", self.bars.color(picture.LAW_COLOUR), static=True)

    def annotate(self, species):
        """Each species label's name and colour, for the whole recording."""
        self.annotated = set(species)
        self.rec.log(
            "/",
            rr.AnnotationContext(
                [
                    rr.AnnotationInfo(id=label, label=name, color=picture.species_colour(label))
                    for label, name in species.items()
                ]
            ),
            static=True,
        )

    def start_following(self, part, name, disc, arrow_scale):
        """Follow disc number `disc` as `name` from the next frame on: its path and velocity (its arrow at
        `arrow_scale`)."""
        part.tracked[name], part.paths[name], part.arrow_scale[name] = disc, [], arrow_scale
        self.track_style(part, name)

    def track_style(self, part, name):
        """How a tracked disc's path and velocity are drawn."""
        p = part.prefix
        self.rec.log(
            f"{p}box/{name}/path",
            rr.LineStrips2D.from_fields(colors=[picture.TRACK_COLOUR], radii=rr.components.Radius.ui_points(1.0)),
            static=True,
        )
        self.rec.log(f"{p}box/{name}/velocity", rr.Arrows2D.from_fields(colors=[picture.ARROW_COLOUR]), static=True)

    def scale(self, entity, part, colormap, labels):
        """A colour bar under the box, labelled at its start, middle and end."""
        lx, ly = part.box
        rec = self.rec
        # Two rows: rerun reads an image of one row as a column.
        strip = colormap.image(np.tile(np.linspace(0.0, 1.0, colormap.levels), (2, 1)), 1.0)
        rec.log(
            f"{entity}/bar",
            rr.Transform3D(
                translation=[0.0, -0.3 * LEGEND_DEPTH * ly, 0.0],
                scale=[lx / colormap.levels, 0.1 * LEGEND_DEPTH * ly, 1.0],
            ),
            static=True,
        )
        rec.log(f"{entity}/bar", rr.Image(strip), static=True)
        # The end labels a little inside: a label is centred on its point, and views sit side by side.
        self.labels(f"{entity}/labels", part, [0.03 * lx, 0.5 * lx, 0.97 * lx], labels)

    def labels(self, entity, part, xs, texts):
        """Texts under the box's legend, at `xs` (points of no size carry them)."""
        ly = part.box[1]
        self.rec.log(
            entity,
            rr.Points2D(
                [[x, -0.55 * LEGEND_DEPTH * ly] for x in xs],
                radii=0.0,
                labels=texts,
                show_labels=True,
                colors=[picture.WALL_COLOUR],
            ),
            static=True,
        )

    # ---- on the recorder's thread ----
    def handle(self, item):
        kind, prefix, frame = item
        if kind == "open":
            self.open()
            return
        part = self.parts[prefix]
        if kind == "change":
            self.log_change(part, *frame)
        elif kind == "follow":
            name = f"{FOLLOWED}{frame}"
            if name not in part.tracked:
                self.start_following(part, name, frame, ARROW_LENGTH * part.box[0] / part.speed_range)
        elif kind == "end":
            if part.unrecorded is not None:
                self.snapshot(part, part.unrecorded)
                part.unrecorded = None
            if part.settings and part.last is not None:  # the settings' steps run on to the end
                self.scalars.append((prefix, part.last, {f"parameters/{k}": v for k, v in part.settings.items()}))
        else:
            frame, part.profiles = frame  # a frame, and the scene's profiles at it (see frame)
            if part.last is None and part.settings:  # and start from the values they begin with
                self.scalars.append((prefix, frame, {f"parameters/{k}": v for k, v in part.settings.items()}))
            part.previous, part.last = part.last, frame
            part.first = part.first or frame
            for name, i in part.tracked.items():
                part.paths[name].append(frame.positions[i])
            if frame.index % self.every == 0 or part.restyle:
                self.snapshot(part, frame)
                part.unrecorded = None
            else:
                part.unrecorded = frame
            self.scalars.append((prefix, frame, self.frame_scalars(part, frame)))
        if (kind == "frame" and self.urgent) or time.perf_counter() - self.flushed >= self.flush_seconds:
            self.flush()

    def log_change(self, part, frame, entry, energy, resized):
        p = part.prefix
        self.urgent = True  # the frame after a change, which shows it, goes out at once
        if resized is not None:
            self.resize(part, frame, entry, resized)
        text = f"t = {entry['time']:.6g}: {entry['what']} {entry['from']:.6g} -> {entry['to']:.6g}"
        for _, indexes in time_columns([frame.index], [frame.time]):
            self.rec.send_columns(f"{p}changes", indexes=indexes, columns=rr.TextLog.columns(text=[text]))
        self.scalars.append((p, frame, {"energy/changes": energy}))
        if entry["what"] in SETTINGS:  # a step: the old value at the frame before, the new at this one
            key = f"parameters/{entry['what']}"  # (rerun's plots draw one value per moment)
            if entry["what"] not in part.settings:  # a live run's first change of it: its value since the start
                self.scalars.append((p, part.first, {key: entry["from"]}))
                if not part.settings:  # and the settings' plot, from now on in the layout
                    part.settings[entry["what"]] = entry["from"]
                    self.rec.send_blueprint(blueprint(self.scene, list(self.parts.values())))
            self.scalars += [(p, part.previous or frame, {key: entry["from"]}), (p, frame, {key: entry["to"]})]
            part.settings[entry["what"]] = entry["to"]

    def resize(self, part, frame, entry, resized):
        """Discs added (numbered after the others) or removed (the others numbered again) at `frame`: the
        part's discs, where they started, the discs it follows and the species it names follow. A single
        disc added to a group the scene follows a disc of (a second projectile) is followed too."""
        old = part.n
        part.labels, part.radii, part.n = resized["species"], resized["radii"], len(resized["species"])
        if resized["positions"] is None:
            keep = np.ones(old, bool)
            keep[entry["discs"]] = False
            number = np.cumsum(keep) - 1
            part.start = part.start[keep]
            for name, i in list(part.tracked.items()):
                if not keep[i]:  # its path stays drawn to where it went; its arrow goes with it
                    del part.tracked[name]
                    self.rows.add(
                        f"{part.prefix}box/{name}/velocity",
                        frame,
                        rr.Arrows2D.from_fields(
                            origins=np.zeros((0, 2)), vectors=np.zeros((0, 2))
                        ).as_component_batches(),
                    )
                else:
                    part.tracked[name] = int(number[i])
        else:
            part.start = np.vstack([part.start, resized["positions"]])
            (added,) = entry["discs"] if len(entry["discs"]) == 1 else (None,)
            group = resized["names"][int(part.labels[added])] if added is not None else None
            if group is not None and group in part.scene.tracked:
                name = f"{group}_{sum(n == group or n.startswith(group + '_') for n in part.tracked) + 1}"
                self.start_following(part, name, added, part.arrow_scale[group])
        present = set(np.unique(part.labels).tolist())
        named = resized["names"]
        if set(named) - self.annotated:
            self.annotate(named)
        part.species = {
            s: (name, float(resized["masses"][part.labels == s][0])) for s, name in named.items() if s in present
        }
        part.restyle = True

    def frame_scalars(self, part, frame):
        return frame_scalars(part.scene, {s: name for s, (name, _) in part.species.items()}, frame, part.run)

    def snapshot(self, part, frame):
        """The discs, the collisions since the previous frame (not since the
        previous snapshot), the tracked discs, the fields and the histograms."""
        p, rows = part.prefix, self.rows
        kT = picture.temperatures(
            part.scene.temperature, frame.kinetic_energies, frame.species, [s for s, _, _ in part.histograms]
        )
        moved_bins = self.move_bins(part, kT)
        discs = {"positions": frame.positions}
        if part.restyle:  # the discs there are now (see Part.resizable)
            discs.update(disc_looks(part))
            part.restyle = False
        if part.color == "speed":
            tops = picture.colour_tops(part.tops, part.species, frame.kinetic_energies.mean())
            discs["colors"] = picture.colormap(picture.DISC_COLORMAP)(frame.speeds, tops[part.labels])
        elif part.color == "displacement":
            distance = picture.displacement(frame.positions, part.start, part.radius)
            discs["colors"] = picture.colormap(picture.DISC_COLORMAP)(distance, picture.DISPLACEMENT_RADII)
        if "colors" in discs:
            for i in part.tracked.values():  # a tracked disc keeps its species' colour
                discs["colors"][i] = picture.packed(picture.species_colour(part.labels[i]))
        rows.add(f"{p}box/discs", frame, rr.Points2D.from_fields(**discs).as_component_batches())
        points = None
        if part.collisions:
            points = frame.events.point[frame.events.kind == sim.Events.PAIR]
            drawn = points[:: -(-len(points) // COLLISION_POINTS) or 1]  # a bed at rest makes millions a frame
            rows.add(f"{p}box/collisions", frame, rr.Points2D.from_fields(positions=drawn).as_component_batches())
        if part.floor is not None:
            amplitude, omega = part.floor
            y = amplitude * math.sin(omega * frame.time)
            rows.add(
                f"{p}box/floor",
                frame,
                rr.LineStrips2D.from_fields(strips=[[[0.0, y], [part.box[0], y]]]).as_component_batches(),
            )
        for name, i in part.tracked.items():
            rows.add(
                f"{p}box/{name}/path",
                frame,
                rr.LineStrips2D.from_fields(strips=[np.array(part.paths[name])]).as_component_batches(),
            )
            v = frame.velocities[i]
            rows.add(
                f"{p}box/{name}/velocity",
                frame,
                rr.Arrows2D.from_fields(
                    origins=[frame.positions[i]],
                    vectors=[v * part.arrow_scale[name]],
                    labels=[f"{name}: speed {np.hypot(*v):.3g}"],
                ).as_component_batches(),
            )
        if part.grid is not None:
            grid = part.grid
            fields = grid.fields(frame.positions, frame.kinetic_energies, points)
            flow = (
                grid.flow(frame.positions, frame.velocities, frame.masses)
                if part.flow or "temperature" in part.fields
                else None
            )
            if "temperature" in part.fields:
                fields["temperature"] = grid.temperature(frame.positions, frame.kinetic_energies, flow)
            for name in part.fields:
                image = picture.colormap(picture.FIELD_COLORMAP).image(fields[name], picture.FIELD_TOP)
                rows.add(f"{p}box/fields/{name}", frame, part.images(image))
            if part.flow:
                thermal = picture.rms_speed(frame.masses.mean(), frame.kinetic_energies.mean())
                origins, vectors = grid.arrows(flow, thermal)
                rows.add(
                    f"{p}box/flow",
                    frame,
                    rr.Arrows2D.from_fields(origins=origins, vectors=vectors).as_component_batches(),
                )
        self.histograms(part, frame, kT, moved_bins)
        self.profiles(part, frame)

    def profiles(self, part, frame):
        """The scene's profiles at `frame` (Scene.profile_bars) as bar charts, each law's as thin bars
        inside them; where they are placed and their colours logged once."""
        p, rows, bars = part.prefix, self.rows, self.bars
        for name, profile in (part.profiles or {}).items():
            entity = f"{p}profiles/{name}"
            left, width = np.asarray(profile["left"]), float(profile["width"])
            if entity not in part.placed:
                part.placed.add(entity)
                self.rec.log(entity, [*bars.color(picture.species_colour(0)), *bars.bars_at(left, width)], static=True)
                for k, law in enumerate(profile["laws"]):  # each thinner than the one before, centred
                    fraction = STEM / (1 + k)
                    self.rec.log(
                        f"{entity}/{law}",
                        [
                            *bars.color(picture.LAW_COLOURS[k % len(picture.LAW_COLOURS)]),
                            *bars.bars_at(left + 0.5 * (1.0 - fraction) * width, fraction * width),
                        ],
                        static=True,
                    )
            rows.add(entity, frame, [bars.expected(np.asarray(profile["values"], float))])
            for law, values in profile["laws"].items():
                rows.add(f"{entity}/{law}", frame, [bars.expected(np.asarray(values, float))])

    @staticmethod
    def move_bins(part, kT):
        """Move each species' histogram range (part.tops) to 3 rms speeds at its temperature `kT`, where
        that has changed by more than BIN_STEP since it last moved; returns the species whose range moved."""
        moved_bins = set()
        for s, _, mass in part.histograms:
            top, wanted = part.tops.get(s), picture.speed_top(mass, kT[s])
            if top is None or abs(wanted - top) > picture.BIN_STEP * top:
                part.tops[s] = wanted
                moved_bins.add(s)
        return moved_bins

    def histograms(self, part, frame, kT, moved_bins):
        """Each species' speed histogram on its range (see move_bins), its bins
        where they moved, and the Maxwell law at the species' temperature
        whenever that moved."""
        p, rows, bars = part.prefix, self.rows, self.bars
        for s, name, mass in part.histograms:
            speeds = frame.speeds[part.labels == s]
            top, bins_moved = part.tops[s], s in moved_bins
            if bins_moved:
                rows.add(f"{p}speed/{name}", frame, bars.placement(top))
            rows.add(f"{p}speed/{name}", frame, [bars.counts(picture.speed_histogram(speeds, top))])
            if part.scene.maxwell and (bins_moved or moved(part.laws.get(s), kT[s])):
                law = [bars.expected(picture.maxwell_counts(int((speeds > 0).sum()), mass, kT[s], top))]
                rows.add(f"{p}speed/{name}/maxwell", frame, law + (bars.placement(top, STEM) if bins_moved else []))
                part.laws[s] = kT[s]

    def flush(self):
        """Send the rows and scalars gathered since the last flush, as columns,
        and flush the stream (which waits for the file: 3-4 ms)."""
        series = {}
        for prefix, frame, scalars in self.scalars:
            for key, value in scalars.items():
                series.setdefault((prefix, key), []).append((frame.index, frame.time, value))
        for (prefix, key), values in series.items():
            if (prefix, key) not in self.styled:
                self.style(self.parts[prefix], key)
            index, t, value = (np.array(c) for c in zip(*values))
            for rows, indexes in time_columns(index, t):
                self.rec.send_columns(prefix + key, indexes=indexes, columns=rr.Scalars.columns(scalars=value[rows]))
        self.scalars = []
        self.rows.send(self.rec)
        self.flush_stream()
        self.flushed = time.perf_counter()
        self.urgent = False

    def flush_stream(self):
        """Flush rerun's stream. Where rerun's file writer has died (a full
        disk) its flush would wait for ever: a flush that has not written a
        byte of the file in STUCK_FLUSH_SECONDS raises RuntimeError instead."""
        if self.partial is None:
            self.rec.flush()
            return
        size, since = -1, time.perf_counter()
        while True:
            try:
                self.rec.flush(timeout_sec=FLUSH_SECONDS)
                return
            except RuntimeError as error:
                if "timed out" not in str(error):
                    raise
            now = time.perf_counter()
            if self.partial.size() != size:
                size, since = self.partial.size(), now
            elif now - since > STUCK_FLUSH_SECONDS:
                raise RuntimeError(f"rerun wrote nothing to the file for {STUCK_FLUSH_SECONDS:g} s") from None

    def style(self, part, key):
        """How a scalar series is drawn, logged once: named by the scene (or by
        its last path part); in a species' colour where that part names one,
        and grey for a total."""
        self.styled.add((part.prefix, key))
        last = key.rpartition("/")[2]
        if key == "energy/changes":
            self.rec.log(
                part.prefix + key,
                rr.SeriesPoints(
                    names=["changes"], markers=["diamond"], colors=[picture.CHANGE_COLOUR], marker_sizes=[6.0]
                ),
                static=True,
            )
            return
        labels = {name: s for s, (name, _) in part.species.items()}
        colour = (
            picture.species_colour(labels[last])
            if last in labels
            else (picture.TOTAL_COLOUR if last == "total" else None)
        )
        self.rec.log(
            part.prefix + key,
            rr.SeriesLines(names=[part.scene.series.get(key, last)], colors=None if colour is None else [colour]),
            static=True,
        )
