"""`gasviz figures`: the study's figures (PNG and PDF) and tables (Markdown and
CSV), each with its parameters and seeds in a side-car JSON and in the index
(DIR/README.md) that lists every caption beside the file it belongs to.

1. speeds-equilibrium: pooled speeds at equilibrium against 2D Maxwell-Boltzmann.
2. kde-deviation: a Gaussian KDE of them minus the law; its L2 norm; KS tests.
3. speeds-mixture: speed histograms per species, initial and final.
4. table1-mixture: mean speed and kinetic energy per species, with errors, beside
   kinetic theory and the study's Table 1.
5. dissipation, temperature-ratio: mean kinetic energies against time for several
   xi (mean and spread over seeds), and the species' temperature ratio.
6. crater-snapshots, crater-mass: the impact, discs coloured by displacement; the
   crater against the projectile's mass over seeds.
7. cooling-theory: beyond the study, the homogeneous cooling state in a periodic
   box against kinetic theory (gasviz.study.cooling).
"""

import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
from matplotlib.colors import Normalize
from matplotlib.collections import EllipseCollection
from scipy import stats

from ..analysis import kde_deviation, maxwell_cdf, maxwell_ks, maxwell_pdf, trapezoid
from . import runs
from .ensemble import run_all
from .plots import plt, save_figure
from .cooling import cooling_table
from .scan import scan_crater, write_scan
from .statistics import spread
from .tables import write_table

# The study's Table 1 (m0 = 10, v0 = 5): mean speed and mean kinetic energy per species.
STUDY_TABLE1 = {"light": (7.004963, 311.848540), "heavy": (3.512830, 313.151460)}


@dataclass(frozen=True, kw_only=True)
class FigureSizes:
    """How big each part of the study runs."""

    label: str
    gas_n: int  # problems 1 and 2: the discs
    mixture_seeds: int  # problem 2: Table 1's errors are over these
    snapshots_at: tuple  # problems 1 and 2: collisions per disc of the pooled snapshots
    dissipation_n: int  # problem 3: the discs
    dissipation_seeds: int  # problem 3: the spread of the curves is over these
    crater_n: int  # problem 4: the bed's discs in the snapshots (the study's bed, half the box deep)
    crater_bed: dict  # problem 4: the scan's bed (discs, depth), deep enough for the heaviest projectile
    crater_masses: tuple  # problem 4: the projectile masses scanned
    crater_seeds: int  # problem 4: seeds per mass
    cooling_seeds: float  # beyond: the cooling state's ensembles, in units of cooling_table's


# The study's sizes: N = 50 000, 8 seeds for problem 3, 2 000 bed discs. The study's bed (half the box
# deep) stops a projectile of 25 bed-disc masses 5 of its radii above the floor and one of 50 on it: the
# scan's bed is twice as deep, with twice the discs (the same discs), and a projectile of 50 stays 12 of
# its radii clear of the floor. The quick sizes' coarser discs let a projectile dig deeper (0.81 at 40
# masses, 500 discs a half box): their bed is three times as deep.
FULL = FigureSizes(
    label="full",
    gas_n=50_000,
    mixture_seeds=8,
    snapshots_at=(30, 35, 40, 45, 50),
    dissipation_n=4000,
    dissipation_seeds=8,
    crater_n=2000,
    crater_bed={"n": 4000, "bed_depth": 1.0},
    crater_masses=(5, 10, 15, 20, 25, 30, 35, 40, 45, 50),
    crater_seeds=5,
    cooling_seeds=2,
)
QUICK = FigureSizes(
    label="quick",
    gas_n=5000,
    mixture_seeds=4,
    snapshots_at=(30, 35, 40, 45, 50),
    dissipation_n=1000,
    dissipation_seeds=3,
    crater_n=500,
    crater_bed={"n": 1500, "bed_depth": 1.5},
    crater_masses=(10, 25, 40),
    crater_seeds=2,
    cooling_seeds=0.25,
)


