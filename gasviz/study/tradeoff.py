"""`gasviz tradeoff`: what each knob costs in wall time (and file size) against
an error with an exact or theoretical reference, over several seeds.

Knobs (one CSV of runs, one Markdown table of means, one plot of cost against
error each):
- gas-size: N and pooled snapshots -> distance from Maxwell (KS, KDE L2).
- stop: collisions per disc before measuring -> the same distance: when
  equilibrium is reached (the KS noise floor 0.87/sqrt(N) is the reference).
- tc: the TC model's t_c -> energy left at a fixed time, events, crater
  measures, relative to the smallest t_c that finishes.
- cooling-tc: the dissipation's t_c, as a fraction of the mean free time at the
  start -> its energy at fixed times against t_c -> 0 (and t_c = 0 where
  that does not collapse), for xi from 0.9 to 0: the default's measurement.
- crater-n: bed resolution -> spread of the crater over seeds.
- recording: frames per unit time and --box-every -> wall time, file size, and
  the recorded energy curve's interpolation error against a 3 200 fps reference.
Wall times come from one run at a time by default (`workers=1`): runs side by
side on 2 cores slow each other and would blur the costs.
"""

import json
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from ..analysis import KS_NOISE
from ..scenes import DissipationScene
from ..scenes.gas import TC_FRACTION, collision_rate
from . import runs
from .ensemble import run_all
from .plots import log_log, plt, save_figure
from .statistics import spread, summarize
from .tables import write_means, write_rows


@dataclass(frozen=True, kw_only=True)
class TradeoffSizes:
    """How big each knob's runs are."""

    label: str
    seeds: int  # per point, for every knob but crater-n
    gas_n: tuple  # gas-size: the gases' disc counts
    stop_n: int  # stop: the gas's discs
    stop_at: tuple  # stop: collisions per disc before measuring
    tc_n: int  # tc: the bed's discs
    tcs: tuple  # tc: the contact durations
    tc_until: float  # tc: the stop time, the same for every t_c
    cooling_n: int  # cooling-tc: the mixture's discs
    cooling_xis: tuple  # cooling-tc: the restitutions
    cooling_tcs: tuple  # cooling-tc: t_c over the mean free time at the start
    cooling_seeds: int  # cooling-tc: seeds per point
    cooling_at: float  # cooling-tc: the time the energy is compared at
    crater_n: tuple  # crater-n: the bed sizes
    crater_seeds: int  # crater-n: seeds per bed size (its spread over them is the error)
    fps: tuple  # recording: frames per unit time


FULL = TradeoffSizes(
    label="full",
    seeds=3,
    gas_n=(2000, 5000, 20_000, 50_000),
    stop_n=50_000,
    stop_at=(0.25, 0.5, 1, 2, 3, 5, 7, 10, 15, 20, 30, 50),
    tc_n=2000,
    tcs=(0.0, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3),
    tc_until=0.25,
    cooling_n=4000,
    cooling_xis=(0.9, 0.7, 0.5, 0.3, 0.1, 0.0),
    cooling_tcs=(0.0, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3),
    cooling_seeds=8,
    cooling_at=0.45,
    crater_n=(500, 1000, 2000, 5000, 10_000),
    crater_seeds=5,
    fps=(25, 50, 100, 200, 400, 800),
)
QUICK = TradeoffSizes(
    label="quick",
    seeds=2,
    gas_n=(1000, 4000),
    stop_n=4000,
    stop_at=(0.5, 2, 5, 10, 20),
    tc_n=500,
    tcs=(1e-7, 1e-6, 1e-5),
    tc_until=0.25,
    cooling_n=1000,
    cooling_xis=(0.8, 0.3),
    cooling_tcs=(0.0, 1e-6, 1e-4),
    cooling_seeds=3,
    cooling_at=0.3,
    crater_n=(300, 600),
    crater_seeds=3,
    fps=(50, 200),
)

GAS_SNAPSHOTS = (20, 25, 30, 35, 40)  # collisions per disc: equilibrated (see `stop`), 5 apart
REFERENCE_FPS = 3200.0
BOX_EVERY = (1, 4)  # discs recorded at every frame, or every 4th


