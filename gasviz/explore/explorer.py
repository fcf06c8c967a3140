"""The notebook app: a scene's parameters as widgets, the viewer inline.

Each run streams into rerun's notebook viewer with the recording and layout of
`gasviz <scene>`; a new run opens a recording beside the last one. Picking a
disc in the viewer tells its story in the panel under it (species, mass,
radius, collisions, speed and energy against time) and draws its path into
the recording; moving the viewer's time shows that frame's numbers. What the
panel shows is kept from the run as it goes: nothing is simulated again.
While a run goes on, the controls of gasviz.explore.live change it from its next
frame, and a click in the box acts there (docs/live.md). The methods the
controls and the viewer's callbacks call (`run`, `select`, `at_time`,
`change`, `click`, `pause`, `resume`, `stop`, `session`) are public, so a
notebook or a test drives the app without a browser.
"""

import concurrent.futures
import json
import math
import os
import queue
import threading
import time
import types
from pathlib import Path

# rerun's notebook viewer loads its code from app.rerun.io unless told otherwise;
# the installed package holds the same files: serve them from this machine, so
# that the notebook works offline (set RERUN_NOTEBOOK_ASSET to a URL yourself
# where the browser runs on another machine than the kernel).
os.environ.setdefault("RERUN_NOTEBOOK_ASSET", "serve-local")

try:
    import ipywidgets as widgets
    import rerun.notebook as rrn

    if not rrn.HAS_NOTEBOOK:
        raise ModuleNotFoundError("rerun-notebook")
except ModuleNotFoundError:
    raise ModuleNotFoundError('gasviz.explore needs the notebook extra: pip install -e ".[notebook]"') from None

import numpy as np
import rerun as rr


from .controls import LABELLED, as_text, control, in_background, log_span, value_of
from .live import LiveControls
from .logs import PartLog, RunLog, toml_value
from .pictures import story_plot
from ..recording.picture import species_colour
from ..recording.record import FOLLOWED, Recorder
from ..scenes import SCENES, run_scene
from ..scenes.base import QUALITIES
from ..scenes.running import RunInterrupted, load_engine, progress_of
from ..scenes.parameters import declared, renamed

VIEWER_HEIGHT = 620
STORY_ENTITY = "story"  # under a part's box: the picked disc's path
# Runs whose frames the panel keeps (16 bytes a disc a frame: 3 MB for the
# study's crater, 80 MB for 50 000 discs over 100 frames); the viewer keeps
# older recordings, their stories are gone.
KEPT_RUNS = 4
PROGRESS_RATE = 10.0  # progress bar updates a second, at most


def scene_of(scene):
    """A Scene class from a class, a built-in scene's name or a scene file's path."""
    if isinstance(scene, type):
        return scene
    if isinstance(scene, str) and scene in SCENES:
        return SCENES[scene]
    path = Path(scene)
    if path.suffix == ".toml":
        from ..scenes.from_file import scene_class

        return scene_class(path)
    raise ValueError(f"scene must be one of {', '.join(SCENES)}, a scene file (.toml) or a Scene class, got {scene!r}")