def equilibrium(out, sizes, seed=0, **run):
    """Figures 1 and 2 and their numbers (a small table)."""
    r = run_all(
        runs.gas_snapshots,
        [dict(scene="equilibrium", seed=seed, n=sizes.gas_n, snapshots_at=sizes.snapshots_at)],
        **run,
    )[0]
    p, mass, kT = r["parameters"], r["masses"][0], r["kT"]
    pooled = r["snapshots"].ravel()
    where = (
        f"N = {p['n']}, r = {p['radius']}, m = {p['mass']}, v0 = {p['v0']}, seed {seed}; "
        f"{len(sizes.snapshots_at)} snapshots pooled at {', '.join(map(str, sizes.snapshots_at))} "
        f"collisions per disc"
    )
    parameters = {**p, "seed": seed, "snapshots_at": list(sizes.snapshots_at), "sizes": sizes.label}

    fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
    top = 4.0 * math.sqrt(kT / mass)
    ax.hist(pooled, bins=80, range=(0, top), density=True, alpha=0.6, label="simulation (pooled)")
    grid = np.linspace(0, top, 300)
    ax.plot(grid, maxwell_pdf(grid, mass, kT), "k-", label=f"2D Maxwell-Boltzmann, kT = {kT:.4g}")
    ax.axvline(p["v0"], color="C3", ls="--", label=f"initial: every speed v0 = {p['v0']:g} (a delta)")
    ax.set_xlabel("speed v (box widths / time)")
    ax.set_ylabel("p(v) (time / box width)")
    ax.legend(fontsize=8)
    captions = [
        (
            "speeds-equilibrium.png",
            save_figure(
                fig,
                out / "speeds-equilibrium",
                f"Speeds at equilibrium against the 2D Maxwell-Boltzmann law. {where}.",
                parameters,
            ),
        )
    ]

    grid, density, law, l2 = kde_deviation(pooled, mass, kT)
    final = r["snapshots"][-1]
    ks = stats.kstest(final, lambda v: maxwell_cdf(v, mass, kT))
    pooled_ks = maxwell_ks(pooled, mass, kT)
    fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
    ax.plot(grid, density - law, "C0-")
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_xlabel("speed v (box widths / time)")
    ax.set_ylabel("KDE - p(v) (time / box width)")
    ax.set_title(
        f"L2 = {l2:.3g} (law's own L2: {math.sqrt(trapezoid(law**2, grid)):.3g}); KS p = {ks.pvalue:.3g}", fontsize=9
    )
    captions.append(
        (
            "kde-deviation.png",
            save_figure(
                fig,
                out / "kde-deviation",
                "Gaussian KDE (scipy, Scott's bandwidth, odd reflection at v = 0) of the pooled speeds minus the "
                f"Maxwell law: L2 norm {l2:.4g}. KS test of the last snapshot alone (independent speeds): "
                f"D = {ks.statistic:.4g}, p = {ks.pvalue:.3g}; pooled D = {pooled_ks:.4g}. {where}.",
                parameters,
            ),
        )
    )
    numbers = [
        ["kT (E/N)", kT],
        ["KDE L2 deviation", l2],
        ["KS D, last snapshot", float(ks.statistic)],
        ["KS p-value, last snapshot", float(ks.pvalue)],
        ["KS D, pooled", pooled_ks],
        ["pooled speeds", int(pooled.size)],
    ]
    captions.append(
        (
            "equilibrium.md",
            write_table(
                out / "equilibrium",
                ["quantity", "value"],
                numbers,
                "The equilibrium's numbers: kT, the KDE's L2 deviation from the Maxwell law, the KS distance and "
                f"p-value of the last snapshot, the pooled KS distance. {where}.",
                parameters,
            ),
        )
    )
    return captions, {"kT": kT, "l2": l2, "ks_statistic": float(ks.statistic), "ks_pvalue": float(ks.pvalue)}


