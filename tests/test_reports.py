"""What a run says of itself: one summary schema for every command, a report
that speaks of what the scene is about, a resumed run's own counts, and the
default recording's name."""

import json
from pathlib import Path

import jsonschema
import pytest
from typer.testing import CliRunner

from gasviz.cli.commands import app

from .helpers import run_of

runner = CliRunner()
SCHEMA = json.loads((Path(__file__).resolve().parent.parent / "docs" / "summary.schema.json").read_text())
GAS = ["--n", "400", "--radius", "0.006", "--collisions-per-disc", "4"]
COMMANDS = {
    "equilibrium": ["equilibrium", *GAS],
    "mixture": ["mixture", *GAS],
    "dissipation, one xi": ["dissipation", *GAS, "--xi", "0.8"],
    "dissipation, two": ["dissipation", *GAS, "--xi", "1", "--xi", "0.8"],
    "crater": ["crater", "--n", "300"],
    "brazil nut": ["brazil-nut", "--quality", "draft"],
    "atmosphere": ["atmosphere", "--width", "100", "--until-time", "100", "--fps", "1"],
    "cooling, a mixture": [
        "cooling",
        "--n",
        "300",
        "--packing",
        "0.05",
        "--fraction",
        "0.5",
        "--mass-ratio",
        "4",
        "--collisions-per-disc",
        "40",
    ],
}
EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def summary_and_output(tmp_path, *args):
    summary = tmp_path / "s.json"
    result = runner.invoke(app, [str(a) for a in args] + ["--summary", str(summary)])
    assert result.exit_code == 0, result.output
    return json.loads(summary.read_text()), " ".join(result.output.split())


@pytest.fixture(scope="module")
def summaries(tmp_path_factory):
    out = {}
    for name, args in COMMANDS.items():
        directory = tmp_path_factory.mktemp("summaries")
        out[name] = summary_and_output(directory, *args, "--save", directory / "r.rrd")
    directory = tmp_path_factory.mktemp("file")
    out["scene file"] = summary_and_output(
        directory, "run", EXAMPLES / "brownian.toml", "--until-time", "0.05", "--no-save"
    )
    return out


@pytest.mark.parametrize("name", [*COMMANDS, "scene file"])
def test_every_commands_summary_has_the_one_documented_shape(summaries, name):
    summary, _ = summaries[name]
    jsonschema.validate(summary, SCHEMA)
    assert isinstance(summary["runs"], list) and all("/" not in run["name"] for run in summary["runs"])


def test_a_scene_of_one_run_and_of_several_differ_only_in_their_runs(summaries):
    one, _ = summaries["dissipation, one xi"]
    two, _ = summaries["dissipation, two"]
    assert set(one) == set(two) and [r["name"] for r in one["runs"]] == ["xi_0.8"]
    assert [r["name"] for r in two["runs"]] == ["xi_1", "xi_0.8"]
    assert [r["parameters"]["xi"] for r in two["runs"]] == [1.0, 0.8]


def test_kinetic_theorys_equal_temperatures_are_given_only_for_an_elastic_gas(summaries):
    mixture, _ = summaries["mixture"]
    assert "theory" in run_of(mixture) and "maxwell" in run_of(mixture)
    cooling, _ = summaries["dissipation, two"]
    elastic, inelastic = run_of(cooling, "xi_1"), run_of(cooling, "xi_0.8")
    assert "theory" in elastic and "theory" not in inelastic and "maxwell" not in inelastic


def test_the_equilibrium_report_sets_the_distance_from_maxwell_beside_the_sampling_noise(summaries):
    summary, output = summaries["equilibrium"]
    distance = run_of(summary)["maxwell"]["discs"]
    assert distance["noise"] == pytest.approx(0.8687 / 400**0.5) and distance["noise_std"] < distance["noise"]
    assert 0 <= distance["p_value"] <= 1
    assert f"KS {distance['ks']:.2g}; exact samples of the law give {distance['noise']:.2g}" in output


def test_each_group_is_reported_from_its_start_to_its_end_and_one_disc_by_its_speed(summaries):
    summary, output = summaries["mixture"]
    light = run_of(summary)["species"]["light"]
    assert light["start"]["temperature"] == pytest.approx(0.5 * 10 * 5**2)  # every disc at v0 = 5
    assert (
        f"temperature (mean kinetic energy) {light['start']['temperature']:.4g} -> "
        f"{light['end']['temperature']:.4g}" in output
    )
    summary, output = summaries["crater"]
    projectile = run_of(summary)["species"]["projectile"]
    assert set(projectile["start"]) == {"speed", "kinetic_energy"} and projectile["start"]["speed"] == 5.0
    assert "projectile: one disc, speed 5 -> " in output
    assert "kT" not in output.split("projectile: ")[1].split("crater:")[0]


def test_the_craters_threshold_is_reported_in_the_radii_it_is_given_in(summaries):
    _, output = summaries["crater"]
    assert "displaced by more than 1 bed radius" in output


