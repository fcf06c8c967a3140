"""Safe by default: nothing lost when a run fails or is stopped, every bad input
a one-line error before anything is written, a collapse said out loud."""

import json
import math
import os
import signal
import subprocess
import sys
import time
import warnings

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from rerun.chunk import RrdReader
from typer.testing import CliRunner

import sim

from gasviz.cli.commands import app

from .helpers import run_of

runner = CliRunner()
SMALL_GAS = ["--n", "300", "--radius", "0.01", "--collisions-per-disc", "3"]
EARLIER = b"an earlier recording"


def files(folder):
    return sorted(p.name for p in folder.iterdir())


def one_line_error(result, option):
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output and option in result.output, result.output


@pytest.mark.parametrize(
    "args, option, echo",
    [
        (["equilibrium", "--v0", "inf"], "--v0", "got inf"),
        (["equilibrium", "--radius", "inf"], "--radius", "got inf"),
        (["equilibrium", "--v0", "1e300"], "--v0", "got 1e+300"),
        (["equilibrium", "--v0", "1e99", "--mass", "1e99"], "--mass", "kinetic energy of 2.5e+301"),
        (["equilibrium", "--fps", "inf"], "--fps", "got inf"),
        (["equilibrium", "--fps", "1e12"], "--fps", "about 3.99e+11 frames"),
        (["equilibrium", "--radius", "0.1"], "--radius", "radius 0.1"),
        (["mixture", "--mass-ratio", "nan"], "--mass-ratio", "got nan"),
        (["dissipation", "--xi", "1.5"], "--xi", "got 1.5"),
        (["dissipation", "--tc", "-1"], "--tc", "got -1"),
        (["crater", "--xi", "1"], "--until-time", "--xi = 1"),
        (["crater", "--xi", "1.5"], "--xi", "got 1.5"),
        (["crater", "--radius-ratio", "40"], "--radius-ratio", "40 bed radii"),
        (["crater", "--energy-fraction", "1"], "--energy-fraction", "got 1.0"),
        (["crater", "--packing", "0.7"], "--packing", "got 0.7"),
        (["equilibrium", "--n", "1000000000", "--radius", "1e-6"], "--n", "--n 1000000000"),
    ],
)
def test_bad_values_are_one_line_errors_that_name_the_option_and_the_value(tmp_path, args, option, echo):
    save = tmp_path / "r.rrd"
    save.write_bytes(EARLIER)
    result = runner.invoke(app, [*args, "--save", str(save)])
    one_line_error(result, option)
    assert echo in " ".join(result.output.split()), result.output
    assert save.read_bytes() == EARLIER and files(tmp_path) == ["r.rrd"]  # nothing written, nothing lost


@pytest.mark.parametrize(
    "where, option",
    [("directory", "--save"), ("/proc/x.rrd", "--save"), ("directory", "--summary"), ("/proc/x.json", "--summary")],
)
def test_paths_that_cannot_be_written_are_refused_before_the_run(tmp_path, where, option):
    target = str(tmp_path) if where == "directory" else where
    started = time.perf_counter()
    result = runner.invoke(
        app,
        ["crater", "--n", "200", option, target]
        + (["--save", str(tmp_path / "r.rrd")] if option == "--summary" else []),
    )
    one_line_error(result, option)
    assert files(tmp_path) == [] and time.perf_counter() - started < 5


def test_a_run_that_fails_leaves_the_earlier_recording_as_it_was(tmp_path):
    save = tmp_path / "r.rrd"
    save.write_bytes(EARLIER)
    result = runner.invoke(app, ["equilibrium", *SMALL_GAS, "--fps", "0", "--save", str(save)])
    one_line_error(result, "--fps")
    assert save.read_bytes() == EARLIER and files(tmp_path) == ["r.rrd"]


