"""Engine throughput: pair collisions per second of wall time, compile excluded.

Discs of one size in the unit box with hard walls, Maxwell velocities (kT = 1,
m = 1), nothing recorded. Each point is placed (random for packing fraction
up to 0.5, triangular lattice above), run for `--warmup` collisions per disc
to lose the start, then timed over `--measure` collisions per disc.

    python benchmarks/engine.py                 # the full table (minutes)
    python benchmarks/engine.py --n 50000 --eta 0.3

Absolute rates on these machines change 2-4x from one day to the next: the
standing against other codes is measured side by side, in one run (docs/engine.md).
"""

import argparse
import time

import numpy as np

import sim
from gases import packed_gas

SIZES = (4096, 50_000, 262_144, 1_048_576, 4_194_304, 16_777_216)
# From this many discs on, one stretch of one collision per disc is timed (a
# stretch of 5 would take minutes at 16 M): the rate varies little there.
LARGE = 4_000_000
ETAS = (0.04, 0.1, 0.3, 0.5, 0.7)


def measure(n, eta, warmup=2.0, per_disc=5.0, seed=0, repeat=1, **engine):
    """Throughput over `per_disc` collisions per disc; the best of `repeat`
    consecutive stretches (this machine is shared: the best is the least disturbed)."""
    t = time.perf_counter()
    s = packed_gas(n, eta, seed, **engine)
    setup = time.perf_counter() - t
    if n >= LARGE:
        per_disc, repeat = min(per_disc, 1.0), 1
    s.run(collisions_per_disc=warmup)
    pairs0, events0, cross0, stale0 = s.pair_collisions, s.events, s.cell_crossings, s.stale_events
    wall = np.inf
    for k in range(repeat):
        t = time.perf_counter()
        s.run(collisions_per_disc=warmup + (k + 1) * per_disc)
        wall = min(wall, time.perf_counter() - t)
    pairs = s.pair_collisions - pairs0
    rate = round(per_disc * n / 2) / wall
    return {
        "n": n,
        "eta": eta,
        "rate": rate,
        "wall": wall,
        "setup": setup,
        "events_per_pair": (s.events - events0) / pairs,
        "crossings_per_pair": (s.cell_crossings - cross0) / pairs,
        "stale_per_pair": (s.stale_events - stale0) / pairs,
        "bytes_per_disc": s.memory_bytes / n,
    }


def problem_one():
    """The study's problem 1: N = 50 000, r = 0.0005, v0 = 1 in random
    directions, to 50 collisions per disc. Wall time from construction."""
    n, radius = 50_000, 0.0005
    t = time.perf_counter()
    pos = sim.random_positions(n, radius, seed=1)
    angle = np.random.default_rng(2).uniform(0, 2 * np.pi, n)
    s = sim.Simulation(pos, np.column_stack([np.cos(angle), np.sin(angle)]), radius, 10.0)
    setup = time.perf_counter() - t
    s.run(collisions_per_disc=50)
    return setup, time.perf_counter() - t, s.pair_collisions


def warm_compile():
    t = time.perf_counter()
    sim.load_kernels()
    return time.perf_counter() - t


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, nargs="*", default=list(SIZES), help="numbers of discs")
    ap.add_argument("--eta", type=float, nargs="*", default=list(ETAS), help="packing fractions")
    ap.add_argument("--warmup", type=float, default=2.0, help="collisions per disc before timing")
    ap.add_argument("--measure", type=float, default=5.0, help="collisions per disc timed")
    ap.add_argument("--repeat", type=int, default=3, help="timed stretches per point; the best is kept")
    ap.add_argument(
        "--cell-factor",
        type=float,
        default=None,
        help="cell size as a multiple of the disc diameter (default: the engine's)",
    )
    ap.add_argument("--no-problem-one", action="store_true", help="skip the study's problem 1")
    ap.add_argument(
        "--passes",
        type=int,
        default=1,
        help="times the whole table is measured (minutes apart); each point keeps its best",
    )
    args = ap.parse_args()

    print(f"compile (or load from cache) and first calls: {warm_compile():.2f} s")
    best = {}
    for k in range(args.passes):
        for n in args.n:
            for eta in args.eta:
                m = measure(n, eta, args.warmup, args.measure, repeat=args.repeat, cell_factor=args.cell_factor)
                if (n, eta) not in best or m["rate"] > best[n, eta]["rate"]:
                    best[n, eta] = m
                if args.passes > 1:
                    print(f"pass {k + 1}: N = {n}, packing {eta}: {m['rate'] / 1e6:.2f} M/s", flush=True)
        if not args.no_problem_one:
            setup, wall, pairs = problem_one()
            if k == 0 or wall < best["problem one"][1]:
                best["problem one"] = setup, wall, pairs
    print("| N | eta | M pair coll./s | events/pair | crossings/pair | stale/pair | bytes/disc | setup s |")
    print("|---|---|---|---|---|---|---|---|")
    for n in args.n:
        for eta in args.eta:
            m = best[n, eta]
            print(
                f"| {n} | {eta} | {m['rate'] / 1e6:.2f} | {m['events_per_pair']:.2f} | "
                f"{m['crossings_per_pair']:.2f} | {m['stale_per_pair']:.2f} | {m['bytes_per_disc']:.0f} | "
                f"{m['setup']:.1f} |",
                flush=True,
            )
    if not args.no_problem_one:
        setup, wall, pairs = best["problem one"]
        print(
            f"problem 1 (N = 50 000, r = 0.0005, to 50 collisions/disc): {wall:.2f} s wall "
            f"({setup:.2f} s placement and setup), {pairs} pair collisions"
        )


if __name__ == "__main__":
    main()
