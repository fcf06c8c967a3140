"""What a bed at rest under gravity costs: events per unit of simulated time as a poured bed settles.

N discs dropped at random into the unit box with gravity (0, -1), restitution
--xi, the TC model at each --tc. A bed at rest would collapse without the TC
model (ever shorter bounces on the floor and on each other). With it the bed
settles and the run goes on, nearly every collision made elastic; but the bed
still cools, slowly, through its surface, and a packed bed of elastic discs
collides the faster the colder it is, so the rate keeps rising (measured: by
about one collision per disc per t_c at each doubling of the time). With
--floor-temperature the floor is a thermal wall at that kT: it gives the bed
what its surface loses, and the rate settles to a constant. Printed
per doubling of the time: events and pair collisions per unit of simulated
time (and per disc and t_c), the kinetic energy left, the share of collisions
the TC model made elastic, and pair collisions per second of wall time.

    python benchmarks/resting_bed.py                        # N = 400, t_c 3e-3, to t = 128 (2 minutes)
    python benchmarks/resting_bed.py --n 1000 --tc 1e-3 --until 8
    python benchmarks/resting_bed.py --floor-temperature 1e-4 --until 256   # flat from t = 8 on
"""

import argparse
import time

import numpy as np

import sim


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--n", type=int, default=400)
    parser.add_argument("--radius", type=float, default=0.01)
    parser.add_argument("--xi", type=float, default=0.8)
    parser.add_argument("--tc", type=float, nargs="+", default=[3e-3])
    parser.add_argument(
        "--floor-temperature",
        type=float,
        default=None,
        help="hold the floor at this temperature (a thermal wall) instead of a plain one",
    )
    parser.add_argument("--until", type=float, default=128.0, help="the last time; stretches double up to it")
    args = parser.parse_args()
    sim.load_kernels(gravity=True, thermal=args.floor_temperature is not None)
    positions = sim.random_positions(args.n, args.radius, seed=1)
    velocities = 0.1 * np.random.default_rng(1).normal(size=(args.n, 2))
    print(f"N = {args.n}, radius {args.radius:g}, xi = {args.xi:g}, gravity (0, -1); nothing recorded")
    floor = {} if args.floor_temperature is None else {"wall_temperature": {"bottom": args.floor_temperature}}
    for tc in args.tc:
        bed = sim.Simulation(
            positions, velocities, args.radius, 1.0, gravity=(0.0, -1.0), restitution=args.xi, tc=tc, **floor
        )
        print(f"\nt_c = {tc:g}")
        print(
            f"{'t from':>7} {'to':>6} {'events / time':>14} {'pairs / time':>13} {'pairs x t_c / disc':>18} "
            f"{'kinetic energy':>15} {'elastic share':>13} {'pairs / s':>10}"
        )
        start = 0.0
        end = 1.0
        while end <= args.until:
            events, pairs, collisions, elastic = (
                bed.events,
                bed.pair_collisions,
                bed.pair_collisions + bed.wall_collisions,
                bed.tc_elastic,
            )
            wall = time.perf_counter()
            bed.run(until_time=end)
            wall = time.perf_counter() - wall
            span = end - start
            made = bed.pair_collisions - pairs
            share = (bed.tc_elastic - elastic) / max(1, bed.pair_collisions + bed.wall_collisions - collisions)
            print(
                f"{start:7.3g} {end:6.3g} {(bed.events - events) / span:14.4g} {made / span:13.4g} "
                f"{made / span * tc / args.n:18.3g} {bed.kinetic_energy():15.4g} {share:13.3f} "
                f"{made / wall:10.3g}"
            )
            if bed.stop_reason != sim.StopReason.TIME:
                print(f"stopped: {bed.stop_reason.value}")
                break
            start, end = end, 2.0 * end


if __name__ == "__main__":
    main()
