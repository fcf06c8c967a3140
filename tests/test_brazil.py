"""The Brazil-nut effect: a large disc at the bottom of a bed of small ones on
a floor shaken at Gamma = 3 rises to the top; and the scene's command and
recording."""

import json

import pytest
from rerun.chunk import RrdReader
from typer.testing import CliRunner

from gasviz.cli.commands import app
from gasviz.scenes import BrazilNutScene, run_scene

from .helpers import run_of

runner = CliRunner()


def test_at_gamma_3_the_intruder_rises_to_the_top_in_at_least_4_of_5_seeds():
    """200 small discs in ten rows, the intruder 4 times as wide and as dense, restitution 0.7, the floor
    at A = 1, Gamma = 3: its top reaches the bed's surface within 150 time units (about 41 cycles; these
    seeds rise in 59 to 103, 16 to 28 cycles, docs/study.md)."""
    rises = [run_of(run_scene(BrazilNutScene(seed=seed, until_time=150.0)))["brazil_nut"] for seed in range(5)]
    risen = [r for r in rises if r["risen"]]
    assert len(risen) >= 4, rises
    assert all(10 < r["rise_cycles"] < 42 for r in risen)


def test_the_brazil_nut_command_records_the_intruder_and_the_heights(tmp_path):
    save, summary = tmp_path / "nut.rrd", tmp_path / "nut.json"
    result = runner.invoke(app, ["brazil-nut", "--quality", "draft", "--save", str(save), "--summary", str(summary)])
    assert result.exit_code == 0, result.output
    run = run_of(json.loads(summary.read_text()))
    assert run["wall_collisions"] > 0 and run["brazil_nut"]["omega"] == pytest.approx(3.0**0.5)
    assert "the intruder" in result.output
    paths = set(RrdReader(str(save)).store().schema().entity_paths())
    for entity in (
        "/box/discs",
        "/box/floor",
        "/box/intruder/path",
        "/height/intruder",
        "/height/surface",
        "/height/floor",
    ):
        assert entity in paths, entity


@pytest.mark.parametrize(
    "args, option",
    [
        (["--n", "100", "--layers", "3"], "--layers"),
        (["--size-ratio", "50"], "--size-ratio"),
    ],
)
def test_bad_options_name_the_option(args, option):
    result = runner.invoke(app, ["brazil-nut", *args, "--no-save"])
    assert result.exit_code == 2, result.output
    assert option in result.output and "Traceback" not in result.output


def test_a_scan_in_the_size_ratio_writes_the_rise_time_per_value_over_seeds(tmp_path):
    """Six rows of small discs shaken for 60 time units: an intruder 4 wide rises in both seeds, one 2
    wide in neither by then; the table, the statistics and the figure agree."""
    result = runner.invoke(
        app,
        [
            "scan",
            "brazil-nut",
            "--vary",
            "size-ratio",
            "--values",
            "2,4",
            "--seeds",
            "2",
            "--layers",
            "6",
            "--until-time",
            "60",
            "--workers",
            "1",
            "--out",
            str(tmp_path),
        ],
    )
    assert result.exit_code == 0, result.output
    scan = json.loads((tmp_path / "brazil-nut-size-ratio.json").read_text())
    rows = scan["rows"]
    assert [(r["size_ratio"], r["seed"]) for r in rows] == [(2.0, 0), (2.0, 1), (4.0, 0), (4.0, 1)]
    small, large = scan["statistics"]
    assert (small["risen"], large["risen"]) == (0, 2) and small["rise_cycles"]["mean"] is None
    rises = [r["rise_cycles"] for r in rows if r["size_ratio"] == 4.0]
    assert large["rise_cycles"]["mean"] == pytest.approx(sum(rises) / 2)
    assert all(5 < cycles < 20 for cycles in rises)
    assert "omega" not in scan["fixed"] and "mass_ratio" not in scan["fixed"]  # they follow the size and Gamma
    assert (tmp_path / "brazil-nut-size-ratio.png").stat().st_size > 0
    assert "--size-ratio 4 small diameters: rose in 2 of 2 runs" in result.output


@pytest.mark.parametrize(
    "args, message",
    [
        (["--vary", "colour", "--values", "1"], "--vary must be one of"),
        (["--vary", "gamma", "--values", "3,3"], "repeated"),
        (["--vary", "size-ratio", "--values", "200"], "--values 200"),
    ],
)
def test_a_bad_brazil_nut_scan_is_refused_naming_the_option(tmp_path, args, message):
    result = runner.invoke(app, ["scan", "brazil-nut", *args, "--out", str(tmp_path / "out")])
    assert result.exit_code == 2, result.output
    assert message in " ".join(result.output.split()) and "Traceback" not in result.output
    assert not (tmp_path / "out").exists()  # refused before anything was made