def test_a_run_that_succeeds_replaces_it_whole_with_the_usual_permissions(tmp_path):
    save = tmp_path / "r.rrd"
    save.write_bytes(EARLIER)
    result = runner.invoke(app, ["equilibrium", *SMALL_GAS, "--save", str(save)])
    assert result.exit_code == 0, result.output
    assert save.read_bytes()[:4] == b"RRF2" and files(tmp_path) == ["r.rrd"]
    mask = os.umask(0)
    os.umask(mask)
    assert oct(save.stat().st_mode & 0o777) == oct(0o666 & ~mask)


def stop_midway(tmp_path, signum, delay=1.0, *extra):
    """`gasviz equilibrium` (half a minute) stopped by `signum` `delay` seconds after its recording has
    frames in it (its first flushes: the run is going; on a loaded machine starting Python and loading
    the engine took over 3 s, and a signal before the run has no run to sum up)."""
    save, summary = tmp_path / "r.rrd", tmp_path / "s.json"
    save.write_bytes(EARLIER)
    run = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "gasviz",
            "equilibrium",
            "--n",
            "20000",
            "--radius",
            "0.001",
            "--collisions-per-disc",
            "500",
            "--save",
            str(save),
            "--summary",
            str(summary),
            *extra,
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    waited = time.perf_counter()
    while time.perf_counter() - waited < 30.0 and not any(
        p.stat().st_size > 1_000_000 for p in tmp_path.glob("r.partial-*")
    ):
        time.sleep(0.05)
    time.sleep(delay)
    run.send_signal(signum)
    output = run.communicate(timeout=60)[0]
    return run.returncode, output, save, summary


@pytest.mark.parametrize("signum, code", [(signal.SIGTERM, 143), (signal.SIGHUP, 129), (signal.SIGINT, 130)])
def test_a_signal_closes_the_recording_keeps_the_run_so_far_and_says_where(tmp_path, signum, code):
    returncode, output, save, summary = stop_midway(tmp_path, signum)
    assert returncode == code and "Traceback" not in output, output
    assert f"Interrupted ({signal.Signals(signum).name})" in output and str(save) in output
    s = json.loads(summary.read_text())
    run = run_of(s)
    assert run["stop_reason"] == "interrupted" and s["interrupted"]["signal"] == signal.Signals(signum).name
    assert 0 < s["interrupted"]["simulated_time"] < run["simulated_time"] + 1e-12
    assert s["interrupted"]["run"] == "equilibrium"
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a footer: the file is whole
        store = RrdReader(str(save)).store()
    frames = sum(
        c.to_record_batch().num_rows
        for c in store.stream().filter(content="/box/discs", components="Points2D:positions", is_static=False)
    )
    assert frames == s["frames"] == s["interrupted"]["frames"] > 0
    assert files(tmp_path) == ["r.rrd", "s.json"]


def test_an_interrupted_run_saves_its_state_to_go_on_from(tmp_path):
    state = tmp_path / "state.npz"
    returncode, output, save, summary = stop_midway(tmp_path, signal.SIGINT, 1.0, "--final-state", str(state))
    assert returncode == 130 and f"final state: {state}" in output, output
    run = run_of(json.loads(summary.read_text()))
    simulation = sim.Simulation.load(state)
    assert simulation.time == run["simulated_time"] > 0 and simulation.pair_collisions == run["pair_collisions"] > 0
    assert run["final_state"] == str(state)
    energy = simulation.kinetic_energy()
    simulation.run(max_events=20_000)
    assert simulation.kinetic_energy() == pytest.approx(energy, rel=1e-12) and simulation.max_overlap < 1e-9
    assert files(tmp_path) == ["r.rrd", "s.json", "state.npz"]