def listed(values):
    """Numbers in words: 1 000, 4 000 and 20 000."""
    words = [f"{v:,}".replace(",", " ") if isinstance(v, int) else f"{v:g}" for v in values]
    return words[0] if len(words) == 1 else ", ".join(words[:-1]) + " and " + words[-1]


def write_knob(out, name, rows, table, caption, parameters, seeds, plot):
    """out/name-runs.csv (every run), name.csv and .md (the means), .json (caption, parameters and the
    seeds 0 to seeds - 1), the plot (.png, .pdf)."""
    write_rows(out / f"{name}-runs.csv", rows)
    write_means(out / name, table)
    fig, ax = plt.subplots(figsize=(6.4, 4.2), constrained_layout=True)
    plot(ax, table)
    return save_figure(fig, out / name, caption, {**parameters, "seeds": list(range(seeds))})


def gas_size(out, sizes, **run):
    tasks = [
        dict(seed=seed, n=n, snapshots_at=GAS_SNAPSHOTS, pooled=True)
        for n in sizes.gas_n
        for seed in range(sizes.seeds)
    ]
    rows = [row for result in run_all(runs.maxwell_distances, tasks, **run) for row in result]
    table = summarize(rows, ("n", "snapshots"), ("wall_time", "pooled_ks", "pooled_kde_l2"))
    for entry in table:
        entry["ks_noise_floor"] = KS_NOISE / np.sqrt(entry["n"] * entry["snapshots"])

    def plot(ax, table):
        for n in sizes.gas_n:
            line = [e for e in table if e["n"] == n]
            ax.errorbar(
                [e["wall_time"] for e in line],
                [e["pooled_ks"] for e in line],
                yerr=[e["pooled_ks_std"] for e in line],
                fmt="o-",
                capsize=2,
                label=f"N = {n}, 1-5 snapshots",
            )
        log_log(ax, "wall time to the last snapshot (s)", "KS distance from Maxwell, pooled")

    caption = (
        f"Distance of the pooled speeds from Maxwell-Boltzmann against wall time, for N of "
        f"{listed(sizes.gas_n)} and 1-5 snapshots at {listed(GAS_SNAPSHOTS)} collisions per disc; mean ± std "
        f"over {sizes.seeds} seeds. "
        f"The equilibrium scene's gas, its other parameters at their defaults."
    )
    parameters = {"n": sizes.gas_n, "snapshots_at": GAS_SNAPSHOTS}
    return write_knob(out, "gas-size", rows, table, caption, parameters, sizes.seeds, plot), table


def stop(out, sizes, **run):
    tasks = [dict(seed=seed, n=sizes.stop_n, snapshots_at=sizes.stop_at) for seed in range(sizes.seeds)]
    rows = [row for result in run_all(runs.maxwell_distances, tasks, **run) for row in result]
    table = summarize(rows, ("collisions_per_disc",), ("wall_time", "ks", "kde_l2"))
    floor = KS_NOISE / np.sqrt(sizes.stop_n)

    def plot(ax, table):
        ax.errorbar(
            [e["collisions_per_disc"] for e in table],
            [e["ks"] for e in table],
            yerr=[e["ks_std"] for e in table],
            fmt="o-",
            capsize=2,
            label="KS distance",
        )
        ax.errorbar(
            [e["collisions_per_disc"] for e in table],
            [e["kde_l2"] for e in table],
            yerr=[e["kde_l2_std"] for e in table],
            fmt="s-",
            capsize=2,
            label="KDE L2 deviation",
        )
        ax.axhline(floor, color="k", ls="--", lw=0.8, label=f"KS noise floor 0.87/√N = {floor:.2g}")
        log_log(ax, "pair collisions per disc before the snapshot", "distance from Maxwell (one snapshot)")
        top = ax.secondary_xaxis("top", functions=(lambda c: c * wall_per_collision, lambda w: w / wall_per_collision))
        top.set_xlabel("wall time (s)")

    last = table[-1]
    wall_per_collision = last["wall_time"] / last["collisions_per_disc"]
    caption = (
        f"When equilibrium is reached: the distance of one snapshot's speeds from Maxwell against the "
        f"collisions per disc run before it (N = {sizes.stop_n}, all discs start at one speed), mean ± std "
        f"over {sizes.seeds} seeds; below the dashed line it is sampling noise."
    )
    parameters = {"n": sizes.stop_n, "stop_at": sizes.stop_at}
    return write_knob(out, "stop", rows, table, caption, parameters, sizes.seeds, plot), table