def mixture(out, sizes, **run):
    """Figure 3 and Table 1."""
    tasks = [
        dict(scene="mixture", seed=seed, n=sizes.gas_n, snapshots_at=sizes.snapshots_at)
        for seed in range(sizes.mixture_seeds)
    ]
    results = run_all(runs.gas_snapshots, tasks, **run)
    first = results[0]
    p, kT = first["parameters"], first["kT"]
    masses = {"light": p["mass"], "heavy": p["mass"] * p["mass_ratio"]}
    seeds = list(range(sizes.mixture_seeds))
    where = (
        f"N = {p['n']} (half m0 = {p['mass']:g}, half {p['mass_ratio']:g} m0), r = {p['radius']}, "
        f"v0 = {p['v0']}, seeds {seeds[0]}-{seeds[-1]}; snapshots at "
        f"{', '.join(map(str, sizes.snapshots_at))} collisions per disc"
    )
    parameters = {**p, "seeds": seeds, "snapshots_at": list(sizes.snapshots_at), "sizes": sizes.label}

    fig, axes = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    for ax, (label, name) in zip(axes, enumerate(masses)):
        pooled = np.concatenate([r["snapshots"][:, r["species"] == label].ravel() for r in results])
        top = 4.0 * math.sqrt(kT / masses[name])
        ax.hist(pooled, bins=60, range=(0, top), density=True, alpha=0.6, label="final (pooled)")
        grid = np.linspace(0, top, 300)
        ax.plot(grid, maxwell_pdf(grid, masses[name], kT), "k-", label="Maxwell at the common kT")
        ax.axvline(p["v0"], color="C3", ls="--", label=f"initial: all at v0 = {p['v0']:g}")
        ax.set_title(f"{name} discs, m = {masses[name]:g}")
        ax.set_xlabel("speed v (box widths / time)")
        ax.legend(fontsize=8)
    axes[0].set_ylabel("p(v) (time / box width)")
    captions = [
        (
            "speeds-mixture.png",
            save_figure(
                fig,
                out / "speeds-mixture",
                f"Speeds per species, initially (every disc at v0) and at equilibrium, against "
                f"the 2D Maxwell-Boltzmann law at the run's kT = {kT:.4g}. {where}.",
                parameters,
            ),
        )
    ]

    rows, table = [], {}
    for label, name in enumerate(masses):
        per_seed = np.array(
            [
                [
                    r["snapshots"][:, r["species"] == label].mean(),
                    0.5 * masses[name] * (r["snapshots"][:, r["species"] == label] ** 2).mean(),
                ]
                for r in results
            ]
        )
        mean, _, error = spread(per_seed)
        theory = (math.sqrt(math.pi * kT / (2 * masses[name])), kT)
        study = STUDY_TABLE1[name]
        table[name] = {
            "mean_speed": (mean[0], error[0], theory[0]),
            "mean_kinetic_energy": (mean[1], error[1], theory[1]),
        }
        rows.append(
            [
                name,
                masses[name],
                float(mean[0]),
                float(error[0]),
                theory[0],
                study[0],
                float(mean[1]),
                float(error[1]),
                theory[1],
                study[1],
            ]
        )
    captions.append(
        (
            "table1-mixture.md",
            write_table(
                out / "table1-mixture",
                [
                    "species",
                    "mass",
                    "mean speed",
                    "speed error",
                    "speed theory",
                    "speed (study)",
                    "mean kinetic energy",
                    "energy error",
                    "kT (theory)",
                    "energy (study)",
                ],
                rows,
                "Table 1: per species mean speed and mean kinetic energy (errors: standard error over "
                f"{len(results)} seeds of each seed's pooled mean) against kinetic theory (equal kT = E/N, mean speed "
                f"sqrt(pi kT / 2m)) and the study. {where}.",
                parameters,
            ),
        )
    )
    return captions, table


