"""The `gasviz` command: one sub-command per scene, and `view`.

The engine (numpy, Numba) and rerun are imported by the commands that use
them, not here: `gasviz --help` and a bad option answer at once."""

import dataclasses
import datetime
import inspect
import json
import os
import shlex
import shutil
import subprocess
import sys
import time
import warnings
from contextlib import contextmanager
from enum import Enum
from pathlib import Path
from typing import Annotated, Optional

import typer
from rich.console import Console
from rich.markup import escape
from rich.text import Text
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

from . import options, report
from .options import given, keyword
from ..scenes import SCENES
from ..scenes.base import PICTURE_NAMES, QUALITIES
from ..scenes.running import progress_of
from ..scenes.brazil import SCANNED as RISE_SCANNED
from ..scenes.crater import FLOOR_RADII, SCANNED
from ..scenes.parameters import RUN, Renamed, declared, numbers_in, spelling

app = typer.Typer(no_args_is_help=True, add_completion=False, cls=options.Group)
console = Console(stderr=True, soft_wrap=True)  # an error is one line, however narrow the terminal


def show_version(value):
    if value:
        from .. import __version__

        typer.echo(f"gasviz {__version__}")
        raise typer.Exit()


@app.callback()
def gasviz(
    version: Annotated[
        bool,
        typer.Option(
            "--version", **options.FLAG, callback=show_version, is_eager=True, help="print gasviz's version and exit"
        ),
    ] = False,
):
    """Event-driven hard-disc gas: run a scene of the study, record it for the rerun viewer."""


RECORDINGS = Path("recordings")
OUTPUT = "Output"
Quality = Enum("Quality", {q: q for q in QUALITIES}, type=str)


def at_least(low):
    """A check for a whole-number option that is no scene's parameter (the
    scenes check their own, naming the option and the range that works)."""

    def check(value):
        if value is not None and value < low:
            raise typer.BadParameter(f"must be at least {low}, got {value}")
        return value

    return check


def port_number(value):
    if not 1 <= value <= 65535:
        raise typer.BadParameter(f"must be a port from 1 to 65535, got {value}")
    return value


def has_display():
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def fail_on(error, scene_class):
    """A ParameterError as one line, naming the parameters as `scene_class`'s options."""
    fail(error.spelled(spelling(scene_class.PARAMETERS)))


@contextmanager
def notes(scene_class):
    """An old option's warning (see Parameter.aliases) as a one-line note, naming both as `scene_class`'s options."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", Renamed)
        yield
    spell = spelling(scene_class.PARAMETERS)
    for message in dict.fromkeys(w.message.spelled(spell) for w in caught if isinstance(w.message, Renamed)):
        console.print(f"[yellow]Note:[/yellow] {escape(message)}")


def say(line):
    """A report's line as the plain text it is, its "Warning:" in yellow."""
    text = Text(line)
    if line.startswith(report.WARNING):
        text.stylize("yellow", 0, len(report.WARNING) - 1)
    console.print(text, highlight=False)


def collapse_advice(scene_class):
    """What to do about an inelastic collapse in `scene_class`'s command: the option that sets t_c, the
    scene file's key, or (an elastic scene, made inelastic by a change) a t_c change of its own."""
    from ..scenes.from_file import FileScene

    if issubclass(scene_class, FileScene):
        return "Give [physics] tc a contact time in the scene file to run through it."
    if declared(scene_class.PARAMETERS, "tc"):
        return "Give --tc a contact time to run through it."
    return (
        f"The {scene_class.name} scene is elastic, and a restitution change keeps its t_c at 0: change tc too, "
        f"with the restitution (a [[change]] with tc = a contact time, docs/scenes.md), to run through it."
    )


def fail(message):
    console.print(f"[red]Error:[/red] {escape(message)}")  # the message's own [brackets] are text, not markup
    raise typer.Exit(2)


