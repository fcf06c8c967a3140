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
from ..scenes.parameters import renamed
from . import runs
from ..scenes.crater import FLOOR_RADII, SCANNED
from .ensemble import run_all
from .plots import plt, save_figure, scanned_axis
from .statistics import fit_line, spread_of, summarize
from .tables import write_rows

OLD_NAMES = {"mass": "mass-ratio", "radius": "radius-ratio"}  # the scan's own names before, kept for one release
XI_SCAN_UNTIL = 0.3  # the default bed (xi = 0.5) is at 10 % of its energy at t = 0.31
MEASURES = ("size", "depth", "area")
# A run's row; its first column is named by the parameter scanned (mass_ratio, speed, ...).
COLUMNS = (
    "seed",
    "finished",
    *MEASURES,
    "reached_floor",
    "floor_clearance",
    "froude",
    "pair_collisions",
    "tc_elastic",
    "events",
    "simulated_time",
    "energy_fraction",
    "stop_reason",
    "wall_time",
)
FINISHED = ("energy_fraction", "time")  # the crater's own stop rules; a stalled run measured nothing


def scanned(vary, options=SCANNED, old_names=OLD_NAMES):
    """The option name of the parameter `vary` names among `options` (an option name, a Python name or one
    of `old_names`)."""
    name = str(vary).replace("_", "-")
    name = old_names.get(name, name)
    if name not in options:
        raise ParameterError(f"{{vary}} must be one of {', '.join(options)}, got {vary!r}", "vary")
    return name


def checked(scene, options, vary, values, seeds, fixed, unless_given=None):
    """A scan of `scene` in the parameter `vary` (an option name of `options`) checked, every value's scene
    among them, before anything runs: a bad value fails at once and says which. `unless_given` holds
    defaults of the scan's own for the fixed parameters. Returns the parameter's name, the values and the
    fixed parameters."""
    name = options[vary].name
    values = list(values)
    if not values:
        raise ParameterError("give at least one value to scan with {values}", "values")
    repeated = sorted({v for v in values if values.count(v) > 1})
    if repeated:
        raise ParameterError(
            f"{{values}}: {', '.join(f'{v:g}' for v in repeated)} repeated (each value already runs every seed)",
            "values",
        )
    if seeds < 1:
        raise ParameterError(f"{{seeds}} must be at least 1, got {seeds}", "seeds")
    fixed = renamed(scene.PARAMETERS, fixed)
    if name in fixed:
        raise ParameterError(f"{{{name}}} cannot be given with a scan in it: {{values}} sets it", name, "values")
    fixed = {**(unless_given or {}), **fixed}
    if options[vary].kind == "count":  # a count's values come as numbers from the command line
        values = [int(v) if float(v).is_integer() else v for v in values]
    for value in values:
        try:
            scene(**{**fixed, name: value})
        except ParameterError as error:
            raise ParameterError(f"{{values}} {value:g}: {error.template}", "values", *error.names) from None
    return name, values, fixed


def check_scan(vary, values, seeds, crater):
    """A crater scan's parameters checked (see `checked`); a scan in xi stops at XI_SCAN_UNTIL where no
    stop time is given."""
    vary = scanned(vary)
    return checked(
        CraterScene, SCANNED, vary, values, seeds, crater, {"until_time": XI_SCAN_UNTIL} if vary == "xi" else None
    )


def scan_crater(vary, values, seeds, scheduler=None, workers=None, progress=None, **crater):
    """One crater run per (value, seed) of the parameter `vary` (see `scanned`);
    `crater` holds the other CraterScene parameters (checked first, see
    check_scan). Returns the rows (dicts with COLUMNS, after the scanned
    parameter's, by its name) in (value, seed) order, and every parameter the
    runs shared (the scene's defaults included)."""
    name, values, crater = check_scan(vary, values, seeds, crater)
    tasks = [{**crater, name: value, "seed": seed} for value in values for seed in range(seeds)]
    results = run_all(runs.crater, tasks, scheduler=scheduler, workers=workers, progress=progress)
    rows = [scan_row(name, task[name], result) for task, result in zip(tasks, results)]
    fixed = {k: v for k, v in results[0]["parameters"].items() if k not in (name, "seed")}
    return rows, fixed


def scan_row(name, value, result):
    """One run's row (COLUMNS after the scanned parameter `name`) from its result (`runs.crater`)."""
    impact = result["impact"] or {}  # in gravity only
    return {
        name: value,
        "seed": result["seed"],
        "finished": result["stop_reason"] in FINISHED,
        "froude": impact.get("froude"),
        **{c: result[c] for c in COLUMNS[2:] if c != "froude"},
    }


def statistics(rows, name):
    """Per value of the scanned parameter `name`, over the runs that finished:
    their number, how many stalled, how many reached the floor, and each
    measure's mean, standard deviation and standard error."""
    finished = [row for row in rows if row["finished"]]
    table = {entry[name]: entry for entry in summarize(finished, (name,), MEASURES)}
    out = []
    for value in dict.fromkeys(row[name] for row in rows):
        entry = table.get(value, {"runs": 0})
        out.append(
            {
                "value": value,
                "runs": entry["runs"],
                "stalled": sum(1 for row in rows if row[name] == value and not row["finished"]),
                "reached_floor": sum(1 for row in finished if row[name] == value and row["reached_floor"]),
                **{m: spread_of(entry, m, math.nan) for m in MEASURES},
            }
        )
    return out


