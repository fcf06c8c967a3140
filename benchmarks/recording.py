"""What a recording costs each scene at its defaults: the figures the README
quotes. For each scene, the real command (`gasviz <scene>`) runs alternately
with its recording and with `--no-save`, `--rounds` times each, and the
script prints:
- the recorder's share as the run's report prints it (the time the run
  waited for the recorder, over the run's own time: the engine's loading and
  the scene's set-up apart);
- the wall time the recording adds, from the medians of the two kinds of run
  (the summaries' wall time: from building the scene to closing the
  recording; the recorder works on a thread of its own, so this counts what
  it takes from the engine too);
- the recording's size and frames.

    python benchmarks/recording.py                    # every scene (about a minute)
    python benchmarks/recording.py --scene crater --rounds 5 -- --color species
"""

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

SCENES = ("equilibrium", "mixture", "dissipation", "crater")


def run(scene, directory, save, extra):
    summary = Path(directory) / "s.json"
    output = ["--save", str(Path(directory) / "r.rrd")] if save else ["--no-save"]
    subprocess.run([sys.executable, "-m", "gasviz", scene, *output, "--summary", str(summary), *extra],
                   check=True, capture_output=True)
    return json.loads(summary.read_text())


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scene", choices=SCENES, action="append", help="only this scene (repeatable)")
    parser.add_argument("--rounds", type=int, default=3, help="runs of each kind per scene (default 3)")
    parser.add_argument("extra", nargs="*", help="options passed to every run (after --)")
    args = parser.parse_args()
    print("| scene | frames | MB | share in the report | wall time added | wall, recorded | wall, not |")
    print("|---|---|---|---|---|---|---|")
    for scene in args.scene or SCENES:
        with tempfile.TemporaryDirectory() as directory:
            recorded, bare = [], []
            for _ in range(args.rounds):
                recorded.append(run(scene, directory, True, args.extra))
                bare.append(run(scene, directory, False, args.extra))
            wall = statistics.median(r["wall_time"] for r in recorded)
            plain = statistics.median(r["wall_time"] for r in bare)
            shares = [r["recording"]["share_of_run_time"] for r in recorded]
            last = recorded[-1]["recording"]
            print(f"| {scene} | {last['frames']} | {last['bytes'] / 1e6:.1f} | {min(shares):.0%}-{max(shares):.0%} "
                  f"| {(wall - plain) / wall:.0%} | {wall:.2f} s | {plain:.2f} s |", flush=True)


if __name__ == "__main__":
    main()
