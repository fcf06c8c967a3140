"""Running a scene: its simulations stepped frame by frame to the stop rule,
each frame handed to the scene's measures and the recorder, the changes made
at their frames, and the run summed up (docs/summary.md). An interrupt keeps
what ran; an error removes the recording."""

import dataclasses
import datetime
import math
import time
from pathlib import Path

import numpy as np

import gasviz

from .base import COUNTERS, counters, species_summary

FAR = 1e300  # a frame interval no run reaches
# The collisions a frame keeps for the picture (about 60 bytes each): an
# inelastic collapse can make billions within one frame.
FRAME_EVENTS = 1 << 22
EVENT_BUDGET = 100_000
MIN_EVENT_BUDGET = 10_000_000


# A cold start's kernels take 8 s and more to compile; a warm start loads them in under a second.
COMPILING_AFTER = 1.5
COMPILING = (
    "compiling the engine for {kind} (once for each kind of box and physics: 8-14 s on 2 cores on 22 "
    "December 2026; cached afterwards, and not counted in the run's time)"
)


def load_engine(kernels, announce):
    """Load the engine's kernels for a run (`kernels`: sim.load_kernels' arguments, from Scene.kernels)
    before it starts, so that its times are the run's alone; `announce(message)` says so, naming the
    kind, when they are being compiled (the first run of each kind after an install or an update).
    Returns the seconds it took."""
    import threading

    import sim

    from ..resources import kernels_in_words

    start, loaded = time.perf_counter(), threading.Event()

    def notice():
        if not loaded.wait(COMPILING_AFTER):
            announce(COMPILING.format(kind=kernels_in_words(kernels)))

    threading.Thread(target=notice, daemon=True).start()
    try:
        sim.load_kernels(**kernels)
    finally:
        loaded.set()
    return time.perf_counter() - start


def event_budget(simulation):
    """Events a run may take before it is stopped as a runaway (stop reason
    event_budget): EVENT_BUDGET per disc, at least MIN_EVENT_BUDGET. The study's
    runs take under 400 per disc; two discs losing all their speed at every
    bounce (xi near 0) can go on bouncing for ever at ever larger times."""
    return max(MIN_EVENT_BUDGET, EVENT_BUDGET * simulation.n)


def frames_of(scene, simulation, events, progress, budget):
    """The frames of one run of `scene`, by its frame rule (see `Scene.frame_collisions`), within
    `budget` events (counted, as a stop rule's max_events, from the whole run's start)."""
    import sim

    stop = {key: value for key, value in scene.stop.items() if key != "max_events"}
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


def run_part(scene, run, recorder, observer, prefix, progress, tally, changes=(), live=None, last_frame=None):
    """Run one simulation of `scene` to its stop rule, logging under `prefix`;
    `tally` counts as they pass (an interrupted run reports them too) its
    frames, the seconds of this thread's CPU the engine took (its kernels and
    the frames read from it) and the seconds the scene's own measures took
    (track, observer): without a recording they are the run's time, and the
    index of the frame it is at. `changes` (the whole scene's) are made at
    the first frame at or after each one's time, and those put in `live` (a
    queue.Queue: the notebook's, as the run goes) at the first frame after
    they came; one of those the run cannot take (an add onto a disc) is
    refused through its `future` (a concurrent.futures.Future, which gets what
    a change made otherwise), and the run goes on without it. What is never
    made is noted in `run.not_made`, with why. With `last_frame` the run stops
    at that frame, before the changes due at it (a session replaying a run
    stopped there)."""
    from .changes import make

    events = recorder is not None and recorder.wants_events(prefix)
    run.event_budget = min(event_budget(run.simulation), scene.stop.get("max_events", math.inf))
    frames = frames_of(scene, run.simulation, events, progress, run.event_budget)
    pending = list(changes)
    while True:
        cpu = time.thread_time()
        frame = next(frames, None)
        tally["engine"] += time.thread_time() - cpu
        if frame is None:
            break
        tally["index"] = frame.index
        t = time.perf_counter()
        scene.track(frame, run)
        if observer is not None:
            observer(frame, run, prefix)
        tally["measures"] += time.perf_counter() - t
        if recorder is not None:
            recorder.frame(frame, prefix, scene.profile_bars(run) if scene.profiles else None)
        tally["frames"] += 1  # last: a frame an interrupt cut off is neither recorded nor counted
        if last_frame is not None and frame.index >= last_frame:
            run.stopped_at_frame = frame.index
            break
        run.guard = scene.guarded(frame, run)
        if run.guard is not None:
            break
        due = []
        while pending and pending[0]["at"] <= frame.time:
            due.append(pending.pop(0))
        while live is not None and not live.empty():  # asked for while the run goes on: made now
            due.append({**live.get(), "at": frame.time})
        for change in due:
            # An add's draws: from the seed and the change's place in the run, the same on every replay.
            rng = np.random.default_rng([getattr(scene, "seed", 0), len(run.changes)])
            future = change.get("future")
            try:
                run.changes.append(make(change, run.simulation, run.species, rng))
            except ValueError as error:  # a ParameterError too: refused, the run as it was
                if future is None:
                    raise
                run.not_made.append(not_made(change, str(error)))
                future.set_exception(error)  # a live change: the run goes on without it
                continue
            run.made.append({k: v for k, v in change.items() if k != "future"})
            run.energies.append((frame.index, run.simulation.kinetic_energy()))
            if future is not None:
                future.set_result(run.changes[-1])
            if recorder is not None:
                recorder.change(run.changes[-1], run, frame, prefix)
    ended = f"the run ended at t = {run.simulation.time:.6g}, before its time"
    run.not_made += [not_made(change, ended) for change in pending]
    if recorder is not None:
        recorder.end_part(prefix)


