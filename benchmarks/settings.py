"""Engine settings against each other, in one process, on a machine whose speed drifts.

Builds one gas per setting (the same seed), then runs short stretches of each
in turn, the order reversed every round, and prints each setting's median
rate and its median ratio to the first. For settings that need no change to
the code; two versions of the code: benchmarks/compare.py.

    python benchmarks/settings.py --n 50000 --eta 0.3 '{}' '{"sort_interval": 3200000}'
    python benchmarks/settings.py --n 50000 --eta 0.3 '{}' '{"cell_factor": 1.5}'

A setting is a JSON object of Simulation keywords; cell_factor gives the cell
size as a multiple of the disc diameter. Beside each rate: what a setting must
not change, the energy drift and the deepest overlap of the whole run.
"""

import argparse
import json
import statistics
import time

import numpy as np

import sim
from gases import packed_gas


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("settings", nargs="+", type=json.loads, help="JSON objects of engine keywords")
    parser.add_argument("--n", type=int, default=50_000)
    parser.add_argument("--eta", type=float, default=0.3)
    parser.add_argument("--per-disc", type=float, default=8.0, help="collisions per disc per stretch")
    parser.add_argument("--rounds", type=int, default=30)
    args = parser.parse_args()
    sim.load_kernels()
    gases = [packed_gas(args.n, args.eta, 0, **setting) for setting in args.settings]
    for gas in gases:
        gas.run(collisions_per_disc=2)
    rates = np.zeros((len(gases), args.rounds))
    for k in range(args.rounds):
        order = range(len(gases)) if k % 2 == 0 else reversed(range(len(gases)))
        for g in order:
            gas = gases[g]
            pairs, t = gas.pair_collisions, time.perf_counter()
            gas.run(collisions_per_disc=gas.collisions_per_disc + args.per_disc)
            rates[g, k] = (gas.pair_collisions - pairs) / (time.perf_counter() - t)
    print(
        f"N = {args.n}, packing {args.eta}, {args.rounds} stretches of {args.per_disc:g} collisions per disc, "
        f"nothing recorded"
    )
    for setting, rate, gas in zip(args.settings, rates, gases):
        drift = gas.kinetic_energy() / gas.initial_kinetic_energy - 1.0
        print(
            f"{json.dumps(setting):40s} {statistics.median(rate) / 1e6:.3f} M pair collisions/s, "
            f"median ratio to the first {statistics.median(rate / rates[0]):.3f}; energy drift {drift:+.1e}, "
            f"deepest overlap {gas.max_overlap:.1e}"
        )


if __name__ == "__main__":
    main()
