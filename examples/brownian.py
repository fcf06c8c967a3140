"""The tracer of examples/brownian.toml: its mean squared displacement against time.

    python examples/brownian.py [--until T] [--out DIR]     (DIR: figures/ by default)

Runs the scene file (no recording), keeps the tracer's position at every
frame and plots its mean squared displacement (averaged over time origins)
beside the ballistic law 2 kT / M t^2 of a tracer at the gas's temperature
and a line of slope 4 D fitted to the long lags (diffusion). Writes brownian-msd.png
and brownian-msd.csv.
"""

import argparse
from pathlib import Path

import numpy as np

from gasviz.analysis import mean_squared_displacement
from gasviz.scenes import run_scene
from gasviz.scenes.from_file import scene_class
from gasviz.study.plots import plt, save_figure
from gasviz.study.tables import write_rows

SCENE = Path(__file__).with_name("brownian.toml")


def tracer_path(until=None):
    """(times, tracer positions, the tracer's mass, the gas's kT at the end)."""
    scene = scene_class(SCENE)(**({} if until is None else {"until_time": until}))
    tracer = scene.tracked["tracer"]
    times, positions = [], []

    def keep(frame, run, prefix):
        times.append(frame.time)
        positions.append(frame.positions[tracer])

    summary = run_scene(scene, observer=keep)
    return (
        np.array(times),
        np.array(positions),
        scene.description["groups"][0]["mass"],
        summary["runs"][0]["species"]["gas"]["end"]["temperature"],
    )


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--until", type=float, help="simulated time to run to (default: the file's)")
    parser.add_argument("--out", type=Path, default=Path("figures"), help="directory for the plot and the table")
    args = parser.parse_args()
    times, path, mass, kT = tracer_path(args.until)
    msd = mean_squared_displacement(path)
    lags = times[: len(msd)] - times[0]
    # D from the slope of the last half of the lags: by then the tracer has forgotten its velocity.
    half = slice(len(msd) // 2, len(msd))
    slope, offset = np.polyfit(lags[half], msd[half], 1)
    diffusion = slope / 4.0
    args.out.mkdir(parents=True, exist_ok=True)
    write_rows(args.out / "brownian-msd.csv", [{"lag": lag, "msd": m} for lag, m in zip(lags, msd)])
    fig, ax = plt.subplots(figsize=(5, 3.6))
    ax.loglog(lags[1:], msd[1:], "o", ms=3, label="tracer")
    ax.loglog(lags[1:], 2 * kT / mass * lags[1:] ** 2, "--", label=r"ballistic $2kT/M\,t^2$")
    ax.loglog(lags[half], slope * lags[half] + offset, ":", lw=2, label=f"diffusive: slope $4D$, D = {diffusion:.2g}")
    ax.set_xlabel("time lag")
    ax.set_ylabel("mean squared displacement")
    ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(
        fig,
        args.out / "brownian-msd",
        "Mean squared displacement of a heavy tracer in a hard-disc gas",
        {"scene": str(SCENE), "until": float(times[-1]), "tracer_mass": mass, "kT": kT, "D": diffusion},
    )
    print(f"D = {diffusion:.3g}; written: {args.out}/brownian-msd.png, .pdf, .csv")


if __name__ == "__main__":
    main()
