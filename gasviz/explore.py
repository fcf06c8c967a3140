"""Exploring a scene in a notebook: its parameters as widgets, the viewer inline.

    from gasviz.explore import Explorer
    Explorer("crater", n=800)      # a control per parameter, Run, the viewer below

Each run streams into rerun's notebook viewer with the recording and layout of
`gasviz <scene>`; a new run opens a recording beside the last one. Picking a
disc in the viewer tells its story in the panel under it (species, mass,
radius, collisions, speed and energy against time) and draws its path into
the recording; moving the viewer's time shows that frame's numbers. What the
panel shows is kept from the run as it goes: nothing is simulated again.
The methods the viewer's callbacks call (`run`, `select`, `at_time`) are
public, so a notebook or a test drives the app without a browser.
"""

import io
import math
import os
import threading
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

import sim

from .picture import species_colour
from .record import Recorder, recording_id
from .scenes import SCENES, run_scene
from .scenes.base import QUALITIES
from .scenes.checks import ParameterError
from .scenes.parameters import resolve

# A slider spans at most this ratio of its parameter's default either way
# where the declared range is open or wider (mass 1e-6 to 1e6, say).
SLIDER_DECADES = 3
SLIDER_STEPS = 1000
INT_SLIDER_MOST = 10_000  # a count with a wider range gets a box, not a slider
VIEWER_HEIGHT = 620
STORY_ENTITY = "story"  # under a part's box: the picked disc's path


def scene_of(scene):
    """A Scene class from a class, a built-in scene's name or a scene file's path."""
    if isinstance(scene, type):
        return scene
    if isinstance(scene, str) and scene in SCENES:
        return SCENES[scene]
    path = Path(scene)
    if path.suffix == ".toml":
        from .scenes.from_file import scene_class

        return scene_class(path)
    raise ValueError(f"scene must be one of {', '.join(SCENES)}, a scene file (.toml) or a Scene class, "
                     f"got {scene!r}")


def label_of(parameter):
    return parameter.name.replace("_", " ") + (f" ({parameter.unit})" if parameter.unit else "")


def control(parameter, value):
    """The widget for one declared parameter, showing `value`: a slider over the
    parameter's range for a number (logarithmic where it spans decades), a
    choice for a choice, a box for a flag, text for a list or an optional value."""
    common = dict(description=label_of(parameter), tooltip=parameter.described(),
                  style={"description_width": "190px"}, layout=widgets.Layout(width="470px"))
    kind = parameter.kind
    if kind == "choice":
        return widgets.Dropdown(options=list(parameter.choices), value=value, **common)
    if kind == "flag":
        return widgets.Checkbox(value=bool(value), indent=False, **common)
    if kind == "numbers" or parameter.optional:
        text = "" if value is None else ", ".join(f"{v:g}" for v in np.atleast_1d(value))
        return widgets.Text(value=text, placeholder="default" if parameter.optional else "", **common)
    if kind == "count":
        low, high = int(parameter.low), int(min(parameter.high, 2**31 - 1))
        if high - low <= INT_SLIDER_MOST:
            return widgets.IntSlider(value=value, min=low, max=high, **common)
        return widgets.BoundedIntText(value=value, min=low, max=high, **common)
    low, high = parameter.low, parameter.high
    if math.isfinite(high) and (low < 0 or (low == 0 and parameter.low_included) or
                                (low > 0 and high / low <= 10 ** SLIDER_DECADES)):
        # A closed range of a few decades (restitution 0 to 1): the whole of it, linear.
        low += 0.0 if parameter.low_included else (high - low) / SLIDER_STEPS
        slider = widgets.FloatSlider(min=low, max=high, step=(high - low) / SLIDER_STEPS, readout_format=".3g",
                                     **common)
        slider.value = value  # after the ends: given with them, it is clamped to the default ends first
        return slider
    if value > 0 and low >= 0:
        # Decades either side of the value, on a logarithmic scale (a mass ratio, a speed).
        low = math.log10(max(low, value * 10.0 ** -SLIDER_DECADES))
        high = math.log10(min(high, value * 10.0 ** SLIDER_DECADES))
        slider = widgets.FloatLogSlider(base=10, min=low, max=high, step=(high - low) / SLIDER_STEPS,
                                        readout_format=".3g", **common)
        slider.value = value  # after the ends: given with them, it is clamped to the default ends first
        return slider
    # A value no logarithmic scale reaches (t_c = 0: off): typed.
    return widgets.BoundedFloatText(value=value, min=max(low, -1e300), max=min(high, 1e300), **common)


