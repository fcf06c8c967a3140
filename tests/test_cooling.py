"""The homogeneous cooling state in a periodic box against kinetic theory
(gasviz.theory), through the cooling scene: Haff's law with Enskog's rate, the
velocities' fourth cumulant, a mixture's temperature ratio and the clustering
instability; and the scene's command and recording. Each ensemble runs in
seconds: the boxes below L_c hold tens to a thousand discs."""

import json
import math

import numpy as np
import pytest
from rerun.chunk import RrdReader
from typer.testing import CliRunner

from gasviz import analysis, theory
from gasviz.cli.commands import app
from gasviz.scenes import CoolingScene, run_scene
from gasviz.scenes.changes import changes_of
from gasviz.scenes.cooling import HOMOGENEOUS
from gasviz.study import cooling

from .helpers import run_of

runner = CliRunner()


# ---- the theory itself ----


def test_the_theory_reduces_to_its_known_limits():
    # Jenkins and Mancini's chi_ij for equal discs is Henderson's; Z = 1 + 2 eta chi.
    for packing in (0.01, 0.2, 0.5):
        chi = theory.mixture_contact_values(packing, (1.0, 1.0), (0.3, 0.7))
        assert np.allclose(chi, theory.contact_value(packing), rtol=1e-14)
        assert theory.compressibility(packing) == pytest.approx(
            1 + 2 * packing * theory.contact_value(packing), rel=1e-3
        )
    # A "mixture" of one kind of disc cools at Haff's rate (Maxwellian: a2 = 0), with equal temperatures.
    density = 0.1 / (math.pi / 4)  # packing 0.1
    rates = theory.partial_cooling_rates(0.8, density, (1.0, 1.0), (1.0, 1.0), (0.5, 0.5), (1.0, 1.0))
    assert rates == pytest.approx([theory.cooling_rate(0.8, density, 1.0, 1.0, 1.0, a2=0.0)] * 2, rel=1e-12)
    assert theory.temperature_ratio(0.8, density, (1.0, 1.0), (1.0, 1.0), (0.5, 0.5)) == pytest.approx(1.0, abs=1e-9)
    # Heavier discs run hotter in a cooling mixture; no dissipation, no difference.
    assert theory.temperature_ratio(0.9, density, (1.0, 4.0), (1.0, 1.0), (0.5, 0.5)) > 1.1
    assert theory.temperature_ratio(1.0, density, (1.0, 4.0), (1.0, 1.0), (0.5, 0.5)) == 1.0
    # Elastic, Enskog's viscosity is Gass's; dilute, L_c goes as 1 / n.
    for packing in (0.05, 0.3):
        chi = theory.contact_value(packing)
        gass = 1 / chi + 2 * packing + (1 + 8 / math.pi) * chi * packing**2
        assert theory.shear_viscosity(1.0, packing, a2=0.0) == pytest.approx(gass, rel=1e-12)
    dilute = [theory.critical_length(0.9, n, 1.0) * n for n in (1e-4, 2e-4)]
    assert dilute[0] == pytest.approx(dilute[1], rel=1e-3)
    # Sonine's a2 changes sign at xi = 1 / sqrt(2).
    assert theory.sonine_a2(0.9) < 0 < theory.sonine_a2(0.5)
    assert theory.sonine_a2(2**-0.5) == pytest.approx(0, abs=1e-15)


def test_the_measures_read_a_homogeneous_maxwell_gas_as_such():
    rng = np.random.default_rng(3)
    n = 20_000
    velocities = rng.normal(size=(n, 2)) * 0.7 + (5.0, -2.0)  # a drift the temperature must not see
    masses = np.full(n, 2.0)
    assert analysis.granular_temperature(velocities, masses) == pytest.approx(2.0 * 0.49, rel=0.02)
    assert analysis.fourth_cumulant(velocities - velocities.mean(axis=0)) == pytest.approx(0.0, abs=0.03)
    shares = analysis.beyond_thermal(velocities - velocities.mean(axis=0), (2.0, 2.5))
    assert shares == pytest.approx([math.exp(-4.0), math.exp(-6.25)], rel=0.2)
    positions = rng.uniform(0, 100, size=(n, 2))
    assert 0.2 < analysis.shear_amplitude(positions, velocities, masses, (100.0, 100.0)) < 3.0
    # A shear wave carrying every disc at the thermal speed stands sqrt(N) above the noise.
    wave = velocities - velocities.mean(axis=0)
    wave[:, 1] += 0.7 * math.sqrt(2) * np.sin(2 * math.pi * positions[:, 0] / 100.0)
    assert analysis.shear_amplitude(positions, wave, masses, (100.0, 100.0)) > 0.3 * math.sqrt(n)