def tc(out, sizes, **run):
    tasks = [
        dict(seed=seed, n=sizes.tc_n, tc=t, until_time=sizes.tc_until) for t in sizes.tcs for seed in range(sizes.seeds)
    ]
    results = run_all(runs.crater, tasks, **run)
    rows = [
        {
            "tc": task["tc"],
            "seed": r["seed"],
            "finished": r["stop_reason"] == "time",
            "energy_fraction": r["energy_fraction"],
            "events": r["events"],
            "pair_collisions": r["pair_collisions"],
            "elastic_share": r["tc_elastic"] / max(r["pair_collisions"], 1),
            "size": r["size"],
            "depth": r["depth"],
            "area": r["area"],
            "wall_time": r["wall_time"],
        }
        for task, r in zip(tasks, results)
    ]
    # The reference: the smallest t_c at which every seed reaches the stop time
    # (t_c = 0 may get there for one bed and stall for another).
    finishing = [t for t in sizes.tcs if all(row["finished"] for row in rows if row["tc"] == t)]
    if not finishing:
        raise ValueError(f"no t_c of {sizes.tcs} reached t = {sizes.tc_until} for every seed")
    smallest = min(finishing)
    reference = {row["seed"]: row for row in rows if row["tc"] == smallest}
    for row in rows:
        ref = reference[row["seed"]]
        row["size_change"] = row["size"] / ref["size"] - 1.0
        row["energy_fraction_change"] = row["energy_fraction"] - ref["energy_fraction"]
    table = summarize(
        rows,
        ("tc",),
        (
            "finished",
            "wall_time",
            "events",
            "elastic_share",
            "energy_fraction",
            "size",
            "size_change",
            "depth",
            "energy_fraction_change",
        ),
    )

    def plot(ax, table):
        done = [e for e in table if e["finished"] == 1.0 and e["tc"] > smallest]  # the reference has no change
        ax.errorbar(
            [e["tc"] for e in done],
            [abs(e["size_change"]) for e in done],
            yerr=[e["size_change_std"] for e in done],
            fmt="o-",
            capsize=2,
            label="|crater size change|",
        )
        ax.plot(
            [e["tc"] for e in done],
            [abs(e["energy_fraction_change"]) for e in done],
            "s-",
            label="|energy left change| (fraction of E0)",
        )
        ax.plot(
            [e["tc"] for e in done], [e["elastic_share"] for e in done], "^-", label="share of collisions made elastic"
        )
        log_log(ax, "t_c (time)", f"relative to t_c = {smallest:g}")

    caption = (
        f"The TC model's t_c: crater measures and energy left at t = {sizes.tc_until} against t_c, "
        f"relative to the smallest t_c that finishes ({smallest:g}); {sizes.tc_n} bed discs, "
        f"{sizes.seeds} seeds (differences taken seed by seed). t_c = 0 stalls (inelastic collapse)."
    )
    parameters = {"n": sizes.tc_n, "tcs": sizes.tcs, "until_time": sizes.tc_until}
    return write_knob(out, "tc", rows, table, caption, parameters, sizes.seeds, plot), table