def value_of(parameter, widget):
    """What a control says, as the parameter takes it (text read as numbers)."""
    if isinstance(widget, widgets.Text):
        text = widget.value.strip()
        if not text:
            return None
        try:
            numbers = [float(part) for part in text.replace(";", ",").split(",") if part.strip()]
        except ValueError:
            raise ParameterError(f"{{{parameter.name}}} must be numbers separated by commas, got {text!r}",
                                 parameter.name) from None
        return numbers if parameter.kind == "numbers" else numbers[0]
    return widget.value


class PartLog:
    """What the panel needs of one simulation, frame by frame, kept as the run goes."""

    def __init__(self, scene, simulation):
        self.scene = scene
        self.masses = simulation.masses
        self.radii = simulation.radii
        self.species = simulation.species
        self.times, self.positions, self.velocities, self.collisions, self.numbers = [], [], [], [], []

    def add(self, frame, run):
        self.times.append(frame.time)
        self.positions.append(frame.positions.astype(np.float32))
        self.velocities.append(frame.velocities.astype(np.float32))
        self.collisions.append(run.simulation.collision_counts.astype(np.int32))
        energy = np.bincount(frame.species, weights=frame.kinetic_energies, minlength=max(self.scene.species) + 1)
        numbers = {"energy/total": float(energy.sum())}
        numbers.update({f"energy/{name}": float(energy[s]) for s, name in self.scene.species.items()})
        numbers.update({k: float(v) for k, v in self.scene.observe(frame, run).items()})
        self.numbers.append(numbers)

    def index_at(self, t):
        """The last frame at or before simulated time t (the first, before it)."""
        return max(int(np.searchsorted(self.times, t, side="right")) - 1, 0)


class RunLog:
    """One run of the explorer: its scene, recording, summary and each part's log."""

    def __init__(self, scene, name):
        self.scene = scene
        self.name = name
        self.recording_id = recording_id(scene, name)
        self.parts = {}
        self.summary = None


