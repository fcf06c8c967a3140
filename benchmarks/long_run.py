"""A long elastic run: energy drift, overlaps and clock re-basing over many pair collisions.

Equal discs in the unit box with hard walls, Gaussian velocities, xi = 1, run
in chunks to `--collisions` pair collisions. At each chunk it prints the
relative energy error, the deepest overlap seen at any collision and the number
of re-basings; at the end the same with the wall time and pair collisions per second.

    python benchmarks/long_run.py                           # 10^8 collisions, N = 2000 (minutes)
    python benchmarks/long_run.py --collisions 1e7 --n 50000 --eta 0.3
"""

import argparse
import time

import numpy as np

import sim
from gases import packed_gas


def outside_box(s):
    """How far the worst disc reaches past a wall, relative to the box (0 if none does)."""
    pos, radii = s.positions, s.radii
    past = max(float(np.max(radii - pos[:, axis])) for axis in range(2))
    past = max(past, *(float(np.max(pos[:, axis] + radii - side)) for axis, side in enumerate(s.box)))
    return max(past, 0.0) / max(s.box)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--collisions", type=float, default=1e8, help="pair collisions in all (default 1e8)")
    parser.add_argument("--n", type=int, default=2000, help="number of discs (default 2000)")
    parser.add_argument("--eta", type=float, default=0.16, help="packing fraction (default 0.16)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--chunks", type=int, default=20, help="progress reports (default 20)")
    args = parser.parse_args()

    sim.load_kernels()  # before the clock starts
    s = packed_gas(args.n, args.eta, args.seed)
    e0 = s.kinetic_energy()
    total = int(args.collisions)
    print(
        f"N = {args.n}, packing {args.eta}, radius {s.radii[0]:.4g}, {total:.3g} pair collisions "
        f"in {args.chunks} chunks; re-basing every {16 * max(args.n, 1024)} events"
    )
    worst_energy = 0.0
    start = time.perf_counter()
    for k in range(1, args.chunks + 1):
        pairs = round(total * k / args.chunks)
        # ceil((2 pairs - 0.5) / 2) = pairs: the target is met exactly, whatever the rounding.
        s.run(collisions_per_disc=(2 * pairs - 0.5) / args.n)
        error = s.kinetic_energy() / e0 - 1
        worst_energy = max(worst_energy, abs(error))
        elapsed = time.perf_counter() - start
        print(
            f"{s.pair_collisions:>12,d} pairs  t = {s.time:10.4f}  energy error {error:+.2e}  "
            f"max overlap {s.max_overlap:.2e}  sorts {s.sorts:6d}  {elapsed:7.1f} s  "
            f"{s.pair_collisions / elapsed / 1e6:.2f} M pairs/s",
            flush=True,
        )
    wall = time.perf_counter() - start

    overlapping = sim.overlapping_pairs(s.positions, s.radii, s.box, tolerance=1e-12)[1]
    print()
    print(f"pair collisions      {s.pair_collisions:,d} (wall {s.wall_collisions:,d}, events {s.events:,d})")
    print(f"simulated time       {s.time:.6g}")
    print(f"energy error         {s.kinetic_energy() / e0 - 1:+.3e} at the end, {worst_energy:.3e} at worst")
    print(f"max overlap          {s.max_overlap:.3e} of the contact distance, at any collision")
    print(
        f"overlapping at end   {overlapping} pairs closer than (1 - 1e-12) of contact; "
        f"worst reach past a wall {outside_box(s):.1e} of the box"
    )
    print(f"re-basings (sorts)   {s.sorts:,d}")
    print(f"wall time            {wall:.1f} s")
    print(f"pair collisions/s    {s.pair_collisions / wall / 1e6:.3f} M")


if __name__ == "__main__":
    main()
