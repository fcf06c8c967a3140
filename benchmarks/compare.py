"""Which of two versions of the engine is faster, on a machine whose speed drifts.

On this shared machine one benchmark point moves by +-20 % from minute to
minute and by 20-45 % from hour to hour, more than most changes to the engine.
So compare two git revisions (or a revision and the working tree) the way that
cancels drift: each in its own checkout, the same point run alternately, each
order as often as the other, and report the ratio of every adjacent pair and
their median.

    python benchmarks/compare.py HEAD~1 WORKTREE --n 50000 --eta 0.3 --rounds 6
"""

import argparse
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# One timed point, run inside a checkout (its `sim` comes first on the path, and
# gasviz.experiments builds the same gas on it as benchmarks/engine.py does):
# warmed up, then the best of 3 stretches, printed as pair collisions per second.
POINT = """
import sys, time
sys.path.insert(0, ".")
import sim
from gasviz.experiments import packed_gas
assert sim.__file__.startswith(sys.argv[1]), sim.__file__
n, eta, per = int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
s = packed_gas(n, eta, 0)
s.run(collisions_per_disc=2)
best = 0.0
for k in range(3):
    p0, t = s.pair_collisions, time.perf_counter()
    s.run(collisions_per_disc=2 + per * (k + 1))
    best = max(best, (s.pair_collisions - p0) / (time.perf_counter() - t))
print(best)
"""


def checkout(revision, into):
    """The engine of `revision` (WORKTREE: the files as they are now) in its own directory."""
    target = Path(into) / revision.replace("/", "_")
    target.mkdir()
    if revision == "WORKTREE":
        shutil.copytree(ROOT / "sim", target / "sim", ignore=shutil.ignore_patterns("__pycache__"))
    else:
        archive = subprocess.run(["git", "-C", str(ROOT), "archive", revision, "sim"], check=True,
                                 capture_output=True).stdout
        subprocess.run(["tar", "-x", "-C", str(target)], input=archive, check=True)
    return target


def rate(directory, n, eta, per):
    done = subprocess.run([sys.executable, "-c", POINT, str(directory), str(n), str(eta), str(per)], cwd=directory,
                          check=True, capture_output=True, text=True)
    return float(done.stdout.split()[-1])


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("a", help="git revision, or WORKTREE for the files as they are")
    parser.add_argument("b", help="git revision, or WORKTREE")
    parser.add_argument("--n", type=int, default=50_000)
    parser.add_argument("--eta", type=float, default=0.3)
    parser.add_argument("--per-disc", type=float, default=3.0, help="collisions per disc per timed stretch")
    parser.add_argument("--rounds", type=int, default=6, help="pairs of runs (half in each order)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as scratch:
        dirs = {args.a: checkout(args.a, scratch), args.b: checkout(args.b, scratch)}
        for revision, directory in dirs.items():  # compile each once, untimed
            rate(directory, 256, 0.3, 0.5)
        ratios = []
        for k in range(args.rounds):
            order = (args.a, args.b) if k % 2 == 0 else (args.b, args.a)
            got = {revision: rate(dirs[revision], args.n, args.eta, args.per_disc) for revision in order}
            ratios.append(got[args.b] / got[args.a])
            print(f"round {k + 1}: {args.a} {got[args.a] / 1e6:.3f}  {args.b} {got[args.b] / 1e6:.3f} M pair "
                  f"collisions/s  ratio {ratios[-1]:.3f}", flush=True)
    print(f"N = {args.n}, packing {args.eta}: {args.b} / {args.a} median {statistics.median(ratios):.3f} "
          f"(from {min(ratios):.3f} to {max(ratios):.3f} over {len(ratios)} pairs)")


if __name__ == "__main__":
    main()
