"""The homogeneous cooling state against kinetic theory: the cooling scene's
gas run over seeds and measured as `docs/study.md` tabulates it (Haff's
cooling rate, the fourth cumulant a2, a mixture's temperature ratio, the
clustering instability), each beside its prediction in `gasviz.theory`.

`cooling_run` is one run, a plain function of plain arguments (for
`ensemble.run_all`); the functions after it are ensembles of such runs, each
returning the measured mean, its standard error and the theory; `cooling_table`
writes them all as a table."""

import math

import numpy as np

import sim

from .. import theory
from ..analysis import trapezoid
from ..recording.picture import FieldGrid
from ..scenes import CoolingScene
from .ensemble import run_all
from .tables import write_table

# Haff's law is fitted from here (collisions per disc: Maxwell's law has relaxed to the scaling state)
# until the temperature has fallen by exp(COOLED): far enough for the fit to see the law's curvature.
HAFF_FROM, COOLED = 5.0, 6.0


def cooling_run(seed, checkpoints, **parameters):
    """The cooling scene (`parameters` as its options) from its start through
    `checkpoints` (collisions per disc, increasing): what CoolingScene.measure
    reads at the start and at each, and the scene's own numbers."""
    sim.load_kernels(periodic=True)
    scene = CoolingScene(seed=seed, **parameters)
    simulation = scene.build()
    grid = FieldGrid(simulation.box, simulation.n)
    measures = [scene.measure(simulation, grid)]
    for collisions in checkpoints:
        simulation.run(collisions_per_disc=collisions)
        measures.append(scene.measure(simulation, grid))
    return {
        "seed": seed,
        "n": scene.n,
        "size": scene.size,
        "zeta0": scene.zeta0,
        "measures": measures,
        "pair_collisions": simulation.pair_collisions,
    }


def collisions_to_cool(xi, cooled=COOLED):
    """Collisions per disc in which a homogeneous gas's temperature falls by exp(cooled): each
    collision per disc takes ln T down by zeta / omega = (1 - xi^2) / 2 (Enskog's, both go as chi)."""
    return cooled / (0.5 * (1.0 - xi**2))


def mean_and_error(values):
    """The mean over seeds and its standard error."""
    values = np.asarray(values, float)
    return float(values.mean()), float(values.std(ddof=1) / math.sqrt(len(values))) if len(values) > 1 else math.nan


def _runs(parameters, seeds, checkpoints, **run):
    return run_all(cooling_run, [dict(seed=seed, checkpoints=list(checkpoints), **parameters) for seed in seeds], **run)


def haff(xi, packing, size=0.5, seeds=range(16), points=40, **run):
    """The cooling rate over Enskog's with Sonine's a2 (Haff's law's slope of T^(-1/2) against time),
    fitted from HAFF_FROM collisions per disc until T has fallen by exp(COOLED), in a box `size` L_c
    wide: mean and standard error over seeds; the same split into its two factors, the collision
    frequency over Enskog's and the cooling per collision over (1 - xi^2)(1 + 3 a2 / 16) / 2; and the
    discs in the box."""
    end = HAFF_FROM + collisions_to_cool(xi)
    checkpoints = np.linspace(HAFF_FROM, end, points)
    results = _runs(dict(xi=xi, packing=packing, size=size), seeds, checkpoints, **run)
    scene = CoolingScene(xi=xi, packing=packing, size=size)
    frequency = scene.collision_frequency()  # at T = 1; it goes as sqrt(T)
    per_collision = 0.5 * (1.0 - xi**2) * (1.0 + 3.0 * theory.sonine_a2(xi) / 16.0)
    rates, frequencies, coolings = [], [], []
    for r in results:
        calm = r["measures"][1:]
        times, kT, collisions = (np.array([m[key] for m in calm]) for key in ("time", "kT", "collisions_per_disc"))
        rates.append(scene.cooling_rate_over_theory(calm))
        enskog = frequency * trapezoid(np.sqrt(kT), times)  # the collisions per disc Enskog's rate gives
        frequencies.append((collisions[-1] - collisions[0]) / enskog)
        coolings.append(-np.polyfit(collisions, np.log(kT), 1)[0] / per_collision)
    return {
        "measured": mean_and_error(rates),
        "theory": 1.0,
        "n": results[0]["n"],
        "collision_frequency": mean_and_error(frequencies),
        "per_collision": mean_and_error(coolings),
        "shear_largest": max(max(m["shear"] for m in r["measures"]) for r in results),
    }


def shape(xi, packing=0.01, size=0.5, seeds=range(16), collisions=200.0, points=20, **run):
    """The fourth cumulant a2 in the scaling state (from SETTLED collisions per disc), averaged over
    checkpoints and seeds, beside Sonine's: a dilute gas, in a box `size` L_c wide."""
    checkpoints = np.linspace(20.0, collisions, points)
    results = _runs(dict(xi=xi, packing=packing, size=size), seeds, checkpoints, **run)
    per_seed = [np.mean([m["a2"]["discs"] for m in r["measures"][1:]]) for r in results]
    return {"measured": mean_and_error(per_seed), "theory": theory.sonine_a2(xi), "n": results[0]["n"]}