def fits(stats):
    """How each measure's mean follows the scanned value (see `fit_line`), over
    the values with finished runs none of which reached the floor."""
    stats = [s for s in stats if s["runs"] and not s["reached_floor"]]
    fitted = {m: fit_line([s["value"] for s in stats], [s[m]["mean"] for s in stats]) for m in MEASURES}
    return {m: fit for m, fit in fitted.items() if fit is not None}


def scan_result(rows, fixed, vary):
    """A scan's result from its rows: what was varied, the fixed parameters, the rows, the statistics per
    value and the fits (see statistics, fits)."""
    vary = scanned(vary)
    name = SCANNED[vary].name
    stats = statistics(rows, name)
    return {
        "vary": vary,
        "parameter": name,
        "unit": SCANNED[vary].unit,
        "fixed": fixed,
        "rows": rows,
        "statistics": stats,
        "fits": fits(stats),
    }


def write_scan(rows, fixed, out, vary):
    """DIR/crater-<vary>.csv (one row per run), .json (rows, statistics, fits
    and the fixed parameters) and .png/.pdf (mean and spread per value)."""
    result = scan_result(rows, fixed, vary)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    stem = out / f"crater-{result['vary']}"
    write_rows(stem.with_suffix(".csv"), rows, (result["parameter"], *COLUMNS))
    result["caption"] = plot_scan(result, stem)
    stem.with_suffix(".json").write_text(json.dumps(result, indent=2))
    return result


LABELS = {"size": "bed discs displaced", "depth": "depth (length)", "area": "excavated area (length²)"}


def axis_label(result):
    """The scanned parameter as the x axis names it: its help's words and its unit."""
    parameter = SCANNED[result["vary"]]
    return f"{parameter.help.split(' (')[0]}" + (f" ({parameter.unit})" if parameter.unit else "")


def draw_scan(axes, result):
    """Each measure against the scanned value on its axis: the runs (crosses: those that reached the
    floor), the mean and spread per value, and the fit's R² in the title. Returns the runs that reached
    the floor."""
    stats = [s for s in result["statistics"] if s["runs"]]
    name = result["parameter"]
    x = [s["value"] for s in stats]
    floored = [r for r in result["rows"] if r["finished"] and r["reached_floor"]]
    for ax, measure in zip(axes, MEASURES):
        clear = [(r[name], r[measure]) for r in result["rows"] if r["finished"] and not r["reached_floor"]]
        if clear:
            ax.plot(*zip(*clear), ".", color="0.7", label="runs")
        if floored:
            ax.plot(
                [r[name] for r in floored],
                [r[measure] for r in floored],
                "x",
                color="C3",
                label=f"runs that reached the floor (within {FLOOR_RADII:g} projectile radii)",
            )
        ax.errorbar(
            x,
            [s[measure]["mean"] for s in stats],
            yerr=[s[measure]["std"] for s in stats],
            fmt="o-",
            capsize=3,
            label="mean ± std",
        )
        fit = result["fits"].get(measure)
        if fit and fit["r2"] is not None:
            ax.set_title(
                f"R² = {fit['r2']:.3f}"
                + (f", exponent {fit['power_law_exponent']:.2f}" if "power_law_exponent" in fit else ""),
                fontsize=9,
            )
        scanned_axis(ax, x, axis_label(result))
        ax.set_ylabel(LABELS[measure])
    axes[0].legend(fontsize=7)
    return floored


def plot_scan(result, stem):
    fig, axes = plt.subplots(1, len(MEASURES), figsize=(12, 3.6), constrained_layout=True)
    floored = draw_scan(axes, result)
    seeds = sorted({r["seed"] for r in result["rows"]})
    stalled = sum(s["stalled"] for s in result["statistics"])
    fixed = result["fixed"]
    caption = (
        f"Crater measures against the {axis_label(result)}: mean ± standard deviation over "
        f"seeds {seeds[0]}-{seeds[-1]} (the same beds for every value), in a bed of {fixed['n']:,} discs "
        f"{fixed['bed_depth']:g} deep and {fixed['width']:g} wide at packing {fixed['packing']:g}"
        + (f"; {stalled} stalled runs left out" if stalled else "")
        + (
            f"; {len(floored)} runs reached the floor (red crosses), left out of the fits"
            if floored
            else "; no run reached the floor"
        )
        + f". Fixed: {described(fixed, result['parameter'])}."
    )
    return save_figure(fig, stem, caption, {"vary": result["vary"], "fixed": fixed, "seeds": seeds})


def described(fixed, scanned_name):
    """The fixed parameters in words: `name value`, the scanned one and the bed's left out."""
    shown = {
        k: v
        for k, v in fixed.items()
        if k not in (scanned_name, "n", "bed_depth", "width", "packing") and v is not None
    }
    return ", ".join(
        f"{k.replace('_', ' ')} {v:g}" if isinstance(v, float) else f"{k.replace('_', ' ')} {v}"
        for k, v in shown.items()
    )
