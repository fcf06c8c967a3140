"""`gasviz scan brazil-nut`: the intruder's rise time against one parameter of the shaken bed, over seeds.

Every value runs with the same seeds. A run's rise time is when the
intruder's top first reached the bed's surface, in cycles of the floor and in
time; a run in which it did not rise by the end counts as not risen, and the
statistics of the rise time are over the runs that rose.
"""

import json
from pathlib import Path

from ..scenes.brazil import SCANNED, BrazilNutScene
from . import runs
from .ensemble import run_all
from .plots import plt, save_figure, scanned_axis
from .scan import checked, described, scanned
from .statistics import spread_of, summarize
from .tables import write_rows

MEASURES = ("rise_cycles", "rise_time")
COLUMNS = ("seed", "risen", *MEASURES, "final_height", "pair_collisions", "simulated_time", "wall_time")


def check_rise_scan(vary, values, seeds, bed):
    """A Brazil-nut scan's parameters checked (see scan.checked); returns (option name, name, values, bed)."""
    vary = scanned(vary, SCANNED, {})
    return (vary, *checked(BrazilNutScene, SCANNED, vary, values, seeds, bed))


def scan_rise(vary, values, seeds, scheduler=None, workers=None, progress=None, **bed):
    """One Brazil-nut run per (value, seed) of the parameter `vary`, the other BrazilNutScene parameters in
    `bed`. Returns the rows (COLUMNS after the scanned parameter's, by its name), in (value, seed) order,
    and the parameters the runs shared."""
    _, name, values, bed = check_rise_scan(vary, values, seeds, bed)
    tasks = [{**bed, name: value, "seed": seed} for value in values for seed in range(seeds)]
    results = run_all(runs.brazil_nut, tasks, scheduler=scheduler, workers=workers, progress=progress)
    rows = [{name: task[name], **{c: result[c] for c in COLUMNS}} for task, result in zip(tasks, results)]
    # The floor's frequency follows Gamma, and the intruder's mass its size unless given: not fixed.
    derived = {"omega"} | ({"mass_ratio"} if bed.get("mass_ratio") is None else set())
    fixed = {k: v for k, v in results[0]["parameters"].items() if k not in {name, "seed", *derived}}
    return rows, fixed


def statistics(rows, name):
    """Per value of `name`: the runs, how many rose, and the rise's mean, standard deviation and standard
    error over those that rose (None where none did)."""
    risen = {entry[name]: entry for entry in summarize([r for r in rows if r["risen"]], (name,), MEASURES)}
    out = []
    for value in dict.fromkeys(row[name] for row in rows):
        entry = risen.get(value, {})
        out.append(
            {
                "value": value,
                "runs": sum(1 for row in rows if row[name] == value),
                "risen": entry.get("runs", 0),
                **{m: spread_of(entry, m) for m in MEASURES},
            }
        )
    return out


def write_rise_scan(rows, fixed, out, vary):
    """DIR/brazil-nut-<vary>.csv (one row per run), .json (rows, statistics, fixed parameters) and .png/.pdf
    (the rise in cycles against the value, and the share of runs that rose)."""
    parameter = SCANNED[vary]
    stats = statistics(rows, parameter.name)
    result = {
        "vary": vary,
        "parameter": parameter.name,
        "unit": parameter.unit,
        "fixed": fixed,
        "rows": rows,
        "statistics": stats,
    }
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    stem = out / f"brazil-nut-{vary}"
    write_rows(stem.with_suffix(".csv"), rows, (parameter.name, *COLUMNS))
    result["caption"] = plot_rise(result, stem)
    stem.with_suffix(".json").write_text(json.dumps(result, indent=2))
    return result


def plot_rise(result, stem):
    parameter = SCANNED[result["vary"]]
    # Up to an aside or a colon: Gamma's help defines it after one.
    label = parameter.help.split(" (")[0].split(":")[0] + (f" ({parameter.unit})" if parameter.unit else "")
    name, stats = result["parameter"], result["statistics"]
    fig, (rise, share) = plt.subplots(1, 2, figsize=(9, 3.6), sharex=True, constrained_layout=True)
    risen = [r for r in result["rows"] if r["risen"]]
    rise.plot([r[name] for r in risen], [r["rise_cycles"] for r in risen], ".", color="0.7", label="runs")
    rose = [s for s in stats if s["risen"]]
    rise.errorbar(
        [s["value"] for s in rose],
        [s["rise_cycles"]["mean"] for s in rose],
        yerr=[s["rise_cycles"]["std"] for s in rose],
        fmt="o-",
        capsize=3,
        label="mean ± std",
    )
    scanned_axis(rise, [s["value"] for s in stats], label)
    rise.set_ylabel("rise time (floor cycles)")
    rise.legend(fontsize=7)
    share.plot([s["value"] for s in stats], [s["risen"] / s["runs"] for s in stats], "o-")
    share.set_ylim(-0.05, 1.05)
    share.set_xlabel(label)  # the axis is shared with the rise's
    share.set_ylabel("share of runs that rose")
    seeds = sorted({r["seed"] for r in result["rows"]})
    caption = (
        f"The intruder's rise time (its top reaching the bed's surface) in cycles of the floor against the "
        f"{label}: mean ± standard deviation over the runs that rose, of seeds {seeds[0]}-{seeds[-1]}, and "
        f"the share that rose by t = {result['fixed']['until_time']:g}. Fixed: "
        f"{described(result['fixed'], name)}."
    )
    return save_figure(fig, stem, caption, {"vary": result["vary"], "fixed": result["fixed"], "seeds": seeds})
