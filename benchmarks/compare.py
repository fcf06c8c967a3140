"""Which of two versions of the engine is faster, on a machine whose speed drifts.

On this shared machine one benchmark point moves by +-20 % from minute to
minute and by 20-45 % from hour to hour, more than most changes to the engine.
So compare two git revisions (or a revision and the working tree) the way that
cancels drift: each in its own checkout and its own process, which builds the
gas once; then short stretches of the same run, alternately, each order as
often as the other. Reported: the median ratio of adjacent stretches and its
quartiles (20-40 pairs resolve about 3 %).

    python benchmarks/compare.py HEAD~1 WORKTREE --n 50000 --eta 0.3 --per-disc 8 --rounds 40

--physics gives the gas more of Simulation's arguments, as JSON, to time a
change on the runs that use a physics (both revisions must know it):

    python benchmarks/compare.py HEAD~1 HEAD --n 4096 --eta 0.3 --per-disc 20 --rounds 40 \
        --physics '{"gravity": [0, -1], "wall_temperature": {"bottom": 1.0}}'
"""

import argparse
import json
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# A worker, run inside a checkout (its `sim` comes first on the path, and
# benchmarks/gases.py builds the same gas on it as benchmarks/engine.py does):
# it builds and warms up the gas once, then for every line read from stdin
# runs one more stretch and prints its pair collisions per second of wall time.
WORKER = """
import json, sys, time
sys.path[:0] = [".", sys.argv[5]]
import sim
from gases import packed_gas
assert sim.__file__.startswith(sys.argv[1]), sim.__file__
n, eta, per = int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
if hasattr(sim, "load_kernels"):  # compiled in the fresh checkout, untimed (older revisions: in the warm-up)
    sim.load_kernels()
s = packed_gas(n, eta, 0, **json.loads(sys.argv[6]))
s.run(collisions_per_disc=2)
# Past a re-basing: with a physics, its kernel (not loaded above) compiles at the first one.
while s.sorts == 0 and s.collisions_per_disc < 100:
    s.run(collisions_per_disc=s.collisions_per_disc + 2)
print("ready", flush=True)
for line in sys.stdin:
    p0, t = s.pair_collisions, time.perf_counter()
    s.run(collisions_per_disc=s.collisions_per_disc + per)
    print((s.pair_collisions - p0) / (time.perf_counter() - t), flush=True)
"""


def checkout(revision, into):
    """The engine of `revision` (WORKTREE: the files as they are now) in its own directory."""
    target = Path(into) / revision.replace("/", "_")
    target.mkdir()
    if revision == "WORKTREE":
        shutil.copytree(ROOT / "sim", target / "sim", ignore=shutil.ignore_patterns("__pycache__"))
    else:
        archive = subprocess.run(
            ["git", "-C", str(ROOT), "archive", revision, "sim"], check=True, capture_output=True
        ).stdout
        subprocess.run(["tar", "-x", "-C", str(target)], input=archive, check=True)
    return target


class Worker:
    """One revision's gas, built once, timed one stretch at a time on request."""

    def __init__(self, directory, n, eta, per, physics):
        self.process = subprocess.Popen(
            [
                sys.executable,
                "-c",
                WORKER,
                str(directory),
                str(n),
                str(eta),
                str(per),
                str(ROOT / "benchmarks"),
                physics,
            ],
            cwd=directory,
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
        )
        assert self.process.stdout.readline().strip() == "ready"

    def stretch(self):
        self.process.stdin.write("\n")
        self.process.stdin.flush()
        return float(self.process.stdout.readline())

    def close(self):
        self.process.stdin.close()
        self.process.wait()


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("a", help="git revision, or WORKTREE for the files as they are")
    parser.add_argument("b", help="git revision, or WORKTREE")
    parser.add_argument("--n", type=int, default=50_000)
    parser.add_argument("--eta", type=float, default=0.3)
    parser.add_argument("--per-disc", type=float, default=1.0, help="collisions per disc per timed stretch")
    parser.add_argument("--rounds", type=int, default=20, help="pairs of stretches (half in each order)")
    parser.add_argument("--verbose", action="store_true", help="print every pair")
    parser.add_argument("--physics", default="{}", help="more of Simulation's arguments, as a JSON object")
    args = parser.parse_args()
    try:
        if not isinstance(json.loads(args.physics), dict):
            raise ValueError("not an object")
    except ValueError as error:
        parser.error(f"--physics must be a JSON object of Simulation's arguments, got {args.physics!r}: {error}")
    if args.rounds < 2 or args.rounds % 2:
        parser.error(f"--rounds must be even and at least 2 (each order as often), got {args.rounds}")
    with tempfile.TemporaryDirectory() as scratch:
        workers = {}
        try:
            for revision in (args.a, args.b):
                workers[revision] = Worker(checkout(revision, scratch), args.n, args.eta, args.per_disc, args.physics)
            ratios = compare(workers, args)
        finally:
            for worker in workers.values():
                worker.close()
    quartiles = statistics.quantiles(ratios, n=4)
    print(
        f"N = {args.n}, packing {args.eta}{'' if args.physics == '{}' else ', ' + args.physics}: "
        f"{args.b} / {args.a} median {statistics.median(ratios):.3f} "
        f"(quartiles {quartiles[0]:.3f} to {quartiles[2]:.3f} over {len(ratios)} pairs)"
    )


def compare(workers, args):
    """Alternate the two workers' stretches, each order as often: the ratio b / a of every pair."""
    ratios = []
    for k in range(args.rounds):
        order = (args.a, args.b) if k % 2 == 0 else (args.b, args.a)
        got = {revision: workers[revision].stretch() for revision in order}
        ratios.append(got[args.b] / got[args.a])
        if args.verbose:
            print(
                f"round {k + 1}: {args.a} {got[args.a] / 1e6:.3f}  {args.b} {got[args.b] / 1e6:.3f} M pair "
                f"collisions/s  ratio {ratios[-1]:.3f}",
                flush=True,
            )
    return ratios


if __name__ == "__main__":
    main()