def dissipation(out, sizes, xis=(1.0, 0.9, 0.8), **run):
    """Figure 5: energies against time per xi, and the temperature ratio."""
    seeds = list(range(sizes.dissipation_seeds))
    tasks = [dict(seed=seed, xi=xi, n=sizes.dissipation_n) for xi in xis for seed in seeds]
    results = run_all(runs.cooling_series, tasks, **run)
    p = results[0]["parameters"]
    where = (
        f"N = {p['n']} (half m0 = {p['mass']:g}, half {p['mass_ratio']:g} m0), r = {p['radius']}, "
        f"v0 = {p['v0']}, to {p['collisions_per_disc']:g} collisions per disc; mean ± std over seeds "
        f"{seeds[0]}-{seeds[-1]}"
    )
    parameters = {**{k: v for k, v in p.items() if k != "xi"}, "xis": list(xis), "seeds": seeds, "sizes": sizes.label}
    curves = {}
    for xi in xis:
        seeded = [r for r in results if r["xi"] == xi]
        # The seeds share the frame times but stop at their own; keep the frames on the common grid
        # (each run's last frame is its stop time, off the grid).
        frames = min(len(r["time"]) for r in seeded) - 1
        energy = np.array([r["energy"][:frames] for r in seeded])
        ratio = energy[:, :, 2] / energy[:, :, 1]
        curves[xi] = (seeded[0]["time"][:frames], energy, ratio)

    fig, axes = plt.subplots(1, len(xis), figsize=(4 * len(xis), 3.6), sharey=True, constrained_layout=True)
    for ax, xi in zip(np.atleast_1d(axes), xis):
        t, energy, _ = curves[xi]
        for column, (name, colour) in enumerate((("all", "k"), ("m0", "C0"), (f"{p['mass_ratio']:g} m0", "C1"))):
            mean, std, _ = spread(energy[:, :, column])
            ax.plot(t, mean, color=colour, label=name)
            ax.fill_between(t, mean - std, mean + std, color=colour, alpha=0.25, lw=0)
        ax.set_title(f"ξ = {xi:g}")
        ax.set_xlabel("simulated time")
    np.atleast_1d(axes)[0].set_ylabel("mean kinetic energy per disc (energy)")
    np.atleast_1d(axes)[0].legend(fontsize=8)
    captions = [
        (
            "dissipation.png",
            save_figure(
                fig,
                out / "dissipation",
                f"Mean kinetic energy of all discs, of the m0 and of the {p['mass_ratio']:g} m0 discs "
                f"against time. {where}.",
                parameters,
            ),
        )
    ]

    fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
    final = {}
    for xi in xis:
        t, _, ratio = curves[xi]
        mean, std, _ = spread(ratio)
        ax.plot(t, mean, label=f"ξ = {xi:g}")
        ax.fill_between(t, mean - std, mean + std, alpha=0.25, lw=0)
        final[xi] = (float(mean[-1]), float(std[-1]))
    ax.axhline(1.0, color="k", lw=0.8)
    ax.set_xlabel("simulated time")
    ax.set_ylabel("T(heavy) / T(light)")
    ax.legend(fontsize=8)
    captions.append(
        (
            "temperature-ratio.png",
            save_figure(
                fig,
                out / "temperature-ratio",
                f"Temperature of the heavy discs over the light ones' (mean kinetic energies per "
                f"disc) against time. {where}.",
                parameters,
            ),
        )
    )
    rows = []
    for xi in xis:
        t, energy, _ = curves[xi]
        left = energy[:, -1, 0] / energy[:, 0, 0]
        mean, std, _ = spread(left)
        rows.append([xi, float(t[-1]), *final[xi], float(mean), float(std)])
    captions.append(
        (
            "dissipation-numbers.md",
            write_table(
                out / "dissipation-numbers",
                [
                    "xi",
                    "time (last frame all seeds reach)",
                    "T(heavy)/T(light)",
                    "T ratio std",
                    "energy / initial",
                    "energy std",
                ],
                rows,
                "The dissipation at its last common frame, per xi: the temperature ratio and the energy left, mean "
                f"and standard deviation over the seeds. {where}.",
                parameters,
            ),
        )
    )
    return captions, final