def test_the_reported_throughput_is_the_runs_own_wall_time_recording_included(summaries):
    summary, output = summaries["equilibrium"]
    run = run_of(summary)
    assert run["pair_collisions_per_second"] == pytest.approx(run["pair_collisions"] / run["wall_time"])
    assert f"{run['pair_collisions_per_second'] / 1e6:.2f} M pair collisions/s with the recording" in output
    assert summary["recording"]["added_time"] == pytest.approx(run["recording_time"])


def test_a_collapse_names_the_run_that_collapsed(tmp_path):
    summary, output = summary_and_output(
        tmp_path, "dissipation", "--n", "500", "--xi", "0.9", "--xi", "0", "--tc", "0", "--no-save"
    )
    assert "collapse" in run_of(summary, "xi_0") and "collapse" not in run_of(summary, "xi_0.9")
    assert "Warning: xi_0: inelastic collapse" in output


def test_a_resumed_run_reports_its_own_collisions_time_and_speed(tmp_path):
    first, _ = summary_and_output(tmp_path, "mixture", *GAS, "--no-save", "--final-state", tmp_path / "half.npz")
    (tmp_path / "resume.toml").write_text('initial_state = "half.npz"\n[stop]\ncollisions_per_disc = 8\n')
    summary, output = summary_and_output(tmp_path, "run", tmp_path / "resume.toml", "--no-save")
    before, run = run_of(first), run_of(summary)
    assert run["start"]["pair_collisions"] == before["pair_collisions"] > 0
    assert run["start"]["simulated_time"] == before["simulated_time"]
    assert run["collisions_per_disc"] == pytest.approx(4.0, abs=0.01)  # from 4 to 8 per disc: its own 4
    assert run["duration"] == pytest.approx(run["simulated_time"] - before["simulated_time"])
    assert run["pair_collisions_per_second"] == pytest.approx(run["pair_collisions"] / run["wall_time"])
    assert f"from the saved state at t = {before['simulated_time']:.4g}" in output
    assert f"after {run['pair_collisions']:,} more pair collisions" in output


def test_the_default_recording_is_named_after_what_distinguishes_the_run(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    crater = ["crater", "--n", "200", "--until-time", "0.02"]
    result = runner.invoke(app, crater)
    assert result.exit_code == 0 and Path("recordings/crater-n200-until-time0.02-seed0.rrd").exists(), result.output
    assert "replacing" not in result.output
    result = runner.invoke(app, [*crater, "--quality", "draft", "--seed", "3", "--no-collisions"])
    assert Path("recordings/crater-draft-n200-until-time0.02-collisions-off-seed3.rrd").exists(), result.output
    result = runner.invoke(app, crater)  # the same run again: says it replaces the first
    assert "replacing recordings/crater-n200-until-time0.02-seed0.rrd (" in " ".join(result.output.split())
    (tmp_path / "resume.toml").write_text('initial_state = "state.npz"\n[stop]\nuntil_time = 0.04\n')
    runner.invoke(app, [*crater, "--no-save", "--final-state", "state.npz"])
    result = runner.invoke(app, ["run", "resume.toml"])
    assert result.exit_code == 0 and Path("recordings/resume-from-state.rrd").exists(), result.output
    from .test_recording import Recording

    names = [
        batch.column("RecordingInfo:name").to_pylist()[0][0]
        for chunk in Recording("recordings/resume-from-state.rrd")
        .store.stream()
        .filter(content="/__properties", is_static=True)
        if "RecordingInfo:name" in (batch := chunk.to_record_batch()).schema.names
    ]
    assert names == ["resume · from state.npz · standard"]  # the run that made it, not a seed it never used


def test_a_run_the_event_budget_stops_says_so_and_why(tmp_path, monkeypatch):
    from gasviz.scenes import running

    monkeypatch.setattr(running, "MIN_EVENT_BUDGET", 5000)
    monkeypatch.setattr(running, "EVENT_BUDGET", 1)
    summary, output = summary_and_output(tmp_path, "equilibrium", *GAS, "--no-save")
    jsonschema.validate(summary, SCHEMA)
    run = run_of(summary)
    assert run["stop_reason"] == "event_budget" and run["event_budget"] == 5000 and run["events"] <= 5000
    assert "stopped on the event budget" in output and "Warning: the run was stopped after 5,000 events" in output


def test_a_collapse_after_a_change_advises_the_change_that_fits_the_command_in_plain_text(tmp_path):
    (tmp_path / "xi.toml").write_text("[[change]]\nat = 0.001\nrestitution = 0.1\n")
    gas = ["--n", "1000", "--radius", "0.01", "--collisions-per-disc", "300"]
    summary, output = summary_and_output(tmp_path, "equilibrium", *gas, "--changes", tmp_path / "xi.toml", "--no-save")
    assert "collapse" in run_of(summary)
    assert "a restitution change keeps its t_c at 0: change tc too" in output
    assert "(a [[change]] with tc = a contact time, docs/scenes.md)" in output  # brackets printed, not eaten
    summary, output = summary_and_output(tmp_path, "dissipation", "--n", "500", "--xi", "0", "--tc", "0", "--no-save")
    assert "Give --tc a contact time to run through it." in output
