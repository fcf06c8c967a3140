"""Each scene's parameters, declared once: what the presets do in Python and on
the command line, and the options and errors the declaration makes."""

import json

import pytest
from typer.testing import CliRunner

from gasviz.cli.commands import app
from gasviz.scenes import SCENES, CraterScene, DissipationScene, EquilibriumScene, MixtureScene
from gasviz.scenes.checks import ParameterError

runner = CliRunner()


def test_a_preset_sets_what_it_names_and_leaves_the_rest_at_the_defaults():
    draft, standard = EquilibriumScene(quality="draft"), EquilibriumScene()
    assert (draft.n, draft.collisions_per_disc) == (5000, 10.0)
    assert (standard.n, standard.collisions_per_disc) == (50_000, 50.0)
    assert (draft.radius, draft.v0, draft.mass) == (standard.radius, standard.v0, standard.mass)
    precise = MixtureScene(quality="precise")
    assert (precise.n, precise.box_every, precise.v0) == (200_000, 5, 5.0)
    assert DissipationScene(quality="draft").n == 1000
    crater = CraterScene(quality="precise")
    assert (crater.tc, crater.fps, crater.n) == (1e-7, 800.0, 2000)


def test_a_parameter_given_wins_over_the_preset():
    scene = EquilibriumScene(quality="draft", n=7000)
    assert (scene.n, scene.collisions_per_disc) == (7000, 10.0)
    assert CraterScene(quality="draft", fps=80.0).fps == 80.0


def test_an_unknown_parameter_or_quality_is_refused_by_name():
    with pytest.raises(TypeError, match="'radius'"):
        CraterScene(radius=0.01)
    with pytest.raises(ParameterError, match="quality must be one of draft, standard, precise, got 'rough'"):
        CraterScene(quality="rough")


def test_values_are_checked_against_their_declared_range():
    with pytest.raises(ParameterError, match="xi must be from 0 to 1, got 1.5"):
        CraterScene(xi=1.5)
    with pytest.raises(ParameterError, match="energy_fraction must be between 0 and 1, both excluded, got 1"):
        CraterScene(energy_fraction=1)
    with pytest.raises(ParameterError, match="n must be a whole number from 2"):
        EquilibriumScene(n=1)
    with pytest.raises(ParameterError, match="xis must be from 0 to 1, got -0.1"):
        DissipationScene(xis=(0.9, -0.1))
    with pytest.raises(ParameterError, match="color must be one of species, speed, displacement"):
        CraterScene(color="red")
    assert DissipationScene(xis=[0.5]).xis == (0.5,)  # a list becomes the tuple the summary lists


def summary_of(tmp_path, *args):
    summary = tmp_path / "s.json"
    result = runner.invoke(app, [*args, "--summary", str(summary)])
    assert result.exit_code == 0, result.output
    return json.loads(summary.read_text())


def test_the_command_line_applies_a_preset_as_python_does(tmp_path):
    data = summary_of(tmp_path, "crater", "--quality", "draft", "--no-save")
    assert data["quality"] == "draft" and data["parameters"]["fps"] == 50.0
    data = summary_of(tmp_path, "crater", "--quality", "draft", "--fps", "80", "--save", str(tmp_path / "c.rrd"))
    assert data["parameters"]["fps"] == 80.0  # given: wins over the preset
    assert data["recording"]["box_every"] == 4  # the preset's, where none is given
    data = summary_of(tmp_path, "equilibrium", "--quality", "draft", "--n", "3000", "--no-save")
    assert data["parameters"] == EquilibriumScene(quality="draft", n=3000).parameters()
    assert (data["parameters"]["n"], data["parameters"]["collisions_per_disc"]) == (3000, 10.0)