FINAL_STATE_HELP = (
    "save the simulation's state at the end (or where Ctrl-C stops it) to this .npz file, to "
    "continue later: sim.Simulation.load, or initial_state in a scene file (gasviz run). Runs side "
    "by side get one file each, named after the run"
)


@dataclasses.dataclass(frozen=True)
class Outputs:
    """What a scene command writes, as its options say."""

    save: Optional[Path] = None
    no_save: bool = False
    summary: Optional[Path] = None
    final_state: Optional[Path] = None
    spawn: bool = False


def scene_command(scene):
    """The command that runs `scene`: an option for each of its parameters, and the output's."""

    def command(ctx, save, no_save, summary, final_state, spawn, quality, changes, **values):
        run(scene, quality.value, given(ctx, values), Outputs(save, no_save, summary, final_state, spawn), changes)

    return options.command(
        command,
        options.options_of(scene.PARAMETERS)
        + output_options()
        + [
            keyword("quality", Quality, Quality.standard, scene.preset_help(), RUN),
            keyword(
                "changes",
                Optional[Path],
                None,
                "a file of [[change]] tables (docs/scenes.md): restitution, t_c, "
                "heat, kick, add or remove discs, each made at the first frame at or after its time",
                RUN,
            ),
        ],
        inspect.getdoc(scene).split("\n")[0],
    )


def output_options():
    """What a scene command writes: the recording, the summary, the final state; and a live viewer."""
    return [
        keyword(
            "save",
            Optional[Path],
            None,
            "where to write the recording (.rrd); default recordings/<scene>-seed<seed>.rrd",
            OUTPUT,
        ),
        keyword("no_save", bool, False, "do not write a recording (the run is faster)", OUTPUT, "--no-save"),
        keyword("summary", Optional[Path], None, "write the run's summary as JSON to this file", OUTPUT),
        keyword("final_state", Optional[Path], None, FINAL_STATE_HELP, OUTPUT),
        keyword(
            "spawn",
            bool,
            False,
            "also show the run live in the rerun viewer (needs a display; without one, see gasviz view --web)",
            OUTPUT,
            "--spawn",
        ),
    ]


def run(scene, quality, given, outputs, changes=None, stop_frame=None):
    """Build `scene` from the options `given` on the command line, the quality
    preset filling in the others, check that it can run and that its files can
    be written, run it, record it, report it. Nothing is written before the run
    starts; a run that fails leaves every file as it was."""
    from .stopping import exit_now, signals_interrupt

    with signals_interrupt() as received:
        try:
            prepare_and_run(scene, quality, given, outputs, received, changes, stop_frame)
        except KeyboardInterrupt:  # an interrupt the run itself did not catch: it had not begun
            console.print(f"Interrupted ({received.name}) before the run started; nothing was written.")
            exit_now(received.exit_code)


