import numpy as np
from typer.testing import CliRunner

import sim
from gasviz.cli.commands import app


def gas(n, radius, seed=0, masses=1.0, speed=None, region=(0.0, 0.0, 1.0, 1.0), **kwargs):
    """n discs placed at random; Gaussian velocities, or fixed `speed` in random directions."""
    rng = np.random.default_rng(seed + 1000)
    pos = sim.random_positions(n, radius, region=region, seed=seed)
    if speed is None:
        vel = rng.normal(size=(n, 2))
    else:
        angle = rng.uniform(0, 2 * np.pi, n)
        vel = speed * np.column_stack([np.cos(angle), np.sin(angle)])
    return sim.Simulation(pos, vel, radius, masses, **kwargs)


def command_output(tmp_path_factory, *args):
    """Run `gasviz *args --out DIR` into a fresh temporary directory, check it
    succeeded, and return the directory."""
    out = tmp_path_factory.mktemp(args[0])
    result = CliRunner().invoke(app, [*args, "--out", str(out)])
    assert result.exit_code == 0, result.output
    return out


def run_of(summary, name=None):
    """The run called `name` in a summary (docs/summary.md), or its only run."""
    runs = summary["runs"]
    if name is None:
        assert len(runs) == 1, [r["name"] for r in runs]
        return runs[0]
    return next(r for r in runs if r["name"] == name)
