"""A whole `gasviz` command, as the benchmarks time it: in a process of its own, its summary read back."""

import json
import os
import subprocess
import sys
import time
from pathlib import Path


def timed(arguments, directory, environment=None):
    """Run `gasviz *arguments --summary <directory>/summary.json`: (its wall seconds, its summary, what it
    printed on stderr), or exit saying how it failed."""
    summary = Path(directory) / "summary.json"
    start = time.perf_counter()
    done = subprocess.run(
        [sys.executable, "-m", "gasviz", *arguments, "--summary", str(summary)],
        capture_output=True,
        text=True,
        env={**os.environ, **(environment or {})},
    )
    seconds = time.perf_counter() - start
    if done.returncode != 0:
        raise SystemExit(f"gasviz {' '.join(arguments)} failed:\n{done.stderr}")
    return seconds, json.loads(summary.read_text()), done.stderr
