"""What a recording costs each scene, at its defaults and at the draft preset:
the figures the docs quote. For each scene and quality, the real command
(`gasviz <scene>`) runs alternately with its recording and with `--no-save`,
`--rounds` times each, and the script prints the medians of:
- the whole command's wall time, with and without the recording, and the
  median of their ratios pair by pair (each recorded run over the bare run
  beside it: these machines drift by tens of per cent from minute to minute,
  and a ratio of medians taken minutes apart measures the drift): what the
  user waits for, as `time gasviz <scene>` and `time gasviz <scene> --no-save`
  would show it;
- the run's wall time (the summaries': from building the scene to closing
  the recording), with and without, and the median ratio of pairs;
- the fixed cost of a recording: loading rerun, opening the stream and
  closing the file at the end (the summary's loading, opening and closing times);
- what the run's report says the recording added (added_time), beside what
  it did add (the runs' difference), so the report's estimate is measured too;
- the recording's size and frames.

    python benchmarks/recording.py                          # every scene, both qualities (about 2 minutes)
    python benchmarks/recording.py --scene crater --rounds 5 -- --color species
"""

import argparse
import statistics
import tempfile
from pathlib import Path

from commands import timed

from gasviz.scenes import SCENES

QUALITIES = ("standard", "draft")


def run(scene, quality, directory, save, extra):
    output = ["--save", str(Path(directory) / "r.rrd")] if save else ["--no-save"]
    seconds, summary, _ = timed([scene, "--quality", quality, *output, *extra], directory)
    return seconds, summary


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scene", choices=list(SCENES), action="append", help="only this scene (repeatable)")
    parser.add_argument("--quality", choices=QUALITIES, action="append", help="only this quality (repeatable)")
    parser.add_argument("--rounds", type=int, default=3, help="runs of each kind per point (default 3)")
    parser.add_argument("extra", nargs="*", help="options passed to every run (after --)")
    args = parser.parse_args()
    print(
        "| scene | quality | frames | MB | command: recorded, not (ratio) | run: recorded, not (ratio) "
        "| loading, opening, closing | added: reported, measured |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for scene in args.scene or SCENES:
        for quality in args.quality or QUALITIES:
            with tempfile.TemporaryDirectory() as directory:
                recorded, bare = [], []
                for _ in range(args.rounds):
                    recorded.append(run(scene, quality, directory, True, args.extra))
                    bare.append(run(scene, quality, directory, False, args.extra))
            command = statistics.median(c for c, _ in recorded)
            command_bare = statistics.median(c for c, _ in bare)
            command_ratio = statistics.median(a / b for (a, _), (b, _) in zip(recorded, bare))
            wall = statistics.median(s["wall_time"] for _, s in recorded)
            wall_bare = statistics.median(s["wall_time"] for _, s in bare)
            wall_ratio = statistics.median(a["wall_time"] / b["wall_time"] for (_, a), (_, b) in zip(recorded, bare))
            r = [s["recording"] for _, s in recorded]
            fixed = statistics.median(x["loading_time"] + x["opening_time"] + x["closing_time"] for x in r)
            reported = statistics.median(x["added_time"] for x in r)
            last = r[-1]
            print(
                f"| {scene} | {quality} | {last['frames']} | {last['bytes'] / 1e6:.1f} | {command:.2f} s, "
                f"{command_bare:.2f} s ({command_ratio:.2f}) | {wall:.2f} s, {wall_bare:.2f} s "
                f"({wall_ratio:.2f}) | {fixed:.2f} s | {reported:.2f} s, "
                f"{wall - wall_bare - statistics.median(x['opening_time'] + x['closing_time'] for x in r):.2f} s |",
                flush=True,
            )


if __name__ == "__main__":
    main()
