"""The Brazil-nut effect: a large disc at the bottom of a bed of small ones on
a floor shaken at Gamma = 3 rises to the top; and the scene's command and
recording."""

import json

import pytest
from rerun.chunk import RrdReader
from typer.testing import CliRunner

from gasviz.cli import app
from gasviz.scenes import BrazilNutScene, run_scene

from .helpers import run_of

runner = CliRunner()


def test_at_gamma_3_the_intruder_rises_to_the_top_in_at_least_4_of_5_seeds():
    """200 small discs in ten rows, the intruder 4 times as wide and as dense, restitution 0.7, the floor
    at A = 1, Gamma = 3: its top reaches the bed's surface within 300 time units (about 80 cycles)."""
    rises = [run_of(run_scene(BrazilNutScene(seed=seed)))["brazil_nut"] for seed in range(5)]
    risen = [r for r in rises if r["risen"]]
    assert len(risen) >= 4, rises
    assert all(10 < r["rise_cycles"] < 80 for r in risen)


def test_the_brazil_nut_command_records_the_intruder_and_the_heights(tmp_path):
    save, summary = tmp_path / "nut.rrd", tmp_path / "nut.json"
    result = runner.invoke(app, ["brazil-nut", "--quality", "draft", "--save", str(save), "--summary", str(summary)])
    assert result.exit_code == 0, result.output
    run = run_of(json.loads(summary.read_text()))
    assert run["wall_collisions"] > 0 and run["brazil_nut"]["omega"] == pytest.approx(3.0 ** 0.5)
    assert "the intruder" in result.output
    paths = set(RrdReader(str(save)).store().schema().entity_paths())
    for entity in ("/box/discs", "/box/intruder/path", "/height/intruder", "/height/surface", "/height/floor"):
        assert entity in paths, entity


@pytest.mark.parametrize("args, option", [
    (["--n", "100", "--layers", "3"], "--layers"),
    (["--size-ratio", "50"], "--size-ratio"),
])
def test_bad_options_name_the_option(args, option):
    result = runner.invoke(app, ["brazil-nut", *args, "--no-save"])
    assert result.exit_code == 2, result.output
    assert option in result.output and "Traceback" not in result.output
