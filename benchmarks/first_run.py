"""What a new user waits for: each scene's first run on a fresh install, the
engine's kernels compiled for it, against the same command once they are cached.

Each scene runs as the user types it (`gasviz <scene>` at its defaults, its
recording saved), in a process of its own with an empty kernel cache
(NUMBA_CACHE_DIR, a new directory) and an empty bed cache (GASVIZ_CACHE), then
again on the cache the first run filled. A scene's kernels are compiled for
its kind of box and physics (walls, periodic sides, gravity, thermal walls, a
vibrating floor), so each scene is cold here even where another compiled the
same kind before it. Printed for each: the whole command's wall time cold and
warm, the seconds the run said it spent loading the engine (engine_load_time:
the compile, cold), the run's own wall time, and whether the compile was
announced.

    python benchmarks/first_run.py                      # every scene (about 2 minutes)
    python benchmarks/first_run.py --scene crater --rounds 3
    python benchmarks/first_run.py --scene crater -- --gravity 10
"""

import argparse
import statistics
import tempfile
from pathlib import Path

from commands import timed

from gasviz.scenes import SCENES

ANNOUNCED = "compiling the engine"


def command(scene, directory, cache, extra):
    """One whole `gasviz <scene>` on the kernel cache `cache`: (seconds, summary, announced)."""
    environment = {"NUMBA_CACHE_DIR": str(cache), "GASVIZ_CACHE": str(Path(cache) / "gasviz")}
    seconds, summary, printed = timed(
        [scene, "--save", str(Path(directory) / "run.rrd"), *extra], directory, environment
    )
    return seconds, summary, ANNOUNCED in printed


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scene", choices=list(SCENES), action="append", help="only this scene (repeatable)")
    parser.add_argument("--rounds", type=int, default=1, help="cold and warm runs of each scene (default 1)")
    parser.add_argument("extra", nargs="*", help="options passed to every run (after --)")
    args = parser.parse_args()
    print(
        "| scene | first run (cold) | compiling, as the run reports it | announced | next run (warm) | the run itself |"
    )
    print("|---|---|---|---|---|---|")
    for scene in args.scene or SCENES:
        cold, warm, loads, runs, told = [], [], [], [], []
        for _ in range(args.rounds):
            with tempfile.TemporaryDirectory() as directory:
                cache = Path(directory) / "cache"
                seconds, summary, announced = command(scene, directory, cache, args.extra)
                cold.append(seconds)
                loads.append(summary["engine_load_time"])
                told.append(announced)
                seconds, summary, _ = command(scene, directory, cache, args.extra)
                warm.append(seconds)
                runs.append(summary["wall_time"])
        name = " ".join([scene, *args.extra])
        print(
            f"| {name} | {statistics.median(cold):.1f} s | {statistics.median(loads):.1f} s | "
            f"{'yes' if all(told) else 'no'} | {statistics.median(warm):.1f} s | {statistics.median(runs):.2f} s |",
            flush=True,
        )


if __name__ == "__main__":
    main()
