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

import sim

from . import picture
from ..scenes.changes import SETTINGS
from .columns import LATEST_TIME, Bars, Rows, time_columns
from ..files import OutputError, Partial, check_target, free_bytes
from .layout import blueprint
from .part import ARROW_LENGTH, Part, disc_looks, frame_scalars, moved
from .pipeline import Pipeline
from . import statics
from ..resources import QUEUED_BYTES

FOLLOWED = "disc_"  # a disc followed from a frame on (the notebook's kicked one) is drawn as disc_<number>
FLUSH_SECONDS = 0.5  # wall time between flushes: a live viewer updates twice a second; a killed run keeps all but these
COLLISION_POINTS = 50_000  # the most collision points a frame draws (the study's scenes make under 15 000)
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
VIEWER_PORT = 9876  # rerun's default
# While a recording goes on, a thread waiting for the GIL gets it after this long at most (Python's
# default is 5 ms). The engine lets go of the GIL inside its kernels and needs it back in between, a few
# times a frame; with the recorder's thread busy in Python, each of those waits cost up to 5 ms.
SWITCH_SECONDS = 0.001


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
        self.cpu = 0.0  # seconds of CPU the recorder's thread has worked (the stream's own threads aside)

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
        self.switch = sys.getswitchinterval()
        sys.setswitchinterval(SWITCH_SECONDS)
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
        statics.describe(self.rec, scene, self.drawing, self.every, self.about, self.parts)
        self.annotate(scene.species)
        for part in self.parts.values():
            statics.draw_part(self.rec, part, self.bars, self.clickable)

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
        sys.setswitchinterval(self.switch)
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

    # ---- the recording's fixed content (gasviz.recording.statics), and what is added to it later ----
    def annotate(self, species):
        """Each species label's name and colour, for the whole recording (again when a change adds one)."""
        self.annotated = set(species)
        statics.annotate(self.rec, species)

    def start_following(self, part, name, disc, arrow_scale):
        """Follow disc number `disc` as `name` from the next frame on: its path and velocity (its arrow at
        `arrow_scale`)."""
        part.tracked[name], part.paths[name], part.arrow_scale[name] = disc, [], arrow_scale
        statics.track_style(self.rec, part, name)

    # ---- on the recorder's thread ----
    def handle(self, item):
        cpu = time.thread_time()
        try:
            self.draw(item)
        finally:
            self.cpu += time.thread_time() - cpu

    def draw(self, item):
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