class Explorer:
    """An ipywidgets app for one scene (a class, a name in gasviz.scenes.SCENES,
    or a scene file's path); `parameters` set the controls' first values.
    Display it (the last line of a cell) for the controls, the Run button, the
    progress bar, the viewer and the panel."""

    def __init__(self, scene, quality="standard", width="auto", height=VIEWER_HEIGHT, **parameters):
        self.scene_class = scene_of(scene)
        self.scene_class(quality, **parameters)  # bad values fail here, with the parameter's name
        sim.load_kernels()  # now, not when Run is pressed (compiled once, on the first use after installing)
        self.given = dict(parameters)
        self.quality = widgets.Dropdown(options=list(QUALITIES), value=quality, description="quality",
                                        tooltip=self.scene_class.preset_help(),
                                        style={"description_width": "190px"}, layout=widgets.Layout(width="470px"))
        shown = self._resolved(quality)
        self.controls = {p.name: control(p, shown[p.name]) for p in self.scene_class.PARAMETERS}
        self.quality.observe(self._preset, names="value")
        self.button = widgets.Button(description="Run", button_style="primary", icon="play")
        self.button.on_click(lambda _: self._run_in_background())
        self.progress = widgets.FloatProgress(value=0.0, min=0.0, max=1.0, description="progress",
                                              layout=widgets.Layout(width="460px"))
        self.status = widgets.HTML()
        self.viewer = rrn.Viewer(width=width, height=height)
        self.viewer.on_event(self._on_event)
        self.facts = widgets.HTML("<i>Pick a disc in the viewer to read its story.</i>")
        self.frame_numbers = widgets.HTML()
        self.plot = widgets.Image(format="png", layout=widgets.Layout(max_width="720px"))
        self.panel = widgets.VBox([self.facts, self.frame_numbers, self.plot])
        self.runs = []
        self.picked = None  # (part prefix, disc index)
        self.time = None  # the viewer's simulated time, None: the run's end
        self._busy = threading.Lock()

    # ---- what the callbacks call ----
    def values(self):
        """The parameters the controls show, by name."""
        return {p.name: value_of(p, self.controls[p.name]) for p in self.scene_class.PARAMETERS}

    def run(self, **changes):
        """Run the scene with the controls' values (and `changes`, which the
        controls then show) into a new recording in the viewer; returns its summary."""
        for name, value in changes.items():
            self._show(name, value)
        scene = self.scene_class(self.quality.value, **self.values())
        log = RunLog(scene, name=f"explore-{len(self.runs) + 1}")
        self.runs.append(log)
        self.picked, self.time = None, None
        fraction = progress_fraction(scene)
        self.progress.value = 0.0
        self.status.value = f"running {scene.name} ({len(self.runs)})…"

        def observer(frame, run, prefix):
            if prefix not in log.parts:
                log.parts[prefix] = PartLog(scene if prefix == "" else dict(scene.parts())[prefix], run.simulation)
            log.parts[prefix].add(frame, run)

        recorder = Recorder(viewer=self.viewer, name=log.name)
        log.summary = run_scene(scene, recorder=recorder, observer=observer,
                                progress=lambda s: setattr(self.progress, "value", min(max(fraction(s), 0.0), 1.0)))
        self.progress.value = 1.0
        self.status.value = (f"run {len(self.runs)}: {log.summary.get('pair_collisions', 0):,} pair collisions, "
                             f"{log.summary['wall_time']:.1f} s")
        return log.summary

    def select(self, instance_id, part=""):
        """Tell the story of disc `instance_id` (its index in the scene) of the
        latest run's part `part` in the panel, and draw its path into the recording."""
        log = self._current()
        if part not in log.parts:
            raise ValueError(f"no part {part!r} in this run; it has {', '.join(map(repr, log.parts))}")
        record = log.parts[part]
        if not 0 <= instance_id < len(record.masses):
            raise ValueError(f"disc {instance_id} is not in the scene (it has {len(record.masses)} discs)")
        self.picked = (part, int(instance_id))
        self._draw_path(log, part, int(instance_id))
        self._refresh()
        return self.story()

    def at_time(self, t):
        """Show the frame at simulated time t (the last at or before it): its
        energies per species and the scene's own numbers, and the picked
        disc's at that time. Returns those numbers."""
        self.time = float(t)
        self._refresh()
        log = self._current()
        record = next(iter(log.parts.values()))
        return dict(record.numbers[record.index_at(self.time)], time=record.times[record.index_at(self.time)])

    def story(self):
        """The picked disc's story as numbers (None if none is picked): species,
        mass, radius, and at every frame up to the panel's time its time,
        position, speed, kinetic energy and collisions so far."""
        if self.picked is None:
            return None
        part, i = self.picked
        record = self._current().parts[part]
        last = record.index_at(self.time) if self.time is not None else len(record.times) - 1
        frames = slice(0, last + 1)
        velocity = np.array([v[i] for v in record.velocities[frames]], dtype=float)
        speed = np.hypot(velocity[:, 0], velocity[:, 1])
        return {"disc": i, "part": part, "species": record.scene.species[int(record.species[i])],
                "mass": float(record.masses[i]), "radius": float(record.radii[i]),
                "time": np.array(record.times[frames]), "path": np.array([p[i] for p in record.positions[frames]]),
                "speed": speed, "kinetic_energy": 0.5 * record.masses[i] * speed ** 2,
                "collisions": np.array([c[i] for c in record.collisions[frames]])}

    # ---- the app ----
    def _ipython_display_(self):
        from IPython.display import display

        grid = widgets.GridBox([self.quality, *self.controls.values()],
                               layout=widgets.Layout(grid_template_columns="repeat(2, 480px)"))
        title = f"<b>{self.scene_class.name}</b>: {(self.scene_class.__doc__ or '').splitlines()[0]}"
        display(widgets.VBox([widgets.HTML(title), grid, widgets.HBox([self.button, self.progress]), self.status]))
        self.viewer.display()
        display(self.panel)

    def _run_in_background(self):
        # The kernel stays free for the viewer's events (the engine's kernels release the GIL).
        if not self._busy.acquire(blocking=False):
            return

        def work():
            self.button.disabled = True
            try:
                self.run()
            except ParameterError as error:
                self.status.value = f"<span style='color:#c00'>{error}</span>"
            finally:
                self.button.disabled = False
                self._busy.release()

        threading.Thread(target=work, name="gasviz-explore", daemon=True).start()

    def _on_event(self, event):
        for log in self.runs:  # the viewer's events name the recording they come from
            if log.recording_id == event.recording_id:
                self.runs.remove(log)
                self.runs.append(log)
                break
        if isinstance(event, rrn.SelectionChangeEvent):
            for item in event.items:
                if isinstance(item, rrn.EntitySelectionItem) and item.instance_id is not None and \
                        item.entity_path.rstrip("/").endswith("box/discs"):
                    part = item.entity_path.strip("/")[: -len("box/discs")]
                    self.select(item.instance_id, part)
                    return
        elif isinstance(event, (rrn.TimeUpdateEvent, rrn.TimelineChangeEvent)):
            if self.runs and self._current().parts:
                self.at_time(self._simulated_time(event))

    def _simulated_time(self, event):
        """The viewer's time as simulated time: sim_time comes in nanoseconds, frame as an index."""
        timeline = getattr(event, "timeline", None) or getattr(self, "_timeline", "sim_time")
        self._timeline = timeline
        record = next(iter(self._current().parts.values()))
        if timeline == "frame":
            return record.times[min(max(int(event.time), 0), len(record.times) - 1)]
        return event.time * 1e-9

    def _show(self, name, value):
        parameter = next((p for p in self.scene_class.PARAMETERS if p.name == name), None)
        if parameter is None:
            raise TypeError(f"{self.scene_class.__name__} has no parameter {name!r}")
        widget = self.controls[name]
        if isinstance(widget, widgets.Text):
            widget.value = "" if value is None else ", ".join(f"{v:g}" for v in np.atleast_1d(value))
        else:
            widget.value = value

    def _resolved(self, quality):
        """What the controls show for `quality`: the values given, else the preset's, else the defaults
        (as given: not what the scene derives from them, such as a frame rate from a number of frames)."""
        cls = self.scene_class
        return resolve(cls.PARAMETERS, cls.PRESETS[quality], self.given, cls.__name__)

    def _preset(self, change):
        """A new quality shows its preset's values, where none was given."""
        for name, value in self._resolved(change["new"]).items():
            self._show(name, value)

    def _current(self):
        if not self.runs:
            raise RuntimeError("nothing has run yet: press Run, or call run()")
        return self.runs[-1]

    def _draw_path(self, log, part, i):
        """The picked disc's path so far at every frame, into the run's recording
        (a stream of the same recording id joins it in the viewer)."""
        record = log.parts[part]
        rec = rr.RecordingStream("gasviz", recording_id=log.recording_id)
        self.viewer.add_recording(rec)
        colour = species_colour(int(record.species[i]))
        path = np.array([p[i] for p in record.positions])
        entity = f"{part}box/{STORY_ENTITY}"
        # At every frame's time: the last logged at a time wins, so a new pick replaces the one before.
        for k, t in enumerate(record.times):
            rec.set_time("frame", sequence=k)
            rec.set_time("sim_time", duration=t)
            rec.log(f"{entity}/path", rr.LineStrips2D([path[: k + 1]], colors=[[255, 255, 255]], radii=[-1.5]))
            rec.log(f"{entity}/disc", rr.Points2D([path[k]], radii=[float(record.radii[i]) * 1.6],
                                                  colors=[colour], labels=[f"disc {i}"]))
        rec.disconnect()

    def _refresh(self):
        log = self._current()
        first = next(iter(log.parts.values()))
        k = first.index_at(self.time) if self.time is not None else len(first.times) - 1
        numbers = first.numbers[k]
        self.frame_numbers.value = (f"<b>t = {first.times[k]:.4g}</b> (frame {k}): " + ", ".join(
            f"{name} {value:.4g}" for name, value in numbers.items()))
        story = self.story()
        if story is None:
            return
        self.facts.value = (
            f"<b>disc {story['disc']}</b>{' of ' + story['part'].strip('/') if story['part'] else ''}: "
            f"{story['species']}, mass {story['mass']:.4g}, radius {story['radius']:.4g}; at t = "
            f"{story['time'][-1]:.4g}: speed {story['speed'][-1]:.4g}, kinetic energy "
            f"{story['kinetic_energy'][-1]:.4g}, <b>{story['collisions'][-1]}</b> collisions so far "
            f"(with discs and walls)")
        self.plot.value = story_plot(story)


