"""What a run says about itself: its version, what it is doing while the
engine compiles, progress without a terminal, and a summary that stands on
its own."""

import datetime
import json
import subprocess
import sys

from typer.testing import CliRunner

import gasviz
import sim
from gasviz import cli
from gasviz.cli import app

runner = CliRunner()
SMALL_GAS = ["equilibrium", "--n", "300", "--radius", "0.01", "--collisions-per-disc", "3", "--no-save"]


def test_the_version_is_the_engines_and_the_distributions():
    result = runner.invoke(app, ["--version"])
    assert result.exit_code == 0 and result.output.strip() == f"gasviz {sim.__version__}"
    assert gasviz.__version__ == sim.__version__


def test_help_and_a_bad_option_answer_without_loading_the_engine_or_rerun():
    probe = ("import sys; from typer.testing import CliRunner; from gasviz.cli import app; "
             "r = CliRunner(); assert r.invoke(app, ['--help']).exit_code == 0; "
             "assert r.invoke(app, ['crater', '--help']).exit_code == 0; "
             "print(sorted(m for m in ('numba', 'numpy', 'rerun', 'scipy', 'sim') if m in sys.modules))")
    loaded = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True).stdout
    assert loaded.strip() == "['numpy']"  # numpy: the colour tables


def test_a_compiling_engine_is_announced_and_a_loaded_one_is_not(monkeypatch):
    sim.load_kernels()
    result = runner.invoke(app, SMALL_GAS)
    assert result.exit_code == 0 and "compiling the engine" not in result.output
    monkeypatch.setattr(cli, "COMPILING_AFTER", 0.0)  # every load counts as slow
    result = runner.invoke(app, SMALL_GAS)
    assert result.exit_code == 0 and "compiling the engine (first run only" in result.output


def test_without_a_terminal_progress_is_a_plain_line(monkeypatch):
    monkeypatch.setattr(cli, "PLAIN_PROGRESS_SECONDS", 0.0)
    result = runner.invoke(app, SMALL_GAS)
    lines = [line for line in result.output.splitlines() if line.startswith("equilibrium to 3 collisions per disc: ")]
    assert result.exit_code == 0 and len(lines) >= 2, result.output
    percents = [int(line.split(": ")[1].split("%")[0]) for line in lines]
    assert percents == sorted(percents) and 0 <= percents[0] and percents[-1] <= 100
    assert "\x1b[" not in result.output and "━" not in result.output  # no bar, no terminal codes


def test_the_summary_says_what_ran_where_and_in_which_units(tmp_path):
    summary = tmp_path / "s.json"
    before = datetime.datetime.now(datetime.timezone.utc).replace(microsecond=0)
    result = runner.invoke(app, ["crater", "--n", "300", "--no-save", "--summary", str(summary)])
    assert result.exit_code == 0, result.output
    s = json.loads(summary.read_text())
    assert s["gasviz"] == gasviz.__version__
    assert before <= datetime.datetime.fromisoformat(s["date"]) <= datetime.datetime.now(datetime.timezone.utc)
    assert s["command"].startswith("gasviz ")
    assert s["box"] == [1.0, 1.0] and set(s["units"]) == {"length", "mass", "time", "energy"}
    # n is the option (the bed); the discs simulated include the projectile.
    assert "n" not in s and s["parameters"]["n"] == 300 and s["discs"] == 301
    assert s["species"]["bed"]["discs"] == 300 and s["species"]["projectile"]["discs"] == 1
    assert s["engine_load_time"] >= 0 and s["pair_collisions_per_second"] > 0


def test_the_report_times_the_run_not_the_engines_loading(tmp_path):
    summary = tmp_path / "s.json"
    result = runner.invoke(app, [*SMALL_GAS[:-1], "--save", str(tmp_path / "r.rrd"), "--summary", str(summary)])
    assert result.exit_code == 0, result.output
    s = json.loads(summary.read_text())
    run = s["wall_time"] - s["setup_time"]
    assert abs(s["recording"]["share_of_run_time"] - s["recording_time"] / run) < 1e-9
    rate = s["pair_collisions"] / (run - s["recording_time"])
    assert abs(s["pair_collisions_per_second"] - rate) < 1e-6 * rate
    assert f"{rate / 1e6:.2f} M pair collisions/s" in result.output.replace("\n", " ")