def temperature_ratio(
    xi,
    mass_ratio=4.0,
    radius_ratio=1.0,
    fraction=0.5,
    packing=0.01,
    n=1000,
    seeds=range(8),
    collisions=None,
    points=20,
    **run,
):
    """T_second / T_first in the cooling state, averaged from 20 collisions per disc until T has fallen
    by exp(COOLED), beside Garzo and Dufty's: mean, standard error."""
    collisions = collisions_to_cool(xi) if collisions is None else collisions
    checkpoints = np.linspace(20.0, max(collisions, 40.0), points)
    parameters = dict(xi=xi, packing=packing, n=n, fraction=fraction, mass_ratio=mass_ratio, radius_ratio=radius_ratio)
    results = _runs(parameters, seeds, checkpoints, **run)
    scene = CoolingScene(**parameters)
    per_seed = [np.mean([m["ratio"] for m in r["measures"][1:]]) for r in results]
    return {
        "measured": mean_and_error(per_seed),
        "theory": scene.temperature_ratio(),
        "n": n,
        "box_over_critical": scene.size,
    }


def instability(xi, packing, size, seeds=range(4), collisions=300.0, points=60, **run):
    """The longest shear wave and the density in a box `size` L_c wide over `collisions` per disc: its
    growth per ln(T0 / T) while it grows linearly (CoolingScene.shear_growth) beside the theory's, the
    largest it reached over its noise, and the rise of the density's variance."""
    checkpoints = np.linspace(collisions / points, collisions, points)
    results = _runs(dict(xi=xi, packing=packing, size=size), seeds, checkpoints, **run)
    scene = CoolingScene(xi=xi, packing=packing, size=size)
    growths = [g for g in (scene.shear_growth(r["measures"]) for r in results) if g is not None]
    largest = [max(m["shear"] for m in r["measures"]) for r in results]
    rises = [scene.density_rise(r["measures"]) for r in results]
    return {
        "growth": mean_and_error(growths) if growths else (math.nan, math.nan),
        "growth_theory": theory.shear_growth(xi, scene.side, scene.critical),
        "shear_largest": largest,
        "density_rise": rises,
        "n": scene.n,
        "collisions": collisions,
        "seeds_growing": len(growths),
    }


# The cases docs/study.md tabulates: (xi, packing) for Haff's law; xi for a2; (xi, radius ratio) for the
# mixture of masses 1 and 4, half and half; (xi, packing, box sizes in L_c) for the instability.
HAFF_CASES = ((0.9, 0.05), (0.7, 0.05), (0.9, 0.2), (0.7, 0.2))
SHAPE_CASES = (0.9, 0.7, 0.5)
MIXTURE_CASES = ((0.9, 1.0), (0.8, 1.0), (0.9, 2.0))
INSTABILITY_CASE = (0.9, 0.05, (0.5, 2.0))


def cooling_table(out, seeds=1, **run):
    """Every case above measured beside its theory, as out/cooling-theory.{md,csv,json}; `seeds`
    scales the ensembles (1: 128 seeds for Haff's law, 16 for a2, 8 for a mixture, 4 for the
    instability). Returns (the caption, the rows as dicts)."""
    rows = []

    def some(base):
        return range(max(2, round(base * seeds)))

    def row(quantity, case, n, result, reference):
        measured, error = result["measured"]
        rows.append(
            {
                "quantity": quantity,
                "case": case,
                "N": n,
                "measured": measured,
                "error": error,
                "theory": result["theory"],
                "reference": reference,
            }
        )

    for xi, packing in HAFF_CASES:
        r = haff(xi, packing, seeds=some(128), **run)
        row(
            "cooling rate / Enskog's",
            f"xi {xi:g}, packing {packing:g}, L = L_c / 2",
            r["n"],
            r,
            "Haff; Enskog rate with Sonine a2 (van Noije and Ernst 1998)",
        )
    for xi in SHAPE_CASES:
        r = shape(xi, seeds=some(16), **run)
        row("a2", f"xi {xi:g}, packing 0.01, L = L_c / 2", r["n"], r, "first Sonine (van Noije and Ernst 1998)")
    for xi, radius_ratio in MIXTURE_CASES:
        r = temperature_ratio(xi, radius_ratio=radius_ratio, seeds=some(8), **run)
        sizes = "equal radii" if radius_ratio == 1.0 else f"radii 1 : {radius_ratio:g}"
        row(
            "T_heavy / T_light",
            f"xi {xi:g}, masses 1 : 4, {sizes}, packing 0.01",
            r["n"],
            r,
            "Garzo and Dufty, PRE 60, 5706 (1999)",
        )
    xi, packing, sizes = INSTABILITY_CASE
    for size in sizes:
        r = instability(xi, packing, size, seeds=some(4), **run)
        case = f"xi {xi:g}, packing {packing:g}, L = {size:g} L_c, {r['collisions']:g} collisions per disc"
        if r["growth_theory"] > 0:
            row(
                "shear wave growth per ln(T0 / T)",
                case,
                r["n"],
                {"measured": r["growth"], "theory": r["growth_theory"]},
                "Brey, Ruiz-Montero and Cubero (1996)",
            )
        rows.append(
            {
                "quantity": "largest shear wave / noise",
                "case": case,
                "N": r["n"],
                "measured": float(np.mean(r["shear_largest"])),
                "error": float(np.std(r["shear_largest"])),
                "theory": "grows" if size > 1 else "does not grow",
                "reference": "L_c of the same",
            }
        )
        rows.append(
            {
                "quantity": "density variance, largest / start",
                "case": case,
                "N": r["n"],
                "measured": float(np.mean(r["density_rise"])),
                "error": float(np.std(r["density_rise"])),
                "theory": "rises (clusters)" if size > 1 else "stays",
                "reference": "",
            }
        )
    columns = list(rows[0])
    caption = write_table(
        out / "cooling-theory",
        columns,
        [[r[c] for c in columns] for r in rows],
        "The homogeneous cooling state measured beside kinetic theory (gasviz.study.cooling): "
        "mean over seeds and its standard error (for the instability's amplitudes, their spread).",
        {"seeds": seeds, "haff_from": HAFF_FROM, "cooled": COOLED},
    )
    return caption, rows