class Explorer:
    """An ipywidgets app for one scene (a class, a name in gasviz.scenes.SCENES,
    or a scene file's path); `parameters` set the controls' first values.
    Display it (the last line of a cell) for the controls, the Run button, the
    progress bar, the viewer and the panel."""

    def __init__(self, scene, quality="standard", width="auto", height=VIEWER_HEIGHT, **parameters):
        self.scene_class = scene_of(scene)
        first = self.scene_class(quality, **parameters)  # bad values fail here, with the parameter's name
        # Now, not when Run is pressed (compiled once for each kind, on its first use after installing).
        load_engine(first.kernels(), print)
        self.given = renamed(self.scene_class.PARAMETERS, parameters)
        self.quality = widgets.Dropdown(
            options=list(QUALITIES),
            value=quality,
            description="quality",
            tooltip=self.scene_class.preset_help(),
            **LABELLED,
        )
        shown = self.scene_class.resolved(quality, self.given)
        self.controls = {p.name: control(p, shown[p.name]) for p in self.scene_class.PARAMETERS}
        self.quality.observe(self._preset, names="value")
        self.button = widgets.Button(description="Run", button_style="primary", icon="play")
        self.button.on_click(lambda _: in_background(self.button, self.status, self._run_for_button, "gasviz-run"))
        self.progress = widgets.FloatProgress(
            value=0.0, min=0.0, max=1.0, description="progress", layout=widgets.Layout(width="460px")
        )
        self.status = widgets.HTML()
        self.viewer = rrn.Viewer(width=width, height=height)
        self.viewer.on_event(self._on_event)
        self.facts = widgets.HTML("<i>Pick a disc in the viewer to read its story.</i>")
        self.frame_numbers = widgets.HTML()
        self.plot = widgets.Image(format="png", layout=widgets.Layout(max_width="720px"))
        self.panel = widgets.VBox([self.facts, self.frame_numbers, self.plot])
        self.runs = []  # the last KEPT_RUNS, the newest last
        self.current = None  # the run the panel shows
        self.picked = None  # (part prefix, disc index)
        self.time = None  # the viewer's simulated time, None: the run's end
        self.started = 0  # runs made, for their names
        self.timeline = "sim_time"  # the viewer's, as its last TimelineChangeEvent said
        self._busy = threading.Lock()
        self._live = None  # the queue of changes to the run going on (see change)
        self._running = None  # the prefix of the part running
        self._recorder = None  # the run's recorder, which draws a kicked disc's path from then on
        self._going = threading.Event()  # cleared by pause: the run waits at its next frame
        self._stopping = threading.Event()  # set by stop: the run ends at its next frame
        self._started = None  # a run begun by start(): its thread and what it ended with
        self.live = LiveControls(self)

    # ---- what the callbacks call ----
    def values(self):
        """The parameters the controls show, by name."""
        return {p.name: value_of(p, self.controls[p.name]) for p in self.scene_class.PARAMETERS}

    def run(self, **changes):
        """Run the scene with the controls' values (and `changes`, which the
        controls then show) into a new recording in the viewer; returns its summary."""
        if not self._busy.acquire(blocking=False):
            raise RuntimeError("a run is going on: wait for it to end")
        try:
            return self._run(renamed(self.scene_class.PARAMETERS, changes))
        finally:
            self._busy.release()

    def start(self, paused=False, **changes):
        """Begin a run as `run` does, on a thread of its own, and return once it has reached its first
        frame: from then on `change`, `click`, `pause`, `resume` and `stop` act on it. With `paused` it
        is held at that frame (what is asked for meanwhile is made when `resume` lets it go on), so that
        a run over in a fraction of a second can be acted on too. `wait` returns its summary. A run that
        cannot start (a bad value, say) raises here."""
        if not self._busy.acquire(blocking=False):
            raise RuntimeError("a run is going on: wait for it to end")
        begun, outcome = threading.Event(), {}

        def work():
            try:
                outcome["summary"] = self._run(renamed(self.scene_class.PARAMETERS, changes), paused, begun)
            except BaseException as error:  # handed to whoever waits for it
                outcome["error"] = error
            finally:
                self._busy.release()
                begun.set()  # a run that ended (or failed) before its first frame

        thread = threading.Thread(target=work, name="gasviz-start", daemon=True)
        self._started = (thread, outcome)
        thread.start()
        begun.wait()
        if "error" in outcome:
            raise outcome["error"]

    def wait(self, timeout=None):
        """Wait for the run `start` began to end (at most `timeout` seconds: TimeoutError past it) and
        return its summary, or raise what it raised."""
        if self._started is None:
            raise RuntimeError("no run was begun with start()")
        thread, outcome = self._started
        thread.join(timeout)
        if thread.is_alive():
            raise TimeoutError(f"the run is still going on after {timeout:g} s")
        if "error" in outcome:
            raise outcome["error"]
        return outcome["summary"]

    def change(self, what, value):
        """Change the run going on from its next frame: `what` one of restitution, wall_restitution
        or tc (`value`: the new setting), heat ({"factor": f, "group": a group's name, or left out
        for every disc}), kick ({"disc": k, "factor": f}), add (a group's table: {"name", "positions",
        "radius", "mass", "velocity"}, say) or remove ({"discs": [k, ...]} or {"group": name}), as a
        scene file's [[change]] says them.
        A bad value, or no run going on, is refused at once with a ValueError or RuntimeError saying so.
        Returns a concurrent.futures.Future: its result() is what the change did as the summary lists
        it ({time, what, from, to}), or raises why the run could not take it (a disc added onto
        another: ValueError; the run ended before its next frame: RuntimeError). Either way the run's
        summary lists it, under changes or changes_not_made."""
        from ..scenes.changes import changes_of, check

        self._live_run()
        live = self._live
        (change,) = changes_of([{"at": 0.0, what: value}], "the change")
        change["where"] = f"the change ({what})"
        scene, run = self.current.scene, self.current.run
        # Checked against the run as it stands (discs added or removed so far), not as it began.
        check(
            [change],
            types.SimpleNamespace(
                name=scene.name, species=dict(run.species), n=run.simulation.n, no_removal=scene.no_removal
            ),
        )
        future = concurrent.futures.Future()
        future.add_done_callback(lambda done: self.live.failed(done.exception()) if done.exception() else None)
        live.put({**{key: change[key] for key in ("what", "value", "given", "where")}, "future": future})
        return future

    def pause(self):
        """Hold the run going on at its next frame (the changes asked for meanwhile are made when it goes on)."""
        self._live_run()
        self._going.clear()

    def resume(self):
        """Let a paused run go on."""
        self._live_run()
        self._going.set()

    def stop(self):
        """End the run going on at its next frame; its recording and summary (with "interrupted": where it
        stopped) are kept, and `run` returns that summary."""
        self._live_run()
        self._stopping.set()
        self._going.set()

    def click(self, x, y, disc=None, part=""):
        """What a click in the viewer's box at (x, y) (the box's coordinates) on `disc` (or on none) does
        to the run going on: where the scene adds discs at a click (the crater: a projectile like the
        first, falling from above the point) it adds them; in a gas, the disc clicked is kicked (its
        velocity times the panel's kick factor), its path drawn from the next frame on and its story
        told. Returns the change asked for, as `change` takes it, and what `change` returned: (what,
        value, future)."""
        self._live_run()
        if part != self._running:
            raise ValueError(
                f"a click acts on the simulation running ({self._running.strip('/') or 'the scene'}),"
                f" not on {part.strip('/') or 'the scene'}"
            )
        table = self.current.part(part).scene.added_at(x, y)
        if table is not None:
            return "add", table, self.change("add", table)
        if disc is None:
            raise ValueError("a click in a gas acts on a disc: click on one")
        kick = {"disc": int(disc), "factor": self.live.kick_factor.value}
        future = self.change("kick", kick)
        self._recorder.follow(int(disc), part)
        self.select(int(disc), part)
        return "kick", kick, future

    def _live_run(self):
        if self._live is None or self.current is None:
            raise RuntimeError("no run is going on: a change acts on a run from its next frame")

    def session(self):
        """The last run as a session file (docs/scenes.md): its scene, its parameters, every change
        made, each at the time it took effect, and where it was stopped, if it was. `gasviz run`
        replays it bit for bit, to the frame it stopped at."""
        if not self.runs or self.runs[-1].summary is None:
            raise RuntimeError("no run has ended yet")
        log = self.runs[-1]
        if log.scene.name not in SCENES or type(log.scene) is not SCENES[log.scene.name]:
            raise ValueError("a session replays a built-in scene; for a scene file, add [[change]] tables to it")
        runs = log.summary["runs"]
        if len(runs) > 1 and any("changes" in run for run in runs):
            # Live, a change acts on the simulation running; a session's change acts on each one.
            raise ValueError(
                f"the {log.scene.name} scene runs {len(runs)} simulations, and a change made live "
                f"acted on one of them: no session replays that"
            )
        lines = [f"scene = {json.dumps(log.scene.name)}", "", "[parameters]"]
        lines += [f"{name} = {toml_value(value)}" for name, value in log.parameters.items() if value is not None]
        stopped = log.summary.get("interrupted")
        if stopped is not None and stopped.get("frame") is not None:
            lines += ["", f"[stop]  # stopped at t = {stopped['simulated_time']!r}", f"frame = {stopped['frame']}"]
            if len(runs) > 1:
                lines.append(f"run = {json.dumps(stopped['run'])}")
        for change in log.made:
            lines += [
                "",
                "[[change]]",
                f"at = {toml_value(change['at'])}",
                f"{change['what']} = {toml_value(change['given'])}",
            ]
        return "\n".join(lines) + "\n"

    def select(self, disc, part=""):
        """Tell the story of `disc` of the shown run's part `part` in the panel,
        and draw its path into the recording: a disc the scene follows by name
        (the crater's "projectile", a scene file's group of one disc), or any
        disc by its index in the scene (what a click in the viewer gives)."""
        log = self._shown()
        record = log.part(part)
        n = len(record.positions[record.index_at(self.time)])  # the discs at the panel's frame
        tracked = record.scene.tracked
        if isinstance(disc, str):
            if disc not in tracked:
                names = ", ".join(repr(name) for name in tracked) or "none"
                raise ValueError(
                    f"disc must be a disc's index or the name of one the scene follows ({names}), got {disc!r}"
                )
            disc = tracked[disc]
        if not (isinstance(disc, (int, np.integer)) and 0 <= disc < n):
            raise ValueError(f"disc must be a whole number from 0 to {n - 1}, got {disc!r}")
        self.picked = (part, int(disc))
        self._draw_path(log, part, int(disc))
        self._refresh()
        return self.story()

    def at_time(self, t):
        """Show the frame at simulated time t (the last at or before it): its
        energies per species and the scene's own numbers (those of the picked
        disc's part, else the first part's), and the picked disc's story to
        then. Returns that frame's numbers and its time."""
        self.time = float(t)
        self._refresh()
        record = self._panel_part()
        k = record.index_at(self.time)
        return dict(record.scalars[k], time=float(record.times[k]))

    def story(self):
        """The picked disc's story as numbers (None if none is picked): species,
        mass, radius, where it stands at the panel's time ("now": time, speed,
        kinetic energy, collisions so far, as plain numbers), and at every
        frame up to then its time, position, speed, kinetic energy and
        collisions so far (arrays)."""
        if self.picked is None:
            return None
        part, i = self.picked
        record = self._shown().part(part)
        end = record.index_at(self.time) + 1
        # From the first frame it is in (a disc added as the run went is not in those before).
        frames = slice(next(k for k in range(end) if len(record.positions[k]) > i), end)
        velocity = np.array([v[i] for v in record.velocities[frames]], dtype=float)
        speed = np.hypot(velocity[:, 0], velocity[:, 1])
        collisions = np.array([c[i] for c in record.collisions[frames]], dtype=np.int64)
        energy = 0.5 * float(record.masses[i]) * speed**2
        times = np.array(record.times[frames], dtype=float)
        return {
            "disc": i,
            "part": part,
            "species": record.named[int(record.species[i])],
            "mass": float(record.masses[i]),
            "radius": float(record.radii[i]),
            "now": {
                "time": float(times[-1]),
                "speed": float(speed[-1]),
                "kinetic_energy": float(energy[-1]),
                "collisions": int(collisions[-1]),
            },
            "time": times,
            "path": np.array([p[i] for p in record.positions[frames]]),
            "speed": speed,
            "kinetic_energy": energy,
            "collisions": collisions,
        }

    # ---- the app ----
    def _ipython_display_(self):
        from IPython.display import display

        grid = widgets.GridBox(
            [self.quality, *self.controls.values()], layout=widgets.Layout(grid_template_columns="repeat(2, 480px)")
        )
        title = f"<b>{self.scene_class.name}</b>: {(self.scene_class.__doc__ or '').splitlines()[0]}"
        display(
            widgets.VBox(
                [widgets.HTML(title), grid, widgets.HBox([self.button, self.progress]), self.status, self.live.box]
            )
        )
        self.viewer.display()
        display(self.panel)

    def _run(self, changes, paused=False, begun=None):
        """A run (see `run`); with `begun` (a threading.Event) set at its first frame, held there while
        `paused`."""
        for name, value in changes.items():
            self._show(name, value)
        values = self.values()
        scene = self.scene_class(self.quality.value, **values)
        self.started += 1
        log = RunLog(scene, name=f"explore-{self.started}")
        log.parameters = values
        scene.live = queue.Queue()
        parts = dict(scene.parts())
        self.runs = [*self.runs[-(KEPT_RUNS - 1) :], log]
        fraction = progress_of(scene)[0]
        self.progress.value = 0.0
        self.status.value = f"running {scene.name} ({self.started})…"

        def observer(frame, run, prefix):
            if prefix not in log.parts:
                log.parts[prefix] = PartLog(prefix, parts[prefix], run.simulation)
                log.made = run.made  # the changes made to it, as they are made
                if self.current is not log:  # the panel follows the new run from its first frame
                    self.current, self.picked, self.time = log, None, None
                self._running = prefix
                self.live.running(run.simulation, parts[prefix], run.species)
            log.run = run
            log.parts[prefix].add(frame, run)
            if begun is not None:
                begun.set()  # start() returns: the run can be acted on from here
            self._going.wait()  # paused: hold here
            if self._stopping.is_set():
                raise KeyboardInterrupt  # the run ends as an interrupted one: its recording and summary kept

        shown = [-math.inf]

        def progress(simulation):
            # At most PROGRESS_RATE updates a second: each is a message to the browser, and a flood of them
            # holds up the others (a button enabled, the viewer's data).
            now = time.perf_counter()
            if now - shown[0] >= 1.0 / PROGRESS_RATE:
                shown[0] = now
                self.progress.value = min(max(fraction(simulation), 0.0), 1.0)

        self._recorder = Recorder(viewer=self.viewer, name=log.name, clickable=True)
        (self._going.clear if paused else self._going.set)()
        self._stopping.clear()
        self._live = scene.live
        for widget in self._setup_widgets():
            widget.disabled = True
        stopped = None
        try:
            log.summary = run_scene(scene, recorder=self._recorder, observer=observer, progress=progress)
        except RunInterrupted as interrupted:
            if not self._stopping.is_set():
                raise
            log.summary, stopped = interrupted.summary, interrupted.summary["interrupted"]
        finally:
            self._live = self._running = self._recorder = None
            self.live.idle()
            for widget in self._setup_widgets():
                widget.disabled = False
        self.progress.value = 1.0 if stopped is None else self.progress.value
        pairs = sum(run["pair_collisions"] for run in log.summary["runs"])
        ended = "" if stopped is None else f"stopped at t = {stopped['simulated_time']:.4g}, "
        late = sum(len(run.get("changes_not_made", ())) for run in log.summary["runs"])
        ended += f"{late} change{'s' * (late > 1)} not made (the summary says why), " if late else ""
        self.status.value = f"run {self.started}: {ended}{pairs:,} pair collisions, {log.summary['wall_time']:.1f} s"
        self._refresh()
        return log.summary

    def _setup_widgets(self):
        """The controls that set a run up: greyed out while one goes on (see gasviz.explore.live)."""
        return [self.quality, *self.controls.values()]

    def _run_for_button(self):
        self.run()  # the status line says how it went

    def _on_event(self, event):
        # The viewer's events name the recording they come from: the panel follows it (if still kept).
        log = next((log for log in self.runs if log.recording_id == event.recording_id and log.parts), None)
        if log is None:
            return
        if log is not self.current:
            self.current, self.picked, self.time = log, None, None
        if isinstance(event, rrn.SelectionChangeEvent):
            for item in event.items:
                path = getattr(item, "entity_path", "").strip("/")
                prefix, inside, _ = path.partition("box/")
                if not (isinstance(item, rrn.EntitySelectionItem) and inside and prefix in log.parts):
                    continue
                disc = item.instance_id if path == f"{prefix}box/discs" else followed(log.part(prefix), path)
                if (
                    self._live is not None
                    and log is self.current
                    and prefix == self._running
                    and item.position is not None
                ):
                    try:
                        self.click(*box_point(item.position), disc=disc, part=prefix)
                    except (ValueError, RuntimeError) as error:
                        self.live.failed(error)
                    return
                if disc is not None:
                    self.select(disc, prefix)
                    return
        elif isinstance(event, (rrn.TimeUpdateEvent, rrn.TimelineChangeEvent)):
            self.at_time(self._simulated_time(event))

    def _simulated_time(self, event):
        """The viewer's time as simulated time: sim_time comes in nanoseconds, frame as an index."""
        self.timeline = getattr(event, "timeline", None) or self.timeline
        if self.timeline == "frame":
            times = self._panel_part().times
            return times[min(max(int(event.time), 0), len(times) - 1)]
        return event.time * 1e-9

    def _show(self, name, value):
        """Set the control of parameter `name` to `value` (checked: a bad one
        raises, naming it; a slider widens to take one beyond its ends)."""
        parameter = declared(self.scene_class.PARAMETERS, name)
        if parameter is None:
            names = ", ".join(p.name for p in self.scene_class.PARAMETERS)
            raise TypeError(f"{self.scene_class.__name__} has no parameter {name!r}; it has {names}")
        value = parameter.check(value)
        widget = self.controls[name]
        if isinstance(widget, widgets.Text):
            widget.value = as_text(value)
            return
        if isinstance(widget, widgets.FloatLogSlider):
            low, high = log_span(parameter, value)
            widget.min, widget.max = min(widget.min, low), max(widget.max, high)
        elif isinstance(widget, (widgets.FloatSlider, widgets.IntSlider)):
            widget.min, widget.max = min(widget.min, value), max(widget.max, value)
        widget.value = value

    def _preset(self, change):
        """A new quality shows its preset's values for what either preset sets, where nothing was given."""
        cls = self.scene_class
        shown = cls.resolved(change["new"], self.given)
        for name in (set(cls.PRESETS[change["old"]]) | set(cls.PRESETS[change["new"]])) - set(self.given):
            self._show(name, shown[name])

    def _shown(self):
        if self.current is None:
            raise RuntimeError("nothing has run yet: press Run, or call run()")
        return self.current

    def _panel_part(self):
        """The part whose frame numbers the panel shows: the picked disc's, else the first."""
        log = self._shown()
        return log.part(self.picked[0]) if self.picked is not None else next(iter(log.parts.values()))

    def _draw_path(self, log, part, i):
        """The picked disc's path so far at every frame, into the run's recording
        (a stream of the same recording id joins it in the viewer)."""
        record = log.part(part)
        rec = rr.RecordingStream("gasviz", recording_id=log.recording_id)
        self.viewer.add_recording(rec)
        colour = species_colour(int(record.species[i]))
        frames = len(record.times)
        path = np.array([p[i] for p in record.positions[:frames]])
        entity = f"{part}box/{STORY_ENTITY}"
        # At every frame's time: the last logged at a time wins, so a new pick replaces the one before.
        for k, t in enumerate(record.times[:frames]):
            rec.set_time("frame", sequence=k)
            rec.set_time("sim_time", duration=t)
            rec.log(f"{entity}/path", rr.LineStrips2D([path[: k + 1]], colors=[[255, 255, 255]], radii=[-1.5]))
            rec.log(
                f"{entity}/disc",
                rr.Points2D([path[k]], radii=[float(record.radii[i]) * 1.6], colors=[colour], labels=[f"disc {i}"]),
            )
        rec.disconnect()

    def _refresh(self):
        record = self._panel_part()
        k = record.index_at(self.time)
        where = f" of {record.prefix.strip('/')}" if record.prefix else ""
        self.frame_numbers.value = f"<b>t = {record.times[k]:.4g}</b> (frame {k}{where}): " + ", ".join(
            f"{name} {value:.4g}" for name, value in record.scalars[k].items()
        )
        story = self.story()
        if story is None:
            self.facts.value = "<i>Pick a disc in the viewer to read its story.</i>"
            self.plot.value = b""
            return
        self.facts.value = (
            f"<b>disc {story['disc']}</b>{where}: "
            f"{story['species']}, mass {story['mass']:.4g}, radius {story['radius']:.4g}; at t = "
            f"{story['time'][-1]:.4g}: speed {story['speed'][-1]:.4g}, kinetic energy "
            f"{story['kinetic_energy'][-1]:.4g}, <b>{story['collisions'][-1]}</b> collisions so far "
            f"(with discs and walls)"
        )
        self.plot.value = story_plot(story)


def followed(part, path):
    """The disc whose drawing `path` is (a followed disc's path, arrow or label: the crater's projectile,
    or a kicked disc, record.FOLLOWED + its number), if it is one."""
    name = path[len(part.prefix) :].removeprefix("box/").partition("/")[0]
    if name in part.scene.tracked:
        return part.scene.tracked[name]
    number = name.removeprefix(FOLLOWED)
    return int(number) if name.startswith(FOLLOWED) and number.isdigit() else None


def box_point(position):
    """A point the viewer picked (in its view's coordinates, under the box's flip of y) in the box's."""
    return float(position[0]), -float(position[1])


__all__ = ["Explorer"]