@pytest.mark.parametrize("delay", [0.15, 0.3, 0.5])
def test_an_interrupt_while_python_or_the_kernels_load_is_one_line(tmp_path, delay):
    save = tmp_path / "r.rrd"
    save.write_bytes(EARLIER)
    run = subprocess.Popen(
        [sys.executable, "-m", "gasviz", "crater", "--save", str(save)],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    time.sleep(delay)
    run.send_signal(signal.SIGINT)
    output = run.communicate(timeout=60)[0]
    if run.returncode == 0 or "holds the run so far" in output:
        pytest.skip("the run had started before the interrupt (tested above)")
    if run.returncode == -signal.SIGINT and f"{os.sep}gasviz{os.sep}" not in output:
        # On a loaded machine Python's own start (site, runpy) can outlast the delay: no line of gasviz
        # had run, so none could turn the interrupt into one line. From gasviz's first line on, one must.
        pytest.skip("the interrupt came while Python itself started, before gasviz's first line")
    assert run.returncode == 130 and "Traceback" not in output and "Interrupted" in output, output
    assert len(output.strip().splitlines()) <= 2, output
    assert save.read_bytes() == EARLIER or save.read_bytes()[:4] == b"RRF2"
    assert not [name for name in files(tmp_path) if "partial" in name]


def small_disk(tmp_path, megabytes):
    """A tmpfs of `megabytes` (root only: skipped elsewhere)."""
    mount = tmp_path / "disk"
    mount.mkdir()
    done = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", f"size={megabytes}m", "tmpfs", str(mount)], capture_output=True, text=True
    )
    if done.returncode != 0:
        pytest.skip(f"cannot mount a small filesystem here: {done.stderr.strip()}")
    return mount


@pytest.fixture
def disk(tmp_path):
    mounts = []

    def make(megabytes):
        mounts.append(small_disk(tmp_path, megabytes))
        return mounts[-1]

    yield make
    for mount in mounts:
        subprocess.run(["umount", str(mount)], capture_output=True)


