"""Instructions and branches per pair collision, counted rather than timed.

Timing on this machine moves by +-20 % from minute to minute; an instruction
count does not. valgrind's callgrind counts what the engine's kernels execute
(collection switched on only inside Numba's dispatcher, so Python and the
setup stay out), in two runs of the same gas that differ only in their length:
their difference, per pair collision, is the event loop's cost. Its branch
counts come from callgrind's simple predictor model, not the real CPU's, and
fewer instructions need not mean less time (docs/engine.md): use it to see
what a change does to the loop, and benchmarks/compare.py to see what it is worth.

    python benchmarks/instructions.py --n 4096 --eta 0.7

The kernels are compiled for a fixed CPU model (Haswell, which valgrind can
run), in the checkout's own cache, apart from the ones a normal run uses.
"""

import argparse
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

RUN = """
import sys
sys.path[:0] = [sys.argv[1], sys.argv[1] + "/benchmarks"]
import sim
from gases import packed_gas
sim.load_kernels()
s = packed_gas(int(sys.argv[2]), float(sys.argv[3]), 0)
s.run(collisions_per_disc=2)
s.run(collisions_per_disc=2 + float(sys.argv[4]))
print(s.pair_collisions, s.events)
"""


def counted(python, args, env, per):
    """(pairs, events, {event: count}) of one run under callgrind."""
    out = Path(env["TMP_OUT"])
    proc = subprocess.run(
        [
            "valgrind",
            "--tool=callgrind",
            "--collect-atstart=no",
            "--toggle-collect=*call_cfunc*",
            "--branch-sim=yes",
            f"--callgrind-out-file={out}",
            python,
            "-c",
            RUN,
            *args,
            str(per),
        ],
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    pairs, events = (int(x) for x in proc.stdout.split())
    text = out.read_text()
    names = re.search(r"^events: (.*)$", text, re.M).group(1).split()
    totals = re.findall(r"^(?:summary|totals): (.*)$", text, re.M)[-1].split()
    return pairs, events, dict(zip(names, (int(x) for x in totals)))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--n", type=int, default=4096, help="number of discs")
    parser.add_argument("--eta", type=float, default=0.7, help="packing fraction")
    parser.add_argument(
        "--per-disc", type=float, default=20, help="collisions per disc counted (the difference of two runs)"
    )
    parser.add_argument(
        "--source", type=Path, default=ROOT, help="the checkout whose sim/ is counted (default: this one)"
    )
    a = parser.parse_args()
    if shutil.which("valgrind") is None:
        sys.exit("valgrind is not installed (Debian: apt-get install valgrind)")
    env = dict(
        os.environ,
        PYTHONHASHSEED="0",
        NUMBA_CPU_NAME="haswell",
        NUMBA_CPU_FEATURES="",
        TMP_OUT=str(Path(os.environ.get("TMPDIR", "/tmp")) / f"callgrind.{os.getpid()}"),
    )
    args = [str(a.source.resolve()), str(a.n), str(a.eta)]
    # Compiled natively first: under valgrind, compilation would take minutes.
    subprocess.run([sys.executable, "-c", RUN, *args, "0"], env=env, check=True, capture_output=True)
    p0, e0, c0 = counted(sys.executable, args, env, 0)
    p1, e1, c1 = counted(sys.executable, args, env, a.per_disc)
    Path(env["TMP_OUT"]).unlink()
    pairs = p1 - p0
    per = {k: (c1[k] - c0[k]) / pairs for k in c1}
    print(
        f"N = {a.n}, packing {a.eta}, {pairs} pair collisions, {(e1 - e0) / pairs:.3f} events each; "
        f"per pair collision: {per['Ir']:.0f} instructions, {per['Bc']:.0f} conditional branches, "
        f"{per['Bcm']:.1f} of them mispredicted (callgrind's model)"
    )


if __name__ == "__main__":
    main()