def cooling_tc(out, sizes, **run):
    n = sizes.cooling_n
    tau = 1.0 / collision_rate(n, DissipationScene().radius, DissipationScene().v0)  # the defaults' other values
    tasks = [
        dict(seed=seed, xi=xi, n=n, tc=f * tau)
        for xi in sizes.cooling_xis
        for f in sizes.cooling_tcs
        for seed in range(sizes.cooling_seeds)
    ]
    results = run_all(runs.cooling_series, tasks, **run)
    rows = []
    for task, r in zip(tasks, results):
        t, energy = r["time"], r["energy"][:, 0] / r["energy"][0, 0]
        reached = t[-1] >= sizes.cooling_at and r["collapse"] is None and r["stop_reason"] != "stalled"
        rows.append(
            {
                "xi": task["xi"],
                "tc_fraction": task["tc"] / tau,
                "tc": task["tc"],
                "seed": r["seed"],
                "collapsed": r["collapse"] is not None or r["stop_reason"] == "stalled",
                "energy": float(np.interp(sizes.cooling_at, t, energy)) if reached else np.nan,
                "elastic_share": r["tc_elastic_share"],
                "wall_time": r["wall_time"],
            }
        )
    table = []
    for xi in sizes.cooling_xis:
        at_xi = [row for row in rows if row["xi"] == xi]
        entries = []
        for f in sizes.cooling_tcs:
            group = [row for row in at_xi if row["tc_fraction"] == f]
            energies = [row["energy"] for row in group if not np.isnan(row["energy"])]
            mean, _, sem = spread(energies) if energies else (np.nan, np.nan, np.nan)
            entries.append(
                {
                    "xi": xi,
                    "tc_fraction": f,
                    "tc": f * tau,
                    "collapsed": sum(r["collapsed"] for r in group),
                    "energy": float(mean),
                    "energy_sem": float(sem),
                    "elastic_share": float(np.mean([r["elastic_share"] for r in group])),
                    "wall_time": float(np.mean([r["wall_time"] for r in group])),
                }
            )
        # The reference: the smallest t_c at which no seed collapsed.
        reference = next((e for e in entries if e["collapsed"] == 0), None)
        for e in entries:
            gap = np.hypot(e["energy_sem"], reference["energy_sem"]) if reference else np.nan
            e["change"] = e["energy"] / reference["energy"] - 1.0 if reference else np.nan
            e["change_in_errors"] = (e["energy"] - reference["energy"]) / gap if reference and gap > 0 else np.nan
        table += entries

    def plot(ax, table):
        for xi in sizes.cooling_xis:
            line = [e for e in table if e["xi"] == xi and e["tc_fraction"] > 0 and not np.isnan(e["change"])]
            ax.errorbar(
                [e["tc_fraction"] for e in line],
                [e["change"] for e in line],
                yerr=[e["energy_sem"] / e["energy"] for e in line],
                fmt="o-",
                capsize=2,
                label=f"ξ = {xi:g}",
            )
        ax.axhline(0.0, color="k", lw=0.8)
        ax.set_xscale("log")
        ax.set_xlabel("t_c / mean free time at the start")
        ax.set_ylabel(f"energy at t = {sizes.cooling_at:g}, relative change")
        ax.legend(fontsize=8)

    caption = (
        f"The dissipation scene's t_c (N = {n}, its other parameters at their defaults; t_c as a fraction of "
        f"the mean free time at the start, {tau:.3g}): the kinetic energy at t = {sizes.cooling_at:g} against "
        f"t_c, relative to the smallest t_c at which no seed collapsed (t_c = 0 where that holds), mean and "
        f"standard error over {sizes.cooling_seeds} seeds; collapsed runs counted and left out. The default "
        f"is {TC_FRACTION:g}."
    )
    parameters = {
        "n": n,
        "xis": sizes.cooling_xis,
        "tc_fractions": sizes.cooling_tcs,
        "mean_free_time": tau,
        "at": sizes.cooling_at,
    }
    return write_knob(out, "cooling-tc", rows, table, caption, parameters, sizes.cooling_seeds, plot), table


def crater_n(out, sizes, **run):
    tasks = [dict(seed=seed, n=n) for n in sizes.crater_n for seed in range(sizes.crater_seeds)]
    results = run_all(runs.crater, tasks, **run)
    rows = [
        {
            "n": task["n"],
            "seed": r["seed"],
            "displaced_fraction": r["size"] / task["n"],
            "depth": r["depth"],
            "area": r["area"],
            "wall_time": r["wall_time"],
        }
        for task, r in zip(tasks, results)
    ]
    table = summarize(rows, ("n",), ("wall_time", "displaced_fraction", "depth", "area"))
    for entry in table:
        for measure in ("displaced_fraction", "depth", "area"):
            entry[f"{measure}_spread"] = entry[f"{measure}_std"] / entry[measure]

    def plot(ax, table):
        for measure in ("displaced_fraction", "depth", "area"):
            ax.plot([e["wall_time"] for e in table], [e[f"{measure}_spread"] for e in table], "o-", label=measure)
        for e in table:
            ax.annotate(f"N={e['n']}", (e["wall_time"], e["displaced_fraction_spread"]), fontsize=7)
        log_log(ax, "wall time per run (s)", "spread over seeds (std / mean)")

    caption = (
        f"Bed resolution: the spread of the crater measures over {sizes.crater_seeds} seeds against the wall "
        f"time of a run, for beds of {listed(sizes.crater_n)} discs (the default crater otherwise)."
    )
    return write_knob(out, "crater-n", rows, table, caption, {"n": sizes.crater_n}, sizes.crater_seeds, plot), table