def prepare_and_run(scene_class, quality, given, outputs, received, changes=None, stop_frame=None):
    os.environ.setdefault("RUST_LOG", "off")  # rerun's own log lines: gasviz reports what goes wrong itself
    from ..files import OutputError, check_target, free_bytes, write_text
    from ..resources import memory_available, memory_needed, recording_size
    from ..scenes import RunInterrupted, run_scene
    from ..scenes.running import state_paths
    from ..scenes.checks import ParameterError

    try:
        with notes(scene_class):
            scene = scene_class(quality=quality, **given)
        if changes is not None:  # a file of [[change]] tables, or the changes a session file read
            from ..scenes.changes import check, read_changes

            scene.changes = read_changes(changes) if isinstance(changes, Path) else changes
            check(scene.changes, scene)
        scene.stop_frame = stop_frame  # a session's: where its run was stopped
    except ParameterError as error:
        fail_on(error, scene_class)
    save, summary, spawn = outputs.save, outputs.summary, outputs.spawn
    path = None if outputs.no_save else (save or RECORDINGS / scene.recording_name(quality, given))
    if spawn and not has_display():
        console.print(
            "No display (DISPLAY and WAYLAND_DISPLAY are unset): not opening a viewer"
            + (f"; saving to {path}, then see it in a browser with `gasviz view {path} --web`." if path else ".")
        )
        spawn = False
    recording = path is not None or spawn
    needed, available = memory_needed(scene, recording), memory_available()
    if available is not None and needed > available:
        fail(
            f"--n {scene.n}: the run needs about {needed / 1e9:.3g} GB of memory and this machine has "
            f"{available / 1e9:.3g} GB available"
        )
    about = {"command": shlex.join(["gasviz", *sys.argv[1:]])}
    recorder = None
    try:
        if summary is not None:
            check_target(summary, "--summary")
        if outputs.final_state is not None:
            for target in state_paths(scene, outputs.final_state).values():
                check_target(target, "--final-state")
        if recording:
            opening = time.perf_counter()
            from ..recording.record import Recorder  # rerun (a quarter of a second) loads only when recording

            recorder = Recorder(path, spawn=spawn, about=about)
            opening = time.perf_counter() - opening
    except OutputError as error:
        fail(str(error).replace("the recording", "--save", 1))
    if path is not None:
        size, free = recording_size(scene), free_bytes(path)
        if free < 0.5 * size:
            fail(
                f"--save {path}: the recording will take about {size / 1e6:.3g} MB and the disk has "
                f"{free / 1e6:.3g} MB free"
            )
    if path is not None and path.exists():
        console.print(
            f"replacing {path} ({path.stat().st_size / 1e6:.3g} MB, written "
            f"{datetime.datetime.fromtimestamp(path.stat().st_mtime):%Y-%m-%d %H:%M}) once the run ends"
        )
    load = load_engine(scene.kernels())
    fraction, goal = progress_of(scene)
    with progress_line(f"{scene.name} to {goal}") as show:
        try:
            result = run_scene(scene, recorder, progress=lambda s: show(fraction(s)), final_state=outputs.final_state)
            stopped = None
        except RunInterrupted as interrupt:
            result, stopped = interrupt.summary, received
            result["interrupted"]["signal"] = received.name
        except OutputError as error:
            console.print(f"[red]Error:[/red] {escape(str(error))}")
            raise typer.Exit(1) from None
        except ValueError as error:
            fail(str(error))
    result.update(command=about["command"], engine_load_time=load)
    if path is not None and path.exists() and (stopped is None or result["frames"]):
        result["recording"].update(
            path=str(path),
            bytes=path.stat().st_size,
            frames=recorder.frames,
            box_every=recorder.every,
            frames_beyond_timeline=recorder.beyond,
            loading_time=opening,
        )
    else:
        result.pop("recording", None)  # nothing was saved (a live viewer alone, or an interrupt before any frame)
    for line in report.lines(result, collapse_advice(scene_class)):
        say(line)
    if summary is not None:
        try:
            write_text(summary, json.dumps(result, indent=2), "--summary")
        except OutputError as error:
            fail(str(error))
    if stopped is not None:
        where = result["interrupted"]
        at = f" at t = {where['simulated_time']:.4g}" if where["simulated_time"] is not None else ""
        part = f" in {where['run']}" if where["run"] and len(result["runs"]) > 1 else ""
        kept = (
            f"; the recording {path} holds the run so far ({where['frames']} frames of this part)"
            if "recording" in result
            else ""
        )
        console.print(f"Interrupted ({stopped.name}){part}{at}{kept}.")
        raise typer.Exit(stopped.exit_code)


def load_engine(kernels):
    """Load the engine's kernels before the run (gasviz.scenes.running.load_engine), saying so on the
    terminal when they are being compiled; an interrupt meanwhile is one. Returns the seconds it took."""
    from ..scenes.running import interrupt
    from ..scenes.running import load_engine as load

    try:
        return load(kernels, lambda message: console.print(message, highlight=False))
    except SystemError as error:
        if interrupt(error):
            raise KeyboardInterrupt from None
        raise


