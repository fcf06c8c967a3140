"""What each `--quality` preset costs and how accurate it is: the figures quoted
in the presets' help text (each scene's MEASURED) and in docs/tradeoffs.md.

Each point runs the real command (`gasviz <scene> --quality Q --seed S`, with
its recording, Numba's kernel loading included) for several seeds, one at a
time, and prints the mean wall time, the recording's size and the error, as
its mean over the seeds and, after ±, its spread (the standard deviation over
them: what one run may show):
- equilibrium: the KS distance of the final speeds from Maxwell-Boltzmann;
- mixture: |T(heavy) / T(light) - 1| at the end (theory: 0);
- dissipation: the spread over seeds (std) of the final T(heavy)/T(light) at xi = 0.8 (one number);
- crater: the spread over seeds (std / mean) of the crater size (one number);
- cooling: Haff's rate / Enskog's - 1 (signed: below 0, the gas cools slower);
- atmosphere: the density profile's largest deviation from hydrostatic balance (Henderson);
- brazil-nut: the floor cycles the intruder took to reach the surface (among the seeds where it did).

    python benchmarks/presets.py                 # every scene (several minutes)
    python benchmarks/presets.py --scene crater --seeds 5
"""

import argparse
import tempfile
from pathlib import Path

import numpy as np
from commands import timed

from gasviz.scenes import SCENES
from gasviz.scenes.base import QUALITIES


def run(scene, quality, seed, directory):
    save = Path(directory) / "r.rrd"
    wall, summary, _ = timed([scene, "--quality", quality, "--seed", str(seed), "--save", str(save)], directory)
    return wall, save.stat().st_size, summary


def run_named(summary, name):
    return next(run for run in summary["runs"] if run["name"] == name)


def error(scene, summaries):
    """(what is measured, its values over the seeds), or (what, one number over them, None)."""
    first = [s["runs"][0] for s in summaries]
    if scene == "equilibrium":
        return "KS distance", [r["maxwell"]["discs"]["ks"] for r in first]
    if scene == "mixture":
        return "|T ratio - 1|", [abs(r["temperature_ratio"] - 1.0) for r in first]
    if scene == "dissipation":
        ratios = [run_named(s, "xi_0.8")["temperature_ratio"] for s in summaries]
        return "std of T ratio (xi 0.8)", float(np.std(ratios, ddof=1)), None
    if scene == "atmosphere":
        return "density's deviation from Henderson's hydrostatics", [
            r["atmosphere"]["density_deviation"]["henderson"] for r in first
        ]
    if scene == "cooling":
        return "Haff rate / Enskog's - 1", [r["cooling"]["cooling_rate_over_theory"] - 1.0 for r in first]
    if scene == "brazil-nut":
        return "floor cycles to the surface", [
            r["brazil_nut"]["rise_cycles"] for r in first if r["brazil_nut"]["risen"]
        ]
    sizes = np.array([r["crater"]["size"] for r in first], float)
    return "crater size std/mean", float(sizes.std(ddof=1) / sizes.mean()), None


def shown(measured):
    """An error as printed: its mean ± its spread over the seeds, or the one number."""
    if len(measured) == 3:
        return f"{measured[0]} {measured[1]:.3g}"
    name, values = measured
    if not values:
        return f"{name}: none"
    deviation = np.std(values, ddof=1) if len(values) > 1 else float("nan")
    return f"{name} {np.mean(values):.3g} ± {deviation:.2g} ({len(values)} seeds)"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scene", nargs="*", default=list(SCENES), choices=list(SCENES))
    parser.add_argument("--seeds", type=int, default=3, help="runs per point (the spreads need at least 2)")
    args = parser.parse_args()
    print(f"{'scene':12} {'quality':9} {'wall s':>7} {'MB':>7}  error")
    for scene in args.scene:
        for quality in QUALITIES:
            walls, sizes, summaries = [], [], []
            with tempfile.TemporaryDirectory() as directory:
                for seed in range(args.seeds):
                    wall, size, summary = run(scene, quality, seed, directory)
                    walls.append(wall)
                    sizes.append(size)
                    summaries.append(summary)
            measured = shown(error(scene, summaries))
            print(f"{scene:12} {quality:9} {np.mean(walls):7.2f} {np.mean(sizes) / 1e6:7.1f}  {measured}", flush=True)


if __name__ == "__main__":
    main()
