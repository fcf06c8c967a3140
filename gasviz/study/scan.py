"""`gasviz scan crater`: crater measures against one projectile parameter, over seeds.

Every value runs with the same seeds (the same beds), so differences between
values are not differences between beds. A scan in xi stops every run at one
simulated time instead of at a fraction of the energy: near xi = 1 the energy
hardly falls and the bed boils before it does.
"""

import json
import math
from pathlib import Path

from ..scenes import CraterScene
from ..scenes.checks import ParameterError
from . import runs
from .ensemble import run_all
from .plots import plt, save_figure
from .statistics import fit_line, summarize
from .tables import write_rows

# Scanned name -> CraterScene parameter.
PARAMETERS = {"mass": "mass_ratio", "speed": "speed", "radius": "radius_ratio", "xi": "xi"}
XI_SCAN_UNTIL = 0.3  # the default bed (xi = 0.5) is at 10 % of its energy at t = 0.31
MEASURES = ("size", "depth", "area")
# A run's row; its first column is named by the quantity scanned (mass, speed, radius or xi).
COLUMNS = ("seed", "finished", *MEASURES, "pair_collisions", "tc_elastic", "events", "simulated_time",
           "energy_fraction", "stop_reason", "wall_time")
FINISHED = ("energy_fraction", "time")  # the crater's own stop rules; a stalled run measured nothing


def check_scan(vary, values, seeds, crater):
    """The scan's parameters checked, every value's scene among them, before
    anything runs: a bad value fails at once and says which. Returns the
    CraterScene parameter scanned, the values and the fixed parameters (with a
    scan in xi's stop time)."""
    if vary not in PARAMETERS:
        raise ParameterError(f"{{vary}} must be one of {', '.join(PARAMETERS)}, got {vary!r}", "vary")
    values = list(values)
    if not values:
        raise ParameterError("give at least one value to scan with {values}", "values")
    repeated = sorted({v for v in values if values.count(v) > 1})
    if repeated:
        raise ParameterError(f"{{values}}: {', '.join(f'{v:g}' for v in repeated)} repeated (each value already "
                             f"runs every seed)", "values")
    if seeds < 1:
        raise ParameterError(f"{{seeds}} must be at least 1, got {seeds}", "seeds")
    name = PARAMETERS[vary]
    if name in crater:
        raise ParameterError(f"{{{name}}} cannot be given with a scan in {vary}: {{values}} sets it", name, "values")
    if vary == "xi" and crater.get("until") is None:
        crater = {**crater, "until": XI_SCAN_UNTIL}
    for value in values:
        try:
            CraterScene(**{**crater, name: value})
        except ParameterError as error:
            raise ParameterError(f"{{values}} {value:g}: {error.template}", "values", *error.names) from None
    return name, values, crater


def scan_crater(vary, values, seeds, scheduler=None, workers=None, progress=None, **crater):
    """One crater run per (value, seed); `crater` holds the other CraterScene
    parameters (checked first, see check_scan). Returns the rows (dicts with
    COLUMNS, after the scanned quantity's) in (value, seed) order, and every
    parameter the runs shared (the scene's defaults included)."""
    name, values, crater = check_scan(vary, values, seeds, crater)
    tasks = [{**crater, name: value, "seed": seed} for value in values for seed in range(seeds)]
    results = run_all(runs.crater, tasks, scheduler=scheduler, workers=workers, progress=progress)
    rows = [scan_row(vary, task[name], result) for task, result in zip(tasks, results)]
    fixed = {k: v for k, v in results[0]["parameters"].items() if k not in (name, "seed")}
    return rows, fixed


def scan_row(vary, value, result):
    """One run's row (COLUMNS after the scanned quantity) from its result (`runs.crater`)."""
    return {vary: value, "seed": result["seed"], "finished": result["stop_reason"] in FINISHED,
            **{c: result[c] for c in COLUMNS[2:]}}


def statistics(rows, vary):
    """Per scanned value, over the runs that finished: their number, how many
    stalled, and each measure's mean, standard deviation and standard error."""
    finished = [row for row in rows if row["finished"]]
    table = {entry[vary]: entry for entry in summarize(finished, (vary,), MEASURES)}
    out = []
    for value in dict.fromkeys(row[vary] for row in rows):
        entry = table.get(value, {"runs": 0})
        out.append({"value": value, "runs": entry["runs"],
                    "stalled": sum(1 for row in rows if row[vary] == value and not row["finished"]),
                    **{m: {k: entry.get(f"{m}{suffix}", math.nan) for k, suffix in
                           (("mean", ""), ("std", "_std"), ("sem", "_sem"))} for m in MEASURES}})
    return out


def fits(stats):
    """How each measure's mean follows the scanned value (see `fit_line`), over the values with finished runs."""
    stats = [s for s in stats if s["runs"]]
    fitted = {m: fit_line([s["value"] for s in stats], [s[m]["mean"] for s in stats]) for m in MEASURES}
    return {m: fit for m, fit in fitted.items() if fit is not None}


def write_scan(rows, fixed, out, vary):
    """DIR/crater-<vary>.csv (one row per run), .json (rows, statistics, fits
    and the fixed parameters) and .png/.pdf (mean and spread per value)."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    stem = out / f"crater-{vary}"
    write_rows(stem.with_suffix(".csv"), rows, (vary, *COLUMNS))
    stats = statistics(rows, vary)
    result = {"vary": vary, "parameter": PARAMETERS[vary], "fixed": fixed, "rows": rows,
              "statistics": stats, "fits": fits(stats)}
    result["caption"] = plot_scan(result, stem)
    stem.with_suffix(".json").write_text(json.dumps(result, indent=2))
    return result


def plot_scan(result, stem):
    stats = [s for s in result["statistics"] if s["runs"]]
    x = [s["value"] for s in stats]
    fig, axes = plt.subplots(1, len(MEASURES), figsize=(11, 3.4), constrained_layout=True)
    labels = {"size": "displaced bed discs", "depth": "depth", "area": "excavated area"}
    for ax, measure in zip(axes, MEASURES):
        rows = [(r[result["vary"]], r[measure]) for r in result["rows"] if r["finished"]]
        ax.plot(*zip(*rows), ".", color="0.7", label="runs")
        ax.errorbar(x, [s[measure]["mean"] for s in stats], yerr=[s[measure]["std"] for s in stats],
                    fmt="o-", capsize=3, label="mean ± std")
        fit = result["fits"].get(measure)
        if fit and fit["r2"] is not None:
            ax.set_title(f"R² = {fit['r2']:.3f}" + (f", exponent {fit['power_law_exponent']:.2f}"
                                                     if "power_law_exponent" in fit else ""), fontsize=9)
        ax.set_xlabel("restitution ξ (every collision)" if result["vary"] == "xi" else
                      f"projectile {result['vary']} ({result['parameter']})")
        ax.set_ylabel(labels[measure])
    axes[0].legend(fontsize=8)
    seeds = sorted({r["seed"] for r in result["rows"]})
    stalled = sum(s["stalled"] for s in result["statistics"])
    caption = (f"Crater measures against {result['parameter']}: mean ± standard deviation over seeds "
               f"{seeds[0]}-{seeds[-1]} (the same beds for every value)"
               + (f"; {stalled} stalled runs left out" if stalled else "") + f". Fixed: {result['fixed']}.")
    return save_figure(fig, stem, caption, {"vary": result["vary"], "fixed": result["fixed"], "seeds": seeds})