# Without a terminal (a log file, a batch job), a line every this many seconds.
PLAIN_PROGRESS_SECONDS = 10.0


@contextmanager
def progress_line(label):
    """A progress bar on a terminal, else a plain line every PLAIN_PROGRESS_SECONDS;
    yields show(fraction done)."""
    if console.is_terminal:
        with Progress(
            TextColumn(label),
            BarColumn(),
            TextColumn("{task.percentage:>3.0f}%"),
            TimeElapsedColumn(),
            console=console,
            transient=True,
        ) as bar:
            task = bar.add_task("run", total=1.0)
            yield lambda done: bar.update(task, completed=min(max(done, 0.0), 1.0))
        return
    start = time.perf_counter()
    last = [start]

    def show(done):
        now = time.perf_counter()
        if now - last[0] >= PLAIN_PROGRESS_SECONDS:
            last[0] = now
            console.print(f"{label}: {min(max(done, 0.0), 1.0):.0%} after {now - start:.0f} s", highlight=False)

    yield show


for scene_class in SCENES.values():
    app.command(scene_class.name, cls=options.Command)(scene_command(scene_class))


def run_file_command(ctx, scene_file, save, no_save, summary, final_state, spawn, **values):
    """Run a scene described in a TOML file (docs/scenes.md), or replay a session file.

    Options given here override the file's. A session file (a scene, its parameters, its changes) replays it."""
    from ..scenes.checks import ParameterError
    from ..scenes.format import load_toml
    from ..scenes.from_file import scene_class, session_of

    outputs = Outputs(save, no_save, summary, final_state, spawn)
    overrides = given(ctx, values)
    try:
        raw = load_toml(Path(scene_file))
        if "scene" not in raw:
            run(scene_class(scene_file), Quality.standard.value, overrides, outputs)
            return
        scene, parameters, changes, stop = session_of(scene_file, raw)
    except ParameterError as error:
        fail(str(error))
    foreign = sorted(set(overrides) - {p.name for p in scene.PARAMETERS})
    if foreign:
        fail(f"{scene_file} replays the {scene.name} scene, which has no {', '.join(foreign)}")
    run(scene, Quality.standard.value, {**parameters, **overrides}, outputs, changes, stop)


def file_options():
    from ..scenes.from_file import options as overrides

    scene_file = inspect.Parameter(
        "scene_file",
        inspect.Parameter.KEYWORD_ONLY,
        annotation=Annotated[
            Path, typer.Argument(help="the scene file (TOML; see docs/scenes.md and examples/)", dir_okay=False)
        ],
    )
    return [scene_file, *options.options_of(overrides()), *output_options()]


app.command("run", cls=options.Command)(options.command(run_file_command, file_options(), run_file_command.__doc__))


# Ensembles: several independent runs, on local processes or a Dask cluster.
SCHEDULER_HELP = (
    "address of a Dask scheduler (tcp://host:8786) to run on; needs pip install -e .[cluster]. Default: local processes"
)
WORKERS_HELP = "local processes (default: one per core; not used with --scheduler)"
Scheduler = Annotated[Optional[str], typer.Option(help=escape(SCHEDULER_HELP))]
Workers = Annotated[Optional[int], typer.Option(callback=at_least(1), help=WORKERS_HELP)]


def run_ensemble(label, out, job):
    """Make the output directory (a one-line error if it cannot be), then run
    job(progress) under a bar counting finished runs (each ensemble of the job
    counts from 0); errors become one-line messages."""
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        fail(f"--out {out}: {error}")
    bar = Progress(
        TextColumn(label),
        BarColumn(),
        TextColumn("{task.completed}/{task.total} runs"),
        TimeElapsedColumn(),
        console=console,
        transient=True,
    )
    task = bar.add_task("runs", total=None)
    from ..scenes.checks import ParameterError

    try:
        with bar:
            return job(lambda done, total: bar.update(task, completed=done, total=total))
    except ParameterError as error:
        fail_on(error, SCENES["crater"])
    except (ValueError, OSError, RuntimeError) as error:  # RuntimeError: Dask asked for but not installed
        fail(str(error))