# ---- the cooling state against theory ----


@pytest.mark.parametrize("xi, packing", [(0.9, 0.05), (0.7, 0.05), (0.9, 0.2)])
def test_haffs_law_holds_with_enskogs_cooling_rate(xi, packing):
    r = cooling.haff(xi, packing, size=0.5, seeds=range(128), workers=1)
    rate, error = r["measured"]
    assert rate == pytest.approx(1.0, abs=0.02) and error < 0.006
    assert r["shear_largest"] < 2 * HOMOGENEOUS  # the fit saw a homogeneous gas


@pytest.mark.slow  # ensembles: 3-8 s
def test_haffs_law_in_the_densest_small_box_and_where_its_rate_goes_beyond_enskog():
    # Packing 0.2, xi = 0.7: L_c is 17.9 diameters, a box of L_c / 2 holds 20 discs.
    small = cooling.haff(0.7, 0.2, size=0.5, seeds=range(256), workers=1)
    assert small["measured"][0] == pytest.approx(1.0, abs=0.03)
    # Nearer L_c the longest waves are slow to decay and correlate colliding discs' velocities: each
    # collision dissipates less than Enskog's (molecular chaos) says, and the gas cools slower.
    near = cooling.haff(0.7, 0.2, size=0.9, seeds=range(128), workers=1)
    assert near["per_collision"][0] < small["per_collision"][0] - 0.08
    assert near["measured"][0] < 0.9


@pytest.mark.slow  # ensembles: 3-8 s
@pytest.mark.parametrize("xi, tolerance", [(0.9, 0.01), (0.7, 0.01), (0.5, 0.02)])
def test_the_fourth_cumulant_follows_sonine(xi, tolerance):
    r = cooling.shape(xi, seeds=range(16), workers=1)
    assert r["measured"][0] == pytest.approx(theory.sonine_a2(xi), abs=tolerance)
    assert r["measured"][1] < tolerance / 2


@pytest.mark.slow  # ensembles: 3-8 s
@pytest.mark.parametrize("xi, radius_ratio", [(0.9, 1.0), (0.8, 1.0), (0.9, 2.0)])
def test_a_cooling_mixture_breaks_equipartition_as_garzo_and_dufty_say(xi, radius_ratio):
    r = cooling.temperature_ratio(xi, radius_ratio=radius_ratio, seeds=range(8), workers=1)
    assert r["measured"][0] == pytest.approx(r["theory"], rel=0.02)
    assert r["measured"][0] > 1.05 and r["box_over_critical"] < 1


@pytest.mark.slow  # ensembles: 3-8 s
def test_a_box_below_the_critical_length_stays_homogeneous_and_one_above_clusters():
    below = cooling.instability(0.9, 0.05, 0.5, seeds=range(4), collisions=300.0, workers=1)
    assert max(below["shear_largest"]) < HOMOGENEOUS and max(below["density_rise"]) < 2.5
    above = cooling.instability(0.9, 0.05, 2.0, seeds=range(4), collisions=300.0, workers=1)
    assert above["seeds_growing"] == 4
    assert above["growth"][0] == pytest.approx(above["growth_theory"], rel=0.15)
    assert min(above["shear_largest"]) > 10 * HOMOGENEOUS and min(above["density_rise"]) > 3


# ---- the scene ----


def test_the_cooling_scene_records_its_fields_flow_and_theory(tmp_path):
    save, summary = tmp_path / "cool.rrd", tmp_path / "cool.json"
    result = runner.invoke(
        app, ["cooling", "--quality", "draft", "--size", "1.5", "--save", str(save), "--summary", str(summary)]
    )
    assert result.exit_code == 0, result.output
    run = run_of(json.loads(summary.read_text()))
    assert run["cooling"]["box_over_critical"] == pytest.approx(1.5, rel=1e-3) and run["wall_collisions"] == 0
    assert run["cooling"]["cooling_rate_over_theory"] == pytest.approx(1.0, abs=0.06)
    assert "of Enskog's" in result.output and "critical lengths wide" in result.output
    assert run["energy"]["fraction"] < 1e-3 and run["collisions_per_disc"] == 150
    paths = RrdReader(str(save)).store().schema().entity_paths()
    for entity in (
        "/box/discs",
        "/box/flow",
        "/box/fields/density",
        "/box/fields/temperature",
        "/cooling/measured",
        "/cooling/haff",
        "/shape/discs",
        "/shape/sonine",
        "/modes/shear",
        "/modes/linear",
        "/tail/discs/beyond_2",
        "/tail/discs/beyond_2_5",
    ):
        assert entity in paths, entity
    assert not any(p.startswith("/temperature/") for p in paths)  # one species: no ratio to plot