def test_a_full_disk_is_one_line_and_leaves_the_earlier_file(disk):
    mount = disk(2)
    save = mount / "r.rrd"
    save.write_bytes(EARLIER)
    # About 2.5 MB of recording, estimated at 3: allowed to start on 2 MB, it fills the disk midway. In a
    # process of its own, which must end: rerun's exit hook would wait for the dead file writer for ever.
    result = subprocess.run(
        [sys.executable, "-m", "gasviz", "equilibrium", "--n", "2000", "--radius", "0.004", "--save", str(save)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert result.returncode == 1 and "Traceback" not in result.stderr, result.stderr
    assert "full" in result.stderr and str(mount) in result.stderr
    assert save.read_bytes() == EARLIER and files(mount) == ["r.rrd"]


def test_a_disk_clearly_too_small_is_refused_before_the_run(disk):
    mount = disk(1)
    result = runner.invoke(app, ["equilibrium", "--n", "20000", "--radius", "0.001", "--save", str(mount / "r.rrd")])
    one_line_error(result, "--save")
    assert "MB free" in result.output and files(mount) == []


def test_an_inelastic_collapse_is_reported_and_the_tc_model_carries_the_gas_through_it(tmp_path):
    summary = tmp_path / "s.json"
    result = runner.invoke(
        app, ["dissipation", "--n", "500", "--xi", "0", "--tc", "0", "--no-save", "--summary", str(summary)]
    )
    assert result.exit_code == 0 and "inelastic collapse" in result.output and "--tc" in result.output
    collapsed = run_of(json.loads(summary.read_text()))
    assert collapsed["collapse"]["simulated_time"] < 0.1  # 15 collisions per disc, used up at once
    for tc in ("1e-5", None):  # one given, and the default
        result = runner.invoke(
            app,
            [
                "dissipation",
                "--n",
                "500",
                "--xi",
                "0",
                "--no-save",
                "--summary",
                str(summary),
                *(["--tc", tc] if tc else []),
            ],
        )
        assert result.exit_code == 0 and "collapse" not in result.output
        carried = run_of(json.loads(summary.read_text()))
        assert "collapse" not in carried and carried["simulated_time"] > 10 * collapsed["simulated_time"]


def test_by_default_a_more_inelastic_gas_loses_more_of_its_energy(tmp_path):
    # With t_c = 0, xi = 0.6 and 0.5 collapse and lose less than 0.7 does; the default t_c carries them.
    summary = tmp_path / "s.json"
    result = runner.invoke(
        app, ["dissipation", "--xi", "0.7", "--xi", "0.6", "--xi", "0.5", "--no-save", "--summary", str(summary)]
    )
    assert result.exit_code == 0 and "collapse" not in result.output, result.output
    runs = json.loads(summary.read_text())["runs"]
    left = [run["energy"]["fraction"] for run in runs]
    assert left[0] > left[1] > left[2] and left[2] < 0.02 and all("collapse" not in run for run in runs)
    assert runs[0]["parameters"]["tc"] == pytest.approx(1e-5 * 0.02166, rel=1e-3)  # of the mean free time


# The fuzz test: every scene command with generated values, small enough to run.
EDGES = [0.0, -1.0, math.inf, -math.inf, math.nan, 1e-320, 1e300, 1e-100]


def values(low, high):
    return st.one_of(st.sampled_from(EDGES), st.floats(low, high))


def option(name, strategy):
    return st.one_of(st.just([]), strategy.map(lambda v: [name, repr(v) if isinstance(v, float) else str(v)]))


COMMANDS = {
    "equilibrium": [
        ("--n", st.sampled_from([0, 1, 2, 50, 300])),
        ("--radius", values(1e-4, 0.02)),
        ("--mass", values(0.1, 100)),
        ("--v0", values(0.1, 10)),
        ("--collisions-per-disc", values(0.5, 3)),
        ("--fps", values(1, 1000)),
    ],
    "mixture": [
        ("--n", st.sampled_from([2, 50, 300])),
        ("--mass-ratio", values(0.1, 100)),
        ("--v0", values(0.1, 10)),
        ("--collisions-per-disc", values(0.5, 3)),
    ],
    "dissipation": [
        ("--n", st.sampled_from([2, 50, 300])),
        ("--xi", values(0, 1)),
        ("--tc", values(0, 1e-3)),
        ("--collisions-per-disc", values(0.5, 3)),
        ("--box-every", st.sampled_from([0, 1, 7])),
    ],
    "crater": [
        ("--n", st.sampled_from([0, 1, 50, 200])),
        ("--speed", values(0.5, 10)),
        ("--mass-ratio", values(1, 100)),
        ("--radius-ratio", values(1, 10)),
        ("--xi", values(0, 1)),
        ("--tc", values(0, 1e-4)),
        ("--energy-fraction", values(0.05, 0.9)),
        ("--until-time", values(0.01, 0.1)),
        ("--fps", values(10, 400)),
        ("--packing", values(0.05, 0.54)),
    ],
}
DEFAULTS = {
    "equilibrium": SMALL_GAS,
    "mixture": SMALL_GAS,
    "dissipation": ["--n", "300", "--xi", "0.8", "--collisions-per-disc", "3"],
    "crater": ["--n", "200", "--until-time", "0.05"],
}


@st.composite
def command_lines(draw):
    scene = draw(st.sampled_from(sorted(COMMANDS)))
    args = list(DEFAULTS[scene])
    for name, strategy in COMMANDS[scene]:
        args += draw(option(name, strategy))
    return scene, args


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(command_lines())
def test_every_command_line_ends_in_a_result_or_a_one_line_error(tmp_path, command):
    scene, args = command
    folder = tmp_path / f"run{time.perf_counter_ns()}"
    folder.mkdir()
    save = folder / "r.rrd"
    save.write_bytes(EARLIER)
    result = runner.invoke(app, [scene, *args, "--save", str(save), "--summary", str(folder / "s.json")])
    assert result.exit_code in (0, 2), (args, result.output, result.exception)
    assert (
        "Traceback" not in result.output
        and not isinstance(result.exception, Exception)
        or isinstance(result.exception, SystemExit)
    ), (args, result.output)
    if result.exit_code == 2:
        assert files(folder) == ["r.rrd"] and save.read_bytes() == EARLIER, (args, files(folder))
    else:
        assert files(folder) == ["r.rrd", "s.json"] and save.read_bytes()[:4] == b"RRF2", (args, files(folder))