def not_made(change, why):
    """A change never made, as the summary lists it: when it was due (for a live one, the frame it was
    refused at; None where it waited for a frame that never came), what it was (as written) and why not."""
    return {"at": change.get("at"), change["what"]: change["given"], "why": why}


def refuse_waiting(live, run, why):
    """The live changes still waiting in `live` once `run` is over: never made, each future told why."""
    while live is not None and not live.empty():
        change = live.get()
        run.not_made.append(not_made(change, why))
        change["future"].set_exception(RuntimeError(f"not made: {why}"))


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
        "stop_reason": "interrupted" if interrupted else stop_reason(part, run),
        "energy": {"initial": e0, "final": e1, "fraction": e1 / e0 if e0 else None},
        "species": species_summary(run),
    }
    if summary["stop_reason"] == "event_budget":
        summary["event_budget"] = int(run.event_budget)
    if summary["stop_reason"] in part.guards:
        summary["stop_note"] = part.guards[summary["stop_reason"]]
    summary.update(part.summary(run))
    if run.changes:
        summary["changes"] = run.changes
    if run.not_made:
        summary["changes_not_made"] = run.not_made
    collapse = part.collapse(run)
    if collapse is not None:
        summary["collapse"] = collapse
    return summary


def stop_reason(scene, run):
    """Why `run` of `scene` stopped, as the summary says it: the engine's reason, but for the stops no one
    asked for by name: the event budget (the engine's max_events where the stop rule gave none, or a
    larger one), a scene's own guard (Scene.guards) and a session's last frame."""
    if run.stopped_at_frame is not None:
        return "stop_frame"
    if run.guard is not None:
        return run.guard
    reason = run.simulation.stop_reason.value
    if reason == "max_events" and scene.stop.get("max_events", math.inf) > run.event_budget:
        return "event_budget"
    return reason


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
        last = scene.stop_frame
        names = [part_name(scene, prefix) for prefix, _, _ in built]
        if last is not None and last["run"] not in (None, *names):
            raise ValueError(f"[stop] run = {last['run']!r}: the {scene.name} scene's runs are {', '.join(names)}")
        for k, (prefix, part, run) in enumerate(built):
            current = (prefix, part, run, time.perf_counter(), {"frames": 0, "engine": 0.0, "measures": 0.0})
            stops_here = last is not None and last["run"] in (None, part_name(scene, prefix))
            run_part(
                part,
                run,
                recorder,
                observer,
                prefix,
                progress,
                current[4],
                scene.changes,
                scene.live,
                last["frame"] if stops_here else None,
            )
            if stops_here or k == len(built) - 1:
                refuse_waiting(scene.live, run, "the run had ended before its next frame")
            summaries[prefix] = part_summary(
                scene, part, prefix, run, current[4], time.perf_counter() - current[3], recorder is not None
            )
            current = None
            if stops_here:  # the session's run was stopped in this part: those after it never ran
                break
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
            refuse_waiting(scene.live, run, "the run was stopped before its next frame")
            summaries[prefix] = part_summary(
                scene, part, prefix, run, tally, time.perf_counter() - began, recorder is not None, interrupted=True
            )
            where = {"run": part_name(scene, prefix), "simulated_time": run.simulation.time, "frames": tally["frames"]}
            if "index" in tally:
                where["frame"] = tally["index"]  # the frame the stop came at (the last one taken)
        summary = assemble(scene, built, summaries, time.perf_counter() - start, setup, recorded, date)
        summary["interrupted"] = where
        if final_state is not None:
            save_states(built, state_paths(scene, final_state), summary)
        raise RunInterrupted(summary) from None
    if recorder is not None:
        t = time.perf_counter()
        recorder.end()
        recorded["closing_time"] = time.perf_counter() - t
        recorded["recorder_cpu_time"] = recorder.cpu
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