def progress_fraction(scene):
    """Fraction of a run done, from the scene's stop rule (the command line's own rule)."""
    from .cli import progress_of

    return progress_of(scene)[0]


def story_plot(story):
    """The picked disc's speed and kinetic energy against time, as PNG bytes."""
    from .study.plots import plt

    fig, (left, right) = plt.subplots(1, 2, figsize=(7.2, 2.2), constrained_layout=True)
    left.plot(story["time"], story["speed"], ".-", ms=3)
    left.set_xlabel("time")
    left.set_ylabel("speed")
    right.plot(story["time"], story["kinetic_energy"], ".-", ms=3, color="C1")
    right.set_xlabel("time")
    right.set_ylabel("kinetic energy")
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=90)
    plt.close(fig)
    return buffer.getvalue()


class CraterScan:
    """The crater's parameter scan as a widget: the quantity scanned, its
    values and the number of seeds; the plot of the crater's measures against
    the value grows as each run finishes (runs go one by one, in this process)."""

    def __init__(self, vary="mass", values=(1, 2, 4), seeds=2, **crater):
        from .study.scan import PARAMETERS

        self.crater = crater
        self.vary = widgets.Dropdown(options=list(PARAMETERS), value=vary, description="vary")
        self.values_text = widgets.Text(value=", ".join(f"{v:g}" for v in values), description="values")
        self.seeds = widgets.BoundedIntText(value=seeds, min=1, max=100, description="seeds")
        self.button = widgets.Button(description="Scan", button_style="primary", icon="play")
        self.button.on_click(lambda _: threading.Thread(target=self.scan, daemon=True).start())
        self.progress = widgets.IntProgress(value=0, min=0, max=1, description="runs")
        self.plot = widgets.Image(format="png")
        self.rows = []

    def scan(self):
        """Run every (value, seed), updating the plot after each; returns the rows."""
        from .study import runs
        from .study.scan import FINISHED, check_scan

        values = [float(v) for v in self.values_text.value.split(",") if v.strip()]
        name, values, crater = check_scan(self.vary.value, values, self.seeds.value, self.crater)
        tasks = [(value, seed) for value in values for seed in range(self.seeds.value)]
        self.rows, self.progress.max, self.progress.value = [], len(tasks), 0
        for value, seed in tasks:
            result = runs.crater(**{**crater, name: value, "seed": seed})
            self.rows.append({"value": value, "seed": seed, "finished": result["stop_reason"] in FINISHED,
                              "size": result["size"], "depth": result["depth"], "area": result["area"]})
            self.progress.value += 1
            self.plot.value = scan_plot(self.rows, self.vary.value)
        return self.rows

    def _ipython_display_(self):
        from IPython.display import display

        display(widgets.VBox([widgets.HBox([self.vary, self.values_text, self.seeds]),
                              widgets.HBox([self.button, self.progress]), self.plot]))


def scan_plot(rows, vary):
    from .study.plots import plt

    fig, axes = plt.subplots(1, 3, figsize=(9, 2.6), constrained_layout=True)
    finished = [row for row in rows if row["finished"]]
    for ax, measure in zip(axes, ("size", "depth", "area")):
        ax.plot([r["value"] for r in finished], [r[measure] for r in finished], "o", alpha=0.7)
        ax.set_xlabel(vary)
        ax.set_ylabel(measure)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=90)
    plt.close(fig)
    return buffer.getvalue()


__all__ = ["CraterScan", "Explorer"]