@pytest.mark.parametrize("name", list(SCENES))
def test_every_declared_parameter_is_an_option_with_its_default_and_no_other_scenes_words(name):
    text = " ".join(runner.invoke(app, [name, "--help"], env={"COLUMNS": "400"}).output.split())
    for parameter in SCENES[name].PARAMETERS:
        assert parameter.flag in text
        assert parameter.help.split(";")[0] in text
    other = "Maxwell" if name in ("crater", "brazil-nut") else "bed"  # a bed's scenes, and the gases
    assert other not in text
    assert "Physics" in text and "Frames and recording" in text and "Output" in text
    assert "a file of [[change]] tables" in text  # brackets in a help are text, not rich's markup


def test_an_option_out_of_range_is_named_as_the_command_line_spells_it():
    result = runner.invoke(app, ["dissipation", "--xi", "0.9", "--xi", "1.5", "--no-save"])
    assert result.exit_code == 2 and "--xi must be from 0 to 1, got 1.5" in result.output
    result = runner.invoke(app, ["crater", "--energy-fraction", "0", "--no-save"])
    assert result.exit_code == 2 and "--energy-fraction must be between 0 and 1" in result.output


def test_a_quantity_has_one_name_in_every_command_and_the_old_names_still_work_for_a_release(tmp_path):
    # The crater's stop rules are spelled as gasviz run's.
    run_options = " ".join(runner.invoke(app, ["run", "--help"], env={"COLUMNS": "400"}).output.split())
    crater_options = " ".join(runner.invoke(app, ["crater", "--help"], env={"COLUMNS": "400"}).output.split())
    for flag in ("--until-time", "--energy-fraction"):
        assert flag in run_options and flag in crater_options
    assert "--until " not in crater_options and "--energy-left" not in crater_options  # the old: hidden
    data = summary_of(tmp_path, "crater", "--n", "200", "--until", "0.02", "--no-save")
    assert data["parameters"]["until_time"] == 0.02 and data["runs"][0]["simulated_time"] == 0.02
    result = runner.invoke(app, ["crater", "--n", "200", "--until", "0.02", "--no-save"])
    assert "--until is now --until-time" in result.output
    result = runner.invoke(app, ["crater", "--until", "0.02", "--until-time", "0.03", "--no-save"])
    assert result.exit_code == 2 and "--until is the old name of --until-time" in result.output
    with pytest.warns(DeprecationWarning, match="energy_left is now energy_fraction"):
        assert CraterScene(energy_left=0.2).energy_fraction == 0.2


@pytest.mark.parametrize(
    "command", [[], ["view"], ["figures"], ["tradeoff"], ["run"], ["scan", "crater"], *([name] for name in SCENES)]
)
def test_flags_show_as_flags_in_the_help(command):
    text = runner.invoke(app, [*command, "--help"], env={"COLUMNS": "200"}).output
    assert "--help" in text and "<bool>" not in text


def test_the_packing_limit_is_the_engines():
    import sim.placement
    from gasviz.scenes import checks

    assert checks.RANDOM_PACKING == sim.placement.RSA_LIMIT
    with pytest.raises(ParameterError, match="packing must be above 0 and at most 0.54, got 0.55"):
        CraterScene(packing=0.55)


def test_a_crater_scan_takes_every_crater_parameter_but_the_seed_and_the_picture():
    from gasviz.scenes.base import PICTURE_NAMES

    text = " ".join(runner.invoke(app, ["scan", "crater", "--help"], env={"COLUMNS": "400"}).output.split())
    for parameter in CraterScene.PARAMETERS:
        held = parameter.name != "seed" and parameter.name not in PICTURE_NAMES
        assert (f"{parameter.flag} " in text) == held, parameter.name


def test_a_dissipation_of_one_xi_reports_itself_as_the_command_ran_it(tmp_path):
    data = summary_of(tmp_path, "dissipation", "--xi", "0.8", "--n", "300", "--collisions-per-disc", "2", "--no-save")
    assert data["scene"] == "dissipation" and data["parameters"]["xis"] == [0.8] and "xi" not in data["parameters"]
