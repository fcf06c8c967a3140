"""What a run says about itself: its version, what it is doing while the
engine compiles, progress without a terminal, and a summary that stands on
its own."""

import datetime
import json
import shlex
import subprocess
import sys

import pytest
from typer.testing import CliRunner

import gasviz
import sim
from gasviz.cli import commands
from gasviz.scenes import running
from gasviz.cli.commands import app

from .helpers import run_of

runner = CliRunner()
SMALL_GAS = ["equilibrium", "--n", "300", "--radius", "0.01", "--collisions-per-disc", "3", "--no-save"]


def test_the_version_is_the_engines_and_the_distributions():
    result = runner.invoke(app, ["--version"])
    assert result.exit_code == 0 and result.output.strip() == f"gasviz {sim.__version__}"
    assert gasviz.__version__ == sim.__version__


def test_help_and_a_bad_option_answer_without_loading_the_engine_or_rerun():
    probe = (
        "import sys; from typer.testing import CliRunner; from gasviz.cli.commands import app; "
        "r = CliRunner(); assert r.invoke(app, ['--help']).exit_code == 0; "
        "assert r.invoke(app, ['crater', '--help']).exit_code == 0; "
        "print(sorted(m for m in ('numba', 'numpy', 'rerun', 'scipy', 'sim') if m in sys.modules))"
    )
    loaded = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True).stdout
    assert loaded.strip() == "['numpy']"  # numpy: the colour tables


def test_a_compiling_engine_is_announced_and_a_loaded_one_is_not(monkeypatch):
    sim.load_kernels()
    result = runner.invoke(app, SMALL_GAS)
    assert result.exit_code == 0 and "compiling the engine" not in result.output
    monkeypatch.setattr(running, "COMPILING_AFTER", 0.0)  # every load counts as slow
    result = runner.invoke(app, SMALL_GAS)
    assert result.exit_code == 0 and "compiling the engine for a walled box (once for each kind" in result.output
    result = runner.invoke(app, ["cooling", "--n", "200", "--collisions-per-disc", "2", "--no-save"])
    assert "compiling the engine for a periodic box (once" in result.output  # each kind, each time it compiles


def test_the_kinds_of_box_and_physics_are_named_as_a_reader_says_them():
    from gasviz.resources import kernels_in_words

    assert kernels_in_words({"periodic": (False, False)}) == "a walled box"
    assert kernels_in_words({"periodic": (True, False), "gravity": True}) == "a box periodic along x, with gravity"
    assert (
        kernels_in_words({"periodic": False, "gravity": True, "thermal": True, "vibrating": True})
        == "a walled box, with gravity, a thermal wall and a vibrating floor"
    )


def test_without_a_terminal_progress_is_a_plain_line(monkeypatch):
    monkeypatch.setattr(commands, "PLAIN_PROGRESS_SECONDS", 0.0)
    result = runner.invoke(app, SMALL_GAS)
    lines = [line for line in result.output.splitlines() if line.startswith("equilibrium to 3 collisions per disc: ")]
    assert result.exit_code == 0 and len(lines) >= 2, result.output
    percents = [int(line.split(": ")[1].split("%")[0]) for line in lines]
    assert percents == sorted(percents) and 0 <= percents[0] and percents[-1] <= 100
    assert "\x1b[" not in result.output and "━" not in result.output  # no bar, no terminal codes


def test_the_summary_says_what_ran_where_and_in_which_units(tmp_path, monkeypatch):
    summary = tmp_path / "s.json"
    before = datetime.datetime.now(datetime.timezone.utc).replace(microsecond=0)
    arguments = ["crater", "--n", "300", "--no-save", "--summary", str(summary)]
    # The command line as the shell hands it over (the runner passes the arguments directly).
    monkeypatch.setattr(sys, "argv", ["/usr/local/bin/gasviz", *arguments])
    result = runner.invoke(app, arguments)
    assert result.exit_code == 0, result.output
    s = json.loads(summary.read_text())
    assert s["gasviz"] == gasviz.__version__
    assert before <= datetime.datetime.fromisoformat(s["date"]) <= datetime.datetime.now(datetime.timezone.utc)
    assert s["command"] == shlex.join(["gasviz", *arguments])
    run = run_of(s)
    assert run["box"] == [1.0, 1.0] and set(s["units"]) == {"length", "mass", "time", "energy"}
    # n is the option (the bed); the discs simulated include the projectile.
    assert "n" not in s and s["parameters"]["n"] == 300 and run["discs"] == 301
    assert run["species"]["bed"]["discs"] == 300 and run["species"]["projectile"]["discs"] == 1
    assert s["engine_load_time"] >= 0 and run["pair_collisions_per_second"] > 0


def test_the_report_times_the_run_as_the_user_waits_for_it_recording_included(tmp_path):
    summary = tmp_path / "s.json"
    result = runner.invoke(app, [*SMALL_GAS[:-1], "--save", str(tmp_path / "r.rrd"), "--summary", str(summary)])
    assert result.exit_code == 0, result.output
    s = json.loads(summary.read_text())
    run = run_of(s)
    rate = run["pair_collisions"] / run["wall_time"]  # the engine's loading and the set-up apart, the recording in
    assert abs(run["pair_collisions_per_second"] - rate) < 1e-6 * rate
    assert run["wall_time"] < s["wall_time"] - s["setup_time"]
    text = " ".join(result.output.split())
    assert f"{rate / 1e6:.2f} M pair collisions/s with the recording" in text
    recording = s["recording"]
    assert 0 < run["engine_time"] < run["wall_time"] and recording["added_time"] == run["recording_time"]
    assert run["recording_time"] == pytest.approx(run["wall_time"] - run["engine_time"], abs=0.2 * run["wall_time"])
    assert 0 < recording["recorder_cpu_time"] < s["wall_time"]  # the recorder's thread's own work, measured
    assert (
        f"the recorder worked {recording['recorder_cpu_time']:.2g} s of CPU beside the engine's "
        f"{run['engine_time']:.2g} s, the run waited {recording['added_time']:.2g} s for it" in text
    )
    assert recording["opening_time"] > 0 and recording["closing_time"] > 0
