"""Scenes from a file: `gasviz run SCENE.toml`, the examples, bad files, resumed states."""

import json
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from typer.testing import CliRunner

import sim
from gasviz.analysis import displaced
from gasviz.cli.commands import app
from gasviz.scenes import CraterScene, run_scene
from gasviz.scenes.checks import ParameterError
from gasviz.scenes.format import KEYS, key_rows
from gasviz.scenes.from_file import scene_class
from tests.test_recording import Recording

from .helpers import run_of

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
runner = CliRunner()


def gasviz(*args):
    result = runner.invoke(app, [str(a) for a in args])
    return result.exit_code, result.output


def run_file(tmp_path, text, *args, name="scene.toml"):
    path = tmp_path / name
    path.write_text(text)
    return gasviz("run", path, "--no-save", *args)


def summary_of(tmp_path, scene_file, *args):
    out = tmp_path / f"{Path(scene_file).stem}.json"
    code, output = gasviz("run", scene_file, "--summary", out, *args)
    assert code == 0, output
    return json.loads(out.read_text())


def test_the_crater_file_digs_the_crater_of_gasviz_crater(tmp_path):
    from_file = scene_class(EXAMPLES / "crater.toml")()
    built = CraterScene(seed=0)
    a = run_of(run_scene(from_file, final_state=tmp_path / "file.npz"))
    b = run_of(run_scene(built, final_state=tmp_path / "crater.npz"))
    assert a["pair_collisions"] == b["pair_collisions"] and a["simulated_time"] == b["simulated_time"]
    file_state, crater_state = sim.Simulation.load(tmp_path / "file.npz"), sim.Simulation.load(tmp_path / "crater.npz")
    assert np.array_equal(file_state.positions, crater_state.positions)
    bed = scene_class(EXAMPLES / "crater.toml")().build().positions[:2000]
    assert displaced(bed, file_state.positions[:2000], built.radius) == b["crater"]["size"] > 500


def test_groups_are_species_in_the_summary_and_the_recording(tmp_path):
    summary = summary_of(
        tmp_path, EXAMPLES / "two-temperatures.toml", "--until-time", "0.05", "--save", tmp_path / "two.rrd"
    )
    assert summary["scene"] == "two-temperatures" and run_of(summary)["stop_reason"] == "time"
    hot, cold = run_of(summary)["species"]["hot"], run_of(summary)["species"]["cold"]
    assert hot["discs"] == cold["discs"] == 400
    assert hot["end"]["temperature"] == hot["end"]["mean_kinetic_energy"] > 2 * cold["end"]["temperature"]
    assert hot["start"]["temperature"] == pytest.approx(4.0, rel=0.15)  # the file's kT = 4
    recording = Recording(tmp_path / "two.rrd")
    assert {"/energy/hot", "/energy/cold", "/speed/hot", "/speed/cold"} <= recording.entities
    classes = recording.static("/", "AnnotationContext:context")[0]
    assert {c["class_description"]["info"]["label"]: c["class_id"] for c in classes} == {"hot": 0, "cold": 1}


def test_two_gases_side_by_side_reach_one_temperature(tmp_path):
    run = run_of(summary_of(tmp_path, EXAMPLES / "two-temperatures.toml", "--no-save"))
    hot, cold = run["species"]["hot"]["end"]["temperature"], run["species"]["cold"]["end"]["temperature"]
    assert abs(hot - cold) < 0.1 * (hot + cold) / 2  # from 4 and 1 at the start
    assert run["energy"]["fraction"] == pytest.approx(1.0, abs=1e-12)


