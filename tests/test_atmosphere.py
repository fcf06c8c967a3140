"""A granular atmosphere against what is known: elastic discs above a thermal
floor in gravity follow the barometric law where dilute and hydrostatic
balance with Henderson's equation of state where not, at the floor's
temperature at every height; inelastic ones cool as they rise and float on a
hot layer. And the scene's command and recording."""

import json
import math

import numpy as np
import pytest
from rerun.chunk import RrdReader
from typer.testing import CliRunner

from gasviz import theory
from gasviz.cli.commands import app
from gasviz.scenes import AtmosphereScene, run_scene

from .helpers import run_of

runner = CliRunner()


def atmosphere(**parameters):
    return run_of(run_scene(AtmosphereScene(**parameters)))["atmosphere"]


def test_the_theory_reduces_to_the_barometric_law_when_dilute_and_holds_its_column():
    y = np.linspace(0.5, 200.0, 2001)
    dilute = theory.hydrostatic_density(y, 0.01, 20.0, 1.0, 0.5, 200.0)
    assert dilute == pytest.approx(theory.barometric_density(y, 0.01, 20.0, 0.5, 200.0), rel=2e-3)  # Z - 1 ~ 2 eta
    dense = theory.hydrostatic_density(y, 5.0, 10.0, 1.0, 0.5, 200.0)
    assert np.trapezoid(dense, y) == pytest.approx(5.0, rel=1e-3)
    # Denser at the floor, the gas is stiffer than ideal: it reaches higher than the barometric law.
    assert dense[0] < theory.barometric_density(0.5, 5.0, 10.0, 0.5, 200.0)
    assert dense[0] * math.pi / 4 < 1.0
    # Hydrostatic balance: d(n Z) / dy = -n / H, Z from Henderson's equation of state.
    pressure = dense * np.array([theory.compressibility(eta) for eta in dense * math.pi / 4])
    assert np.gradient(pressure, y)[10:1000] == pytest.approx(-dense[10:1000] / 10.0, rel=1e-3)
    # A hundred layers over a scale height of one diameter: packed near Henderson's limit at the floor.
    y = np.linspace(0.5, 300.0, 30001)
    packed = theory.hydrostatic_density(y, 100.0, 1.0, 1.0, 0.5, 300.0)
    assert np.trapezoid(packed, y) == pytest.approx(100.0, rel=1e-3) and 0.85 < packed[0] * math.pi / 4 < 1.0


def test_an_elastic_atmosphere_at_finite_density_follows_henderson_and_the_floors_temperature():
    """Two layers over a scale height of 10 diameters (packing 0.13 at the floor, 28 % off the barometric
    law): the density within 3 % of hydrostatic balance with Henderson's equation of state, the
    temperature within 2.5 % of the floor's at every height holding a tenth of the densest's discs."""
    a = atmosphere(width=500.0, until_time=4000.0, fps=1.0)
    assert a["density_deviation"]["henderson"] < 0.03
    assert a["density_deviation"]["barometric"] > 0.2  # the test can tell the two apart
    assert a["temperature_deviation"] < 0.025
    assert a["height"] == pytest.approx(a["theory_height"], rel=0.02)
    assert a["compared_heights"][1] > 2.5 * 10.0 and not a["leidenfrost"]


def test_a_dilute_elastic_atmosphere_follows_the_barometric_law():
    """A quarter layer over a scale height of 30 diameters (packing 0.006 at the floor): the density's
    decay length fitted over 0.1 to 2.4 scale heights within 2 % of kT / m g, the centre of mass a scale
    height above the lowest a centre can be (within 2 %)."""
    a = atmosphere(width=2000.0, layers=0.25, scale_height=30.0, until_time=4000.0, fps=1.0)
    assert a["floor_packing"] < 0.01
    assert a["fitted_scale_height"] == pytest.approx(30.0, rel=0.02)
    assert a["height"] - 0.5 == pytest.approx(30.0, rel=0.02)
    assert a["temperature_deviation"] < 0.05


def test_an_inelastic_atmosphere_cools_with_height_and_floats_on_a_hot_layer():
    """Restitution 0.9 and ten layers over a scale height of 30: the densest layer is lifted above the
    floor, over a gas several times hotter than it (the Leidenfrost state); with two layers at
    restitution 0.8 the gas is still densest at the floor, and cooler higher up."""
    floating = atmosphere(width=100.0, layers=10.0, scale_height=30.0, xi=0.9, until_time=1000.0)
    assert floating["leidenfrost"]
    assert floating["densest_height"] > 5.0
    assert floating["temperature_at_floor"] > 4.0 * floating["temperature_at_densest"]
    resting = atmosphere(width=200.0, layers=2.0, xi=0.8, until_time=1000.0)
    assert not resting["leidenfrost"] and resting["densest_height"] < 2.0
    assert resting["temperature_at_floor"] < 1.0