def curve_error(curve, reference):
    """RMS gap over time between a recorded energy curve, read by linear
    interpolation between its frames, and the reference curve of the same run,
    in units of the initial energy."""
    t, e = curve[:, 0], curve[:, 1]
    inside = reference[:, 0] <= t[-1]
    gap = np.interp(reference[inside, 0], t, e) - reference[inside, 1]
    return float(np.sqrt(np.mean(gap**2)) / reference[0, 1])


def recording(out, sizes, **run):
    seeds = range(sizes.seeds)
    references = run_all(runs.crater, [dict(seed=seed, fps=REFERENCE_FPS) for seed in seeds], **run)
    tasks = [dict(seed=seed, fps=f, box_every=k) for f in sizes.fps for k in BOX_EVERY for seed in seeds]
    results = run_all(runs.crater_recorded, tasks, **run)
    rows = [
        {
            "fps": r["fps"],
            "box_every": r["box_every"],
            "seed": r["seed"],
            "frames": r["frames"],
            "wall_time": r["wall_time"],
            "recording_time": r["recording_time"],
            "recorder_share": r["recording_time"] / r["wall_time"],
            "megabytes": r["bytes"] / 1e6,
            "energy_curve_error": curve_error(r["energy_curve"], references[r["seed"]]["energy_curve"]),
        }
        for r in results
    ]
    table = summarize(
        rows, ("fps", "box_every"), ("frames", "wall_time", "recorder_share", "megabytes", "energy_curve_error")
    )

    def plot(ax, table):
        for k, marker in zip(BOX_EVERY, ("o-", "s--")):
            line = [e for e in table if e["box_every"] == k]
            ax.plot(
                [e["megabytes"] for e in line],
                [e["energy_curve_error"] for e in line],
                marker,
                label=f"discs every {k} frame{'s' if k > 1 else ''}",
            )
            for e in line:
                ax.annotate(
                    f"{e['fps']:g} fps, {e['wall_time']:.2f} s", (e["megabytes"], e["energy_curve_error"]), fontsize=7
                )
        log_log(ax, "recording size (MB)", "energy curve error (RMS, / E0)")

    caption = (
        f"Recording resolution (the default crater, recorded): file size and wall time against the error "
        f"of the recorded energy curve read between frames (RMS over time, against a {REFERENCE_FPS:g} fps run "
        f"of the same seed); mean over {sizes.seeds} seeds."
    )
    parameters = {"fps": sizes.fps, "box_every": BOX_EVERY}
    return write_knob(out, "recording", rows, table, caption, parameters, sizes.seeds, plot), table


KNOBS = {
    "gas-size": gas_size,
    "stop": stop,
    "tc": tc,
    "cooling-tc": cooling_tc,
    "crater-n": crater_n,
    "recording": recording,
}


def make_tradeoffs(out, quick=False, knobs=None, scheduler=None, workers=1, progress=None):
    """Every knob's (or those named in `knobs`) CSV, table and plot into `out`; returns the tables."""
    chosen = knobs or list(KNOBS)
    unknown = [k for k in chosen if k not in KNOBS]
    if unknown:
        raise ValueError(f"unknown knob(s) {unknown}: choose from {', '.join(KNOBS)}")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    sizes = QUICK if quick else FULL
    run = {"scheduler": scheduler, "workers": workers, "progress": progress}
    tables = {"sizes": asdict(sizes)}
    for name in chosen:
        _, tables[name] = KNOBS[name](out, sizes, **run)
    # The index lists every knob measured into `out`, this run's and earlier ones'.
    captions = [
        f"- {name} (`{name}.png`, the means in `{name}.md` and `.csv`, every run in `{name}-runs.csv`): "
        f"{json.loads((out / f'{name}.json').read_text())['caption']}"
        for name in KNOBS
        if (out / f"{name}.json").exists()
    ]
    (out / "tables.json").write_text(json.dumps(tables, indent=2, default=str))
    (out / "README.md").write_text(f"# gasviz trade-offs ({sizes.label} sizes)\n\n" + "\n".join(captions) + "\n")
    return tables