def test_the_brownian_example_and_its_plot(tmp_path):
    species = run_of(summary_of(tmp_path, EXAMPLES / "brownian.toml", "--until-time", "0.2", "--no-save"))["species"]
    assert species["tracer"]["discs"] == 1 and species["gas"]["discs"] == 3000
    assert set(species["tracer"]["end"]) == {"speed", "kinetic_energy"}  # one disc has no temperature
    done = subprocess.run(
        [sys.executable, EXAMPLES / "brownian.py", "--until", "1.0", "--out", tmp_path],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    rows = np.loadtxt(tmp_path / "brownian-msd.csv", delimiter=",", skiprows=1)
    lag, msd = rows[:, 0], rows[:, 1]
    assert msd[0] == 0 and np.all(np.diff(msd) > 0)
    # Ballistic at the first lag: 2 kT / M t^2 of a tracer of mass 100 at kT = 1 (within the noise of one run).
    assert 0.3 < msd[1] / (2 * 1.0 / 100 * lag[1] ** 2) < 3
    assert (tmp_path / "brownian-msd.png").stat().st_size > 10_000


def test_options_override_the_file(tmp_path):
    a = summary_of(tmp_path, EXAMPLES / "two-temperatures.toml", "--until-time", "0.02", "--no-save")
    b = summary_of(tmp_path, EXAMPLES / "two-temperatures.toml", "--until-time", "0.02", "--seed", "4", "--no-save")
    c = summary_of(tmp_path, EXAMPLES / "two-temperatures.toml", "--collisions-per-disc", "1", "--no-save")
    assert a["parameters"]["seed"] == 0 and b["parameters"]["seed"] == 4
    ra, rb, rc = run_of(a), run_of(b), run_of(c)
    assert ra["pair_collisions"] != rb["pair_collisions"] and ra["simulated_time"] == rb["simulated_time"] == 0.02
    assert rc["stop_reason"] == "collisions_per_disc" and rc["collisions_per_disc"] == pytest.approx(1.0, abs=0.01)
    assert c["parameters"]["until_time"] is None and a["parameters"]["until_time"] == 0.02  # replaced whole


GAS = """
[[group]]
name = "gas"
n = 200
radius = 0.01
temperature = 1.0

[stop]
until_time = 0.2
"""


def test_a_run_resumed_from_its_state_continues_bit_for_bit(tmp_path):
    (tmp_path / "gas.toml").write_text(
        GAS.replace("temperature = 1.0", "temperature = 1.0\nmass = 2.0")
        + "\n[physics]\nrestitution = 0.9\ntc = 1e-4\n"
    )
    code, output = gasviz(
        "run", tmp_path / "gas.toml", "--no-save", "--until-time", "0.1", "--final-state", tmp_path / "half.npz"
    )
    assert code == 0 and "half.npz" in output, output
    (tmp_path / "resume.toml").write_text('initial_state = "half.npz"\n[stop]\nuntil_time = 0.2\n')
    summary = summary_of(tmp_path, tmp_path / "resume.toml", "--no-save", "--final-state", tmp_path / "resumed.npz")
    assert run_of(summary)["species"]["gas"]["discs"] == 200  # the name saved with the state
    code, output = gasviz("run", tmp_path / "gas.toml", "--no-save", "--final-state", tmp_path / "whole.npz")
    assert code == 0, output
    whole, resumed = sim.Simulation.load(tmp_path / "whole.npz"), sim.Simulation.load(tmp_path / "resumed.npz")
    assert whole.time == resumed.time == 0.2 and whole.events == resumed.events
    assert np.array_equal(whole.positions, resumed.positions) and np.array_equal(whole.velocities, resumed.velocities)


BAD = [
    (GAS.replace("radius", "radus"), ["unknown key 'radus'", 'group "gas"']),
    (GAS.replace("0.01", '"big"'), ['group "gas"', 'radius = "big"', "must be a finite number"]),
    (GAS.replace("n = 200", "n = 2.5"), ["n = 2.5", "whole number"]),
    (
        GAS.replace("n = 200", "n = 100000"),
        ['group "gas"', "n = 100000", 'placement = "random" jams near 0.54', 'give placement = "lattice"'],
    ),
    (
        GAS.replace("n = 200", 'n = 100000\nplacement = "lattice"'),
        ['group "gas"', "n = 100000", 'do not fit with placement = "lattice"'],
    ),
    (GAS.replace("until_time = 0.2", "until_time = -1"), ["[stop]", "until_time = -1", "positive"]),
    (GAS.replace("[stop]\nuntil_time = 0.2", ""), ["[stop] is empty", "--until-time"]),
    (GAS + "\n[physics]\nrestitution = 1.5\n", ["[physics]", "restitution = 1.5", "from 0 to 1"]),
    (GAS + "\n[box]\nsize = [1.0]\n", ["[box]", "size = [1.0]", "2 finite numbers"]),
    (GAS + "\n[record]\ncolour = 'speed'\n", ["[record]", "unknown key 'colour'"]),
    ("speed = 3\n" + GAS, ["the top level", "unknown key 'speed'"]),
    (
        GAS + '\n[[group]]\nname = "pair"\nradius = 0.1\npositions = [[0.3, 0.3], [0.4, 0.3]]\n',
        ['group "pair"', "positions[0] and positions[1] overlap"],
    ),
    (
        GAS + '\n[[group]]\nname = "out"\nradius = 0.1\npositions = [[0.05, 0.5]]\n',
        ['group "out"', "positions[0] = [0.05, 0.5]", "outside the box"],
    ),
    (
        '[[group]]\nname = "a"\nradius = 0.1\npositions = [[0.5, 0.5]]\n[[group]]\nname = "b"\nradius = 0.1\n'
        "positions = [[0.6, 0.5]]\n[stop]\nuntil_time = 1\n",
        ['group "b"', "lies on a disc already there"],
    ),
    (GAS.replace("temperature = 1.0", "temperature = 1.0\nspeed = 2.0"), ["give one of velocity, speed, temperature"]),
    (GAS.replace("n = 200", "n = 200\nregion = [0, 0, 2, 1]"), ["region = [0.0, 0.0, 2.0, 1.0]", "in the box"]),
    (GAS + "\n[[group]]\nn = 3\nradius = 0.01\n", ['group "number 2"', "give it a name"]),
    (GAS.replace('name = "gas"', 'name = "gas"\nstate = 1'), ["unknown key 'state'"]),
    ("[[group]\nname = 1", ["is not valid TOML"]),
    (
        'initial_state = "nowhere.npz"\n[stop]\nuntil_time = 1\n',
        ['initial_state = "nowhere.npz"', "nowhere.npz does not exist"],
    ),
]


@pytest.mark.parametrize("text, said", BAD, ids=range(len(BAD)))
def test_a_bad_file_is_one_line_naming_the_file_the_key_and_the_value(tmp_path, text, said):
    code, output = run_file(tmp_path, text, name="bad.toml")
    assert code == 2, output
    lines = output.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in output, output
    assert "bad.toml" in lines[0], output
    for part in said:
        assert part in lines[0], output
    assert "lattice_positions" not in output and "random_positions" not in output  # the file's words, not Python's


def test_a_damaged_state_is_named_as_the_file_names_it(tmp_path):
    (tmp_path / "state.npz").write_bytes(b"not a state")
    code, output = run_file(tmp_path, 'initial_state = "state.npz"\n[stop]\nuntil_time = 1\n')
    assert code == 2 and 'initial_state = "state.npz": ' in output and "cannot be read as a state" in output


def test_an_inelastic_file_gets_the_tc_that_prevents_collapse_and_an_elastic_one_none(tmp_path):
    from gasviz.scenes.from_file import read
    from gasviz.scenes.gas import TC_FRACTION, collision_rate

    def tc(path, **given):
        return scene_class(path)(**given).effective["physics"]["tc"]

    assert read(EXAMPLES / "crater.toml")["physics"]["tc"] == 1e-6 == tc(EXAMPLES / "crater.toml")  # given
    assert tc(EXAMPLES / "brownian.toml") == 0.0  # elastic
    assert tc(EXAMPLES / "brownian.toml", restitution=0.9) > 0  # made inelastic: it gets one
    path = tmp_path / "untimed-crater.toml"
    path.write_text((EXAMPLES / "crater.toml").read_text().replace("tc = 1e-6", ""))
    # The projectile's mean free time in the box's mean density of discs (2 001 of them, mostly bed).
    radius = (2000 * 0.006307831305050401 + 0.031539156525252) / 2001
    assert tc(path) == pytest.approx(TC_FRACTION / collision_rate(2001, radius, 5.0))


def test_a_missing_file_is_one_line(tmp_path):
    code, output = gasviz("run", tmp_path / "none.toml", "--no-save")
    assert code == 2 and "none.toml" in output and "cannot be read" in output and len(output.strip().splitlines()) == 1


def test_every_key_is_documented_with_its_unit_and_default():
    text = (EXAMPLES.parent / "docs" / "scenes.md").read_text()
    for table in KEYS:
        for row in key_rows(table):
            assert row in text, row


def test_a_files_groups_and_physics_are_parameters_defaulting_to_the_file(tmp_path):
    cls = scene_class(EXAMPLES / "brownian.toml")
    names = {p.name: p for p in cls.PARAMETERS}
    assert {
        "tracer_radius",
        "tracer_mass",
        "tracer_temperature",
        "gas_n",
        "gas_radius",
        "gas_mass",
        "gas_temperature",
        "restitution",
        "wall_restitution",
        "tc",
    } <= set(names)
    assert "tracer_n" not in names  # its position fixes it: one disc
    assert (names["gas_n"].default, names["tracer_mass"].default, names["restitution"].default) == (3000, 100.0, 1.0)
    scene = cls(gas_n=500, tracer_mass=20.0, gas_temperature=2.0, restitution=0.8, until_time=0.05)
    run = run_of(run_scene(scene))
    assert run["species"]["gas"]["discs"] == 500 and run["discs"] == 501
    assert run["species"]["gas"]["start"]["temperature"] == pytest.approx(2.0, rel=0.1)
    assert run["energy"]["fraction"] < 1.0  # inelastic now, walls too (they follow the pairs where not given)
    assert scene.build().masses[0] == 20.0 and run["parameters"]["gas_n"] == 500
    with pytest.raises(ParameterError, match="gas_n must be a whole number"):
        cls(gas_n=0)


PERIODIC = """
[box]
periodic = [true, false]

[[group]]
name = "gas"
n = 300
radius = 0.01
temperature = 1.0

[stop]
until_time = 0.3
"""


def test_a_files_changes_are_made_as_it_runs_and_summarised_in_the_documented_shape(tmp_path):
    import jsonschema

    schema = json.loads((EXAMPLES.parent / "docs" / "summary.schema.json").read_text())
    (tmp_path / "changing.toml").write_text(
        PERIODIC + "\n[[change]]\nat = 0.1\nkick = {disc = 3, factor = 10}\n"
        "\n[[change]]\nat = 0.2\nwall_restitution = 0.5\n"
    )
    summary = summary_of(tmp_path, tmp_path / "changing.toml", "--no-save")
    jsonschema.validate(summary, schema)
    kick, wall = run_of(summary)["changes"]
    assert kick["what"] == "kick disc 3: speed" and kick["to"] == pytest.approx(10 * kick["from"], rel=1e-12)
    assert wall["from"] == 1.0 and wall["to"] == 0.5 and 0.2 <= wall["time"] < 0.3


def test_a_periodic_box_from_a_file_runs_without_side_walls_and_draws_its_seams(tmp_path):
    (tmp_path / "periodic.toml").write_text(PERIODIC)
    summary = summary_of(tmp_path, tmp_path / "periodic.toml", "--save", tmp_path / "p.rrd")
    state = tmp_path / "end.npz"
    code, output = gasviz("run", tmp_path / "periodic.toml", "--no-save", "--final-state", state)
    assert code == 0, output
    end = sim.Simulation.load(state)
    assert end.periodic == (True, False) and end.image_counts[:, 0].any() and not end.image_counts[:, 1].any()
    # The scene knows its box's kind before it runs (it loads that kind's kernels), from its file or its state.
    assert scene_class(tmp_path / "periodic.toml")().periodic == (True, False)
    (tmp_path / "resume.toml").write_text(f'initial_state = "{state}"\n\n[stop]\nuntil_time = 0.4\n')
    assert scene_class(tmp_path / "resume.toml")().periodic == (True, False)
    assert run_of(summary)["wall_collisions"] > 0  # the walls at y = 0 and 1, only
    colours = Recording(tmp_path / "p.rrd").static("/box/walls", "LineStrips2D:colors")
    assert len(colours) == 4 and len(set(colours)) == 2  # two seams, dim; two walls
    (tmp_path / "bad.toml").write_text(PERIODIC.replace("[true, false]", "[true]"))
    code, output = gasviz("run", tmp_path / "bad.toml", "--no-save")
    assert code == 2 and "periodic = [true]: must be true, false, or [x, y]" in output


@pytest.mark.parametrize(
    "walls, kinds",
    [
        ("", {"thermal": False, "vibrating": False}),
        ("[walls]\nleft = { temperature = 2.0 }\n", {"thermal": True, "vibrating": False}),
        (
            "[physics]\ngravity = [0.0, -1.0]\n\n"
            "[walls]\nbottom = { vibration = { amplitude = 0.01, frequency = 2.0 } }\n",
            {"gravity": True, "thermal": False, "vibrating": True},
        ),
        ("[physics]\ngravity = [0.0, -1.0]\n", {"gravity": True, "thermal": False, "vibrating": False}),
    ],
)
def test_a_file_loads_the_kernels_of_its_physics_and_leaves_the_energy_plot_open_where_it_may_rise(
    tmp_path, walls, kinds
):
    """Walls that put energy in, and gravity (discs gain kinetic energy as they fall), take the gas above
    its starting energy: its plot is not capped there."""
    from gasviz.recording.layout import plot_views
    from gasviz.recording.record import Part

    (tmp_path / "s.toml").write_text(
        '[box]\nsize = [1.0, 1.0]\n\n[[group]]\nname = "gas"\nn = 50\nradius = 0.01\ntemperature = 1.0\n\n'
        f"{walls}\n[stop]\nuntil_time = 1.0\n"
    )
    scene = scene_class(tmp_path / "s.toml")()
    assert {key: scene.kernels()[key] for key in kinds} == kinds
    part = Part("", scene, SimpleNamespace(simulation=scene.build()), None, False, False)
    energy = plot_views(part, scene)[0]
    assert ("ScalarAxis" not in energy.properties) == any(kinds.values())