def crater(out, sizes, **run):
    """Figure 6: snapshots of one impact, and the crater against the projectile's mass."""
    times = (0.0, 0.08)  # at rest; the projectile (released at t = 0) half way in
    r = run_all(runs.crater, [dict(seed=0, n=sizes.crater_n, snapshot_times=times)], **run)[0]
    p = r["parameters"]
    radii = r["radii"]
    fig, axes = plt.subplots(1, 3, figsize=(12, 2.9), constrained_layout=True)
    scale = p["bed_radius"]
    for ax, snap, title in zip(axes, r["snapshots"], ("before", "during", "after")):
        moved = np.r_[snap["displacement"] / scale, 0.0]
        discs = EllipseCollection(
            2 * radii,
            2 * radii,
            0.0,
            units="xy",
            offsets=snap["positions"],
            offset_transform=ax.transData,
            array=moved,
            cmap="viridis",
            norm=Normalize(0, 10),
        )
        ax.add_collection(discs)
        x, y = snap["positions"][-1]
        ax.add_patch(plt.Circle((x, y), radii[-1], fc="C3", ec="k"))
        ax.set_xlim(0, 1)
        ax.set_ylim(0, 0.8)
        ax.set_aspect("equal")
        ax.set_title(f"{title}: t = {snap['time']:.3f}", fontsize=9)
        ax.set_xticks([])
        ax.set_yticks([])
    fig.colorbar(discs, ax=axes, label="displacement / bed radius", shrink=0.9)
    captions = [
        (
            "crater-snapshots.png",
            save_figure(
                fig,
                out / "crater-snapshots",
                f"A projectile ({p['mass_ratio']:g} x the mass, {p['radius_ratio']:g} x the radius of a bed disc, "
                f"speed {p['speed']:g}, red) hits a bed of {p['n']} discs at packing {p['packing']:g}; "
                f"ξ = {p['xi']:g}, t_c = {p['tc']:g}, seed 0. Discs coloured by displacement from the start "
                f"(saturating at 10 radii). Final crater: {r['size']} discs displaced by more than "
                f"{p['threshold']:g} radius, depth {r['depth']:.3g}, excavated area {r['area']:.3g}.",
                {**p, "snapshot_times": [*times, "end"]},
                dpi=80,
            ),
        )
    ]  # thousands of discs: keep the PNG small
    rows, fixed = scan_crater("mass-ratio", sizes.crater_masses, sizes.crater_seeds, **sizes.crater_bed, **run)
    result = write_scan(rows, fixed, out, "mass-ratio")
    captions.append(("crater-mass-ratio.png", result["caption"]))
    return captions, {
        "snapshot_crater": {m: r[m] for m in ("size", "depth", "area")},
        "fits": result["fits"],
        "statistics": result["statistics"],
    }


def cooling(out, sizes, **run):
    """Beyond the study: the homogeneous cooling state against kinetic theory (one table)."""
    caption, rows = cooling_table(out, seeds=sizes.cooling_seeds, **run)
    return [("cooling-theory.md", caption)], rows


def make_figures(out, quick=False, scheduler=None, workers=None, progress=None):
    """Every figure and table into `out`; returns the headline numbers. `progress(done, total)`
    is called for every finished run of each ensemble."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    sizes = QUICK if quick else FULL
    run = {"scheduler": scheduler, "workers": workers, "progress": progress}
    index, numbers = [], {"sizes": asdict(sizes)}
    for name, make in (
        ("equilibrium", equilibrium),
        ("mixture", mixture),
        ("dissipation", dissipation),
        ("crater", crater),
        ("cooling", cooling),
    ):
        captions, numbers[name] = make(out, sizes, **run)
        index += captions
    (out / "numbers.json").write_text(json.dumps(numbers, indent=2, default=str))
    lines = [f"# gasviz figures ({sizes.label} sizes)", ""]
    lines += [f"- `{name}`: {caption}" for name, caption in index]
    (out / "README.md").write_text("\n".join(lines) + "\n")
    return numbers