@app.command(cls=options.Command)
def figures(
    out: Annotated[
        Path, typer.Option(help="directory for the figures (PNG, PDF), tables (Markdown, CSV) and their side-car JSON")
    ] = Path("figures"),
    quick: Annotated[
        bool,
        typer.Option(
            "--quick",
            **options.FLAG,
            help="small sizes and few seeds (under a minute); the sizes are stated in every caption",
        ),
    ] = False,
    scheduler: Scheduler = None,
    workers: Workers = None,
):
    """The study's figures and tables: Maxwell, the mixture's Table 1, dissipation, the crater."""
    from ..study.figures import make_figures

    run_ensemble(
        "figures",
        out,
        lambda progress: make_figures(out, quick=quick, scheduler=scheduler, workers=workers, progress=progress),
    )
    console.print(f"figures and tables in {out}/ (captions: {out}/README.md)")


@app.command(cls=options.Command)
def tradeoff(
    out: Annotated[
        Path,
        typer.Option(
            help="directory for each knob's CSV (every run), Markdown table (means), plot (PNG, PDF) and side-car JSON"
        ),
    ] = Path("tradeoffs"),
    quick: Annotated[
        bool, typer.Option("--quick", **options.FLAG, help="small sizes and two seeds (about 15 s)")
    ] = False,
    knob: Annotated[
        Optional[list[str]],
        typer.Option(help="measure only this knob (repeatable): gas-size, stop, tc, cooling-tc, crater-n, recording"),
    ] = None,
    workers: Annotated[
        int,
        typer.Option(
            callback=at_least(1),
            help="local processes; the default 1 keeps the timings "
            "undisturbed (no cluster: its timings would measure the cluster)",
        ),
    ] = 1,
):
    """Wall time (and file size) against accuracy for every knob a user can turn."""
    from ..study.tradeoff import KNOBS, make_tradeoffs

    unknown = [k for k in knob or () if k not in KNOBS]
    if unknown:
        fail(f"--knob: unknown {', '.join(unknown)}; choose from {', '.join(KNOBS)}")
    run_ensemble(
        "trade-offs",
        out,
        lambda progress: make_tradeoffs(out, quick=quick, knobs=knob, workers=workers, progress=progress),
    )
    console.print(f"trade-offs in {out}/ (captions: {out}/README.md)")


scan = typer.Typer(help="Parameter scans over seeds.", no_args_is_help=True, cls=options.Group)
app.add_typer(scan, name="scan")


def values_list(text):
    try:
        return numbers_in(text)
    except ValueError as error:
        raise typer.BadParameter(str(error)) from None


def scan_options(scene, **helps):
    """A scene's parameters a scan can hold fixed: all but the seed (the scan's own) and the picture; `helps`
    adds to some their help's words for a scan."""
    held = [
        p.but(help=p.help + helps[p.name]) if p.name in helps else p
        for p in scene.PARAMETERS
        if p.name != "seed" and p.name not in PICTURE_NAMES
    ]
    return options.options_of(held)