def test_the_atmosphere_command_records_its_profiles_beside_theory(tmp_path):
    save, summary = tmp_path / "atmosphere.rrd", tmp_path / "atmosphere.json"
    result = runner.invoke(app, ["atmosphere", "--quality", "draft", "--save", str(save), "--summary", str(summary)])
    assert result.exit_code == 0, result.output
    run = run_of(json.loads(summary.read_text()))
    assert run["wall_collisions"] > 0 and run["parameters"]["gravity"] == pytest.approx(0.1)
    assert "of Henderson's hydrostatics" in result.output and "the barometric law" in result.output
    paths = set(RrdReader(str(save)).store().schema().entity_paths())
    for entity in (
        "/box/discs",
        "/profiles/density",
        "/profiles/density/barometric",
        "/profiles/density/henderson",
        "/profiles/temperature",
        "/profiles/temperature/floor",
        "/height/measured",
        "/height/theory",
        "/temperature/gas",
    ):
        assert entity in paths, entity


def test_a_run_stopped_before_it_settled_sums_up_what_it_has():
    scene = AtmosphereScene(width=50.0, until_time=100.0)
    a = scene.summary(scene.start())["atmosphere"]
    assert a == {"frames_averaged": 0, "layers": 2.0, "scale_height": 10.0}


@pytest.mark.parametrize(
    "args, option",
    [
        (["--n", "300", "--layers", "3"], "--layers"),
        (["--settle", "500", "--until-time", "100"], "--settle"),
        (["--height", "3", "--layers", "5"], "--height"),
    ],
)
def test_bad_options_name_the_option(args, option):
    result = runner.invoke(app, ["atmosphere", *args, "--no-save"])
    assert result.exit_code == 2, result.output
    assert option in result.output and "Traceback" not in result.output


def test_a_scene_file_sets_gravity_and_drives_its_walls(tmp_path):
    """[physics] gravity and [walls] give the file's Simulation its gravity, a thermal floor or a vibrating
    one (frequency in cycles: w = 2 pi f); what cannot be is refused in one line naming the file."""
    from gasviz.scenes.from_file import scene_class

    body = (
        "[box]\nsize = [20.0, 30.0]\nperiodic = [true, false]\n[physics]\ngravity = [0.0, -0.5]\n{walls}\n"
        '[[group]]\nname = "gas"\nn = 50\nradius = 0.5\nregion = [0, 0.5, 20, 10]\ntemperature = 1.0\n'
        "[stop]\nuntil_time = 20.0\n"
    )
    thermal = tmp_path / "thermal.toml"
    thermal.write_text(body.format(walls="[walls]\nbottom = {temperature = 2.0}"))
    simulation = scene_class(thermal)().build()
    assert simulation.gravity == (0.0, -0.5) and simulation.wall_temperature == {"bottom": 2.0}
    shaken = tmp_path / "shaken.toml"
    shaken.write_text(body.format(walls="[walls]\nbottom = {vibration = {amplitude = 0.1, frequency = 3.0}}"))
    assert scene_class(shaken)().build().floor_vibration == pytest.approx((0.1, 2 * math.pi * 3.0))
    result = runner.invoke(app, ["run", str(thermal), "--no-save"])
    assert result.exit_code == 0, result.output
    for walls, message in (
        ("[walls]\nleft = {temperature = 1.0}", "the left wall cannot be thermal"),
        ("[walls]\ntop = {vibration = {amplitude = 0.1, frequency = 1.0}}", "only the floor"),
        ("[walls]\nbottom = {}", "give temperature or vibration"),
        ("[walls]\nbottom = {vibration = {amplitude = 0.1}}", "give frequency"),
        ("[stop]\nenergy_fraction = 0.5", "gravity trades with height"),
    ):
        bad = tmp_path / "bad.toml"
        bad.write_text(
            body.format(walls=walls).replace("[stop]\nuntil_time = 20.0\n", "")
            if walls.startswith("[stop]")
            else body.format(walls=walls)
        )
        result = runner.invoke(app, ["run", str(bad), "--no-save"])
        assert result.exit_code == 2 and message in result.output and "Traceback" not in result.output, result.output