def test_a_mixture_plots_its_temperature_ratio_beside_theory(tmp_path):
    save, summary = tmp_path / "mix.rrd", tmp_path / "mix.json"
    result = runner.invoke(
        app,
        [
            "cooling",
            "--n",
            "600",
            "--packing",
            "0.05",
            "--fraction",
            "0.5",
            "--mass-ratio",
            "4",
            "--collisions-per-disc",
            "60",
            "--save",
            str(save),
            "--summary",
            str(summary),
        ],
    )
    assert result.exit_code == 0, result.output
    run = run_of(json.loads(summary.read_text()))
    assert set(run["species"]) == {"light", "heavy"}
    ratio = run["cooling"]["temperature_ratio"]
    assert ratio["measured"] == pytest.approx(ratio["theory"], rel=0.05)
    paths = RrdReader(str(save)).store().schema().entity_paths()
    assert {"/temperature/measured", "/temperature/theory", "/shape/light", "/shape/heavy"} <= set(paths)


@pytest.mark.parametrize(
    "args, option",
    [
        (["--xi", "1"], "--xi"),
        (["--n", "500", "--size", "1"], "--size"),
        (["--mass-ratio", "4"], "--fraction"),
        (["--n", "3", "--packing", "0.5"], "--n"),
    ],
)
def test_bad_options_name_the_option(args, option):
    result = runner.invoke(app, ["cooling", *args, "--no-save"])
    assert result.exit_code == 2, result.output
    assert option in result.output and "Traceback" not in result.output


def test_the_box_is_sized_by_the_critical_length():
    scene = CoolingScene(xi=0.9, packing=0.05, size=2.0)
    assert scene.side == pytest.approx(2.0 * theory.critical_length(0.9, scene.density, 1.0), rel=0.01)
    s = scene.build()
    assert s.periodic == (True, True) and s.box == (scene.side, scene.side)
    assert np.abs(s.momentum).max() < 1e-12 * scene.n
    assert analysis.granular_temperature(s.velocities, s.masses) == pytest.approx(1.0, rel=1e-12)


def test_a_box_too_small_for_a_gas_is_refused_saying_from_what_size_it_holds_one():
    result = runner.invoke(app, ["cooling", "--size", "0.01", "--no-save"])
    assert result.exit_code == 2 and result.output.count("\n") == 1, result.output
    assert "--size 0.01" in result.output and "needs at least 5" in result.output
    smallest = float(result.output.split("give --size ")[1].split()[0])
    assert CoolingScene(size=1.01 * smallest).n >= 5


def test_a_gas_cooled_to_round_off_stops_there_with_its_measures_of_the_gas_before():
    """At xi = 0.5, 300 collisions per disc would cool a gas by e^-110, far past the round-off of its
    centre of mass's velocity: the scene stops at 1e-20 of the start's temperature and says why."""
    result = runner.invoke(app, ["cooling", "--xi", "0.5", "--size", "0.5", "--no-save"])
    assert result.exit_code == 0 and "stopped at round-off" in result.output, result.output
    assert "stopped by the scene itself: the gas had cooled to 1e-20" in result.output
    run = run_of(run_scene(CoolingScene(xi=0.5, size=0.5)))
    assert run["stop_reason"] == "round_off" and 100 < run["collisions_per_disc"] < 300
    assert 1e-21 < run["cooling"]["kT"] <= 1e-20
    assert run["cooling"]["shear"]["largest"] < 2 * HOMOGENEOUS  # no artefact of a gas at round-off
    assert run["events"] < 10 * run["pair_collisions"]  # nor the crossings of a crowd drifting together


def test_the_measures_come_from_the_gas_before_its_first_change_with_their_errors():
    def cooled(changes):
        scene = CoolingScene(n=400, packing=0.05, collisions_per_disc=60.0, frames=60)
        scene.changes = changes_of(changes(scene.expected_duration()), "changes.toml")
        return run_of(run_scene(scene))["cooling"]

    whole, changed = cooled(lambda t: []), cooled(lambda t: [{"at": 0.3 * t, "restitution": 0.5}])
    assert "measured_before" not in whole and changed["measured_before"]["what"] == "restitution"
    assert 3 <= changed["homogeneous_frames"] < whole["homogeneous_frames"] - 10
    for c in (whole, changed):
        assert 0 < c["cooling_rate_error"] < 0.2 and 0 < c["a2_error"]["discs"] < 0.05