def scan_crater_command(ctx, vary, values, seeds, out, scheduler, workers, **crater):
    """Crater size, depth and area against one projectile parameter, mean and spread over seeds."""
    from ..scenes.checks import ParameterError
    from ..study.scan import check_scan, scan_crater, scanned, write_scan

    crater = given(ctx, crater)
    try:
        if scanned(vary) != vary.replace("_", "-"):
            console.print(
                f"[yellow]Note:[/yellow] --vary {escape(vary)} is now --vary {scanned(vary)}, the crater's "
                f"option; the old name goes in the next release"
            )
        vary = scanned(vary)
        with notes(SCENES["crater"]):
            check_scan(vary, values, seeds, crater)  # before the output directory is made
    except ParameterError as error:
        fail_on(error, SCENES["crater"])

    def job(progress):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", Renamed)  # said once, above
            rows, fixed = scan_crater(
                vary, values, seeds, scheduler=scheduler, workers=workers, progress=progress, **crater
            )
        return write_scan(rows, fixed, out, vary)

    result = run_ensemble(f"crater scan in --{vary}", out, job)
    unit = f" {result['unit']}" if result["unit"] else ""
    for entry in result["statistics"]:
        size = entry["size"]
        at = f"--{vary} {entry['value']:g}{unit}"
        stalled = f", {entry['stalled']} stalled and left out" if entry["stalled"] else ""
        floor = f", {entry['reached_floor']} reached the floor" if entry["reached_floor"] else ""
        if not entry["runs"]:
            console.print(f"{at}: no run finished ({entry['stalled']} stalled)")
            continue
        spread = f" ± {size['std']:.1f}" if entry["runs"] > 1 else " (one run: no spread)"
        console.print(
            f"{at}: size {size['mean']:.1f}{spread} bed discs, depth {entry['depth']['mean']:.3g}, "
            f"area {entry['area']['mean']:.3g} ({entry['runs']} runs{stalled}{floor})"
        )
    floored = sum(entry["reached_floor"] for entry in result["statistics"])
    if floored:
        console.print(
            f"[yellow]Warning:[/yellow] {floored} run{'s' if floored > 1 else ''} came within "
            f"{FLOOR_RADII:g} projectile radii of "
            f"the box's floor: their craters are the floor's as much as the bed's (left out of the fit; "
            f"crosses in the plot). A deeper bed: --bed-depth, with --n raised in proportion"
        )
    fit = result["fits"].get("size")
    if fit:
        r2 = f"R² {fit['r2']:.3f}, " if fit["r2"] is not None else "constant, "
        change = f"change over the scan {fit['relative_change']:.0%}" if fit["relative_change"] is not None else ""
        console.print(
            f"size against --{vary}: slope {fit['slope']:.3g} ± {fit['slope_error']:.2g} bed discs per "
            f"unit, {r2}{change}"
        )
    console.print(f"written: {out}/crater-{vary}.csv, .json, .png, .pdf")


SCAN = "Scan"


def scan_keywords(scene, scanned, example, **helps):
    """A scan command's options: what it varies (one of `scanned`, by option name) and over which values and
    seeds, where it writes, the scene's parameters it holds fixed (see scan_options) and where it runs."""
    return [
        keyword(
            "vary",
            str,
            ...,
            f"the {scene.name} parameter to scan, by its option's name: {', '.join(scanned)}",
            SCAN,
            metavar="NAME",  # the choices are in the help, which wraps them between words
        ),
        keyword("values", str, ..., f"comma-separated values, e.g. {example}", SCAN, callback=values_list),
        keyword(
            "seeds",
            int,
            3,
            "runs per value, seeds 0 to K-1 (the same beds for every value)",
            SCAN,
            callback=at_least(1),
        ),
        keyword("out", Path, Path("scan"), f"directory for {scene.name}-<vary>.csv, .json, .png and .pdf", OUTPUT),
        *scan_options(scene, **helps),
        keyword("scheduler", Optional[str], None, SCHEDULER_HELP, RUN),
        keyword("workers", Optional[int], None, WORKERS_HELP, RUN, callback=at_least(1)),
    ]


scan.command("crater", cls=options.Command)(
    options.command(
        scan_crater_command,
        scan_keywords(SCENES["crater"], SCANNED, "5,10,20", until_time="; a scan in xi: 0.3 where not given"),
        scan_crater_command.__doc__,
    )
)


def scan_rise_command(ctx, vary, values, seeds, out, scheduler, workers, **bed):
    """The Brazil nut's rise time against one parameter of the shaken bed, mean and spread over seeds."""
    from ..scenes.checks import ParameterError
    from ..study.rise import check_rise_scan, scan_rise, write_rise_scan

    scene = SCENES["brazil-nut"]
    bed = given(ctx, bed)
    try:
        with notes(scene):
            vary = check_rise_scan(vary, values, seeds, bed)[0]  # before the output directory is made
    except ParameterError as error:
        fail_on(error, scene)

    def job(progress):
        rows, fixed = scan_rise(vary, values, seeds, scheduler=scheduler, workers=workers, progress=progress, **bed)
        return write_rise_scan(rows, fixed, out, vary)

    result = run_ensemble(f"Brazil-nut scan in --{vary}", out, job)
    unit = f" {result['unit']}" if result["unit"] else ""
    for entry in result["statistics"]:
        at = f"--{vary} {entry['value']:g}{unit}: rose in {entry['risen']} of {entry['runs']} runs"
        rise = entry["rise_cycles"]
        if not entry["risen"]:
            console.print(at)
            continue
        spread = f" ± {rise['std']:.1f}" if entry["risen"] > 1 else ""
        console.print(f"{at}, after {rise['mean']:.1f}{spread} floor cycles (t = {entry['rise_time']['mean']:.3g})")
    console.print(f"written: {out}/brazil-nut-{vary}.csv, .json, .png, .pdf")


scan.command("brazil-nut", cls=options.Command)(
    options.command(
        scan_rise_command, scan_keywords(SCENES["brazil-nut"], RISE_SCANNED, "2,3,4"), scan_rise_command.__doc__
    )
)


@app.command(cls=options.Command)
def view(
    path: Path = typer.Argument(..., exists=True, dir_okay=False, help="a recording (.rrd)"),
    web: Annotated[
        bool,
        typer.Option(
            "--web",
            **options.FLAG,
            help="serve it to a browser on 127.0.0.1 instead of "
            "opening the viewer (for a machine without a display); Ctrl-C stops the "
            "server",
        ),
    ] = False,
    port: Annotated[int, typer.Option(callback=port_number, help="with --web: the web viewer's port")] = 9090,
    grpc_port: Annotated[
        int, typer.Option(callback=port_number, help="with --web: the port the viewer reads the recording from")
    ] = 9876,
):
    """Open a recording in the rerun viewer, or with --web serve it to a browser."""
    if web:
        serve(path, port, grpc_port)
        return
    if not has_display():
        fail(
            f"no display to open a viewer on (DISPLAY and WAYLAND_DISPLAY are unset). Serve it to a browser "
            f"instead: gasviz view {path} --web"
        )
    viewer = shutil.which("rerun")
    if viewer is None:
        fail("the rerun viewer is not on PATH; install rerun-sdk")
    raise typer.Exit(subprocess.call([viewer, str(path)]))


def serve(path, port, grpc_port):
    """Serve `path` in rerun's web viewer until Ctrl-C (or SIGTERM, SIGHUP), then end the server."""
    from .stopping import signals_interrupt
    from ..recording.webview import WebViewer

    if port == grpc_port:
        fail(f"--port and --grpc-port must differ, got {port} for both")
    try:
        viewer = WebViewer(path, port, grpc_port).start()
    except OSError as error:
        fail(f"{error}; choose others with --port and --grpc-port")

    console.print(f"Serving {path} on this machine's loopback address only; Ctrl-C stops the server. Open:")
    typer.echo(viewer.url)  # on stdout, in one piece
    with signals_interrupt():
        try:
            code = viewer.wait()
            fail(f"the viewer's server stopped on its own (exit code {code})")
        except KeyboardInterrupt:
            console.print("Stopped the viewer's server.")
        finally:
            viewer.stop()
