"""Changes to a running simulation (Simulation.set_velocities, set_restitution,
set_tc): after each, the run goes on as a fresh Simulation built from the
changed state would, and the energy bookkeeping follows the change."""

import math

import numpy as np
import pytest

import sim

from .helpers import gas

N, RADIUS = 2000, 0.006  # packing 0.23
FURTHER = 10_000  # events after the change


def fresh_copy(s, velocities=None, **changed):
    """A new Simulation from s's state now (its clock at 0), with `velocities` and `changed` settings."""
    xi, xi_wall = s.restitution
    settings = dict(restitution=xi, wall_restitution=xi_wall, tc=s.tc, periodic=s.periodic)
    settings.update(changed)
    return sim.Simulation(
        s.positions,
        s.velocities if velocities is None else velocities,
        s.radii,
        s.masses,
        box=s.box,
        species=s.species,
        **settings,
    )


def assert_same_run(changed, **fresh_settings):
    """Run the changed simulation about FURTHER events on, and a fresh one from its state as long
    (to a time between events, found by a third): the same collisions, the same discs where they were
    (to the round-off of the two clocks' different origins)."""
    fresh, probe = fresh_copy(changed, **fresh_settings), fresh_copy(changed, **fresh_settings)
    probe.run(max_events=FURTHER)
    span = 0.999 * probe.time
    start, pairs, walls = changed.time, changed.pair_collisions, changed.wall_collisions
    changed.run(until_time=start + span)
    fresh.run(until_time=span)
    assert fresh.pair_collisions == changed.pair_collisions - pairs > 1000
    assert fresh.wall_collisions == changed.wall_collisions - walls
    assert np.allclose(fresh.positions, changed.positions, rtol=0, atol=1e-9)
    assert np.allclose(fresh.velocities, changed.velocities, rtol=0, atol=1e-8)


@pytest.mark.parametrize("periodic", [False, True])
def test_heating_the_whole_gas_mid_run_goes_on_as_a_fresh_start_and_sets_the_energy(periodic):
    s = gas(N, RADIUS, seed=3, periodic=periodic)
    s.run(collisions_per_disc=5)
    before = s.kinetic_energy()
    s.set_velocities(2.0 * s.velocities)
    assert s.kinetic_energy() == pytest.approx(4.0 * before, rel=1e-14)
    assert s._st.clock[0]["kinetic_energy"] == s.kinetic_energy()  # what energy_fraction stops read
    assert_same_run(s)
    assert s.kinetic_energy() == pytest.approx(4.0 * before, rel=1e-12)  # elastic: kept since


def test_kicking_some_discs_goes_on_as_a_fresh_start():
    s = gas(N, RADIUS, seed=4)
    s.run(collisions_per_disc=3)
    rng = np.random.default_rng(0)
    kicked = rng.choice(N, 50, replace=False)
    velocities = s.velocities
    velocities[kicked] = rng.normal(size=(50, 2)) * 5.0  # faster than their neighbours: collisions change
    before = s.collision_counts[kicked]
    s.set_velocities(velocities[kicked], discs=kicked)
    assert np.array_equal(s.velocities, velocities)
    assert np.array_equal(s.collision_counts[kicked], before + 1)
    assert_same_run(s)


def test_stopping_every_disc_ends_the_run_and_restarting_them_goes_on():
    s = gas(500, 0.01, seed=5)
    s.run(collisions_per_disc=2)
    moving = s.velocities
    s.set_velocities(np.zeros((s.n, 2)))
    t = s.time
    assert s.run(until_time=t + 1.0) == sim.StopReason.NO_EVENTS and s.kinetic_energy() == 0.0
    s.set_velocities(moving)
    assert s.run(collisions_per_disc=4) == sim.StopReason.COLLISIONS
    assert s.max_overlap < 1e-9


def test_a_new_restitution_and_tc_act_from_now_on():
    s = gas(N, RADIUS, seed=6)
    s.run(collisions_per_disc=3)
    s.set_restitution(0.8)
    assert s.restitution == (0.8, 1.0)  # the walls keep theirs
    s.set_tc(1e-7)
    assert s.tc == 1e-7
    assert_same_run(s)
    assert s.kinetic_energy() < s.initial_kinetic_energy * 0.99
    s.set_restitution(0.9, wall=0.5)
    assert s.restitution == (0.9, 0.5) and s._st.params[0]["xi_wall"] == 0.5


def test_a_changed_run_saved_continues_bit_for_bit(tmp_path):
    s = gas(800, 0.01, seed=7, periodic=True)
    s.run(collisions_per_disc=2)
    s.set_velocities(0.5 * s.velocities[:10], discs=np.arange(10))
    s.set_restitution(0.95)
    s.save(tmp_path / "changed.npz")
    loaded = sim.Simulation.load(tmp_path / "changed.npz")
    for simulation in (s, loaded):
        simulation.run(max_events=20_000)
    assert np.array_equal(s.positions, loaded.positions) and np.array_equal(s.velocities, loaded.velocities)
    assert s.restitution == loaded.restitution == (0.95, 1.0)


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda s: s.set_velocities(np.zeros((3, 2))), "velocities has 3 rows for 100 disc"),
        (lambda s: s.set_velocities(np.zeros((2, 2)), discs=[1, 1]), "more than once"),
        (lambda s: s.set_velocities(np.zeros((1, 2)), discs=[100]), "disc.s. 100 are not discs"),
        (lambda s: s.set_velocities([[math.nan, 0.0]], discs=[0]), "velocities must be finite"),
        (lambda s: s.set_restitution(1.5), "restitution must be between 0 and 1"),
        (lambda s: s.set_restitution(0.5, wall=-1), "wall restitution must be between 0 and 1"),
        (lambda s: s.set_tc(-1.0), "tc must be non-negative"),
    ],
)
def test_bad_changes_are_refused_and_leave_the_run_as_it_was(call, message):
    s = gas(100, 0.01, seed=8)
    s.run(collisions_per_disc=1)
    velocities, restitution, tc = s.velocities, s.restitution, s.tc
    with pytest.raises(ValueError, match=message):
        call(s)
    assert np.array_equal(s.velocities, velocities) and s.restitution == restitution and s.tc == tc


def test_added_discs_join_the_run_as_in_a_fresh_start_and_one_that_overlaps_is_named():
    s = gas(N, RADIUS, seed=9)
    s.run(collisions_per_disc=3)
    free = sim.random_positions(20, RADIUS, seed=1, avoid=(s.positions, s.radii))
    s.add_discs(free, np.full((20, 2), 3.0), RADIUS, 4.0, species=1)
    assert s.n == N + 20 and np.array_equal(s.positions[N:], free) and (s.species[N:] == 1).all()
    assert s.masses[N:].tolist() == [4.0] * 20
    assert_same_run(s)
    with pytest.raises(ValueError, match=rf"new discs \(numbered from {N + 20}\).*overlap"):
        s.add_discs(s.positions[:1] + 1e-3, [[0.0, 0.0]], RADIUS, 1.0)
    with pytest.raises(ValueError, match=rf"disc\(s\) {N + 20} .*reach outside the box"):
        s.add_discs([[0.001, 0.5]], [[0.0, 0.0]], RADIUS, 1.0)
    assert s.n == N + 20


@pytest.mark.parametrize("periodic", [False, True])
def test_removed_discs_leave_the_others_running_as_in_a_fresh_start(periodic):
    s = gas(N, RADIUS, seed=10, periodic=periodic, tc=1e-9)
    s.run(collisions_per_disc=3)
    positions, counts = s.positions, s.collision_counts
    gone = np.arange(0, N, 7)
    s.remove_discs(gone)
    keep = np.setdiff1d(np.arange(N), gone)
    assert s.n == len(keep) and np.array_equal(s.positions, positions[keep])
    assert np.array_equal(s.collision_counts, counts[keep])
    assert_same_run(s)
    with pytest.raises(ValueError, match="no disc"):
        s.remove_discs(np.arange(s.n))


# ---- changes made by a scene as it runs ([[change]] tables, --changes) ----


def run_with_changes(tmp_path, changes, *options):
    """`gasviz <options> --changes FILE` with `changes` (TOML) in the file, recorded: (its output, its
    summary's first run, the recording)."""
    import json

    from typer.testing import CliRunner

    from gasviz.cli.commands import app
    from tests.test_recording import Recording

    (tmp_path / "changes.toml").write_text(changes)
    summary = tmp_path / "s.json"
    result = CliRunner().invoke(
        app,
        [
            *options,
            "--changes",
            str(tmp_path / "changes.toml"),
            "--save",
            str(tmp_path / "r.rrd"),
            "--summary",
            str(summary),
        ],
    )
    assert result.exit_code == 0, result.output
    return result.output, json.loads(summary.read_text())["runs"][0], Recording(tmp_path / "r.rrd")


CHANGES = """
[[change]]
at = 0.1
restitution = 0.8

[[change]]
at = 0.05
heat = {factor = 4}
"""


def test_a_changes_file_heats_then_cools_the_gas_at_its_frames(tmp_path):
    import json

    _, run, rec = run_with_changes(
        tmp_path, CHANGES, "equilibrium", "--n", "1000", "--radius", "0.006", "--collisions-per-disc", "15"
    )
    summary = tmp_path / "s.json"
    heat, restitution = run["changes"]  # in order of their times
    fps = json.loads(summary.read_text())["parameters"]["fps"]
    assert 0.05 <= heat["time"] < 0.05 + 1.0 / fps and heat["to"] == pytest.approx(4 * heat["from"], rel=1e-12)
    assert heat["from"] == pytest.approx(run["energy"]["initial"], rel=1e-12)  # elastic until then
    assert restitution == {**restitution, "what": "restitution", "from": 1.0, "to": 0.8}
    assert run["energy"]["final"] < 4 * run["energy"]["initial"]  # inelastic since
    # The recording explains itself: a log line and an energy marker per change, the restitution's step.
    log = [text for _, (text,) in rec.rows("/changes", "TextLog:text")]
    assert len(log) == 2 and "heat every disc" in log[0] and "restitution 1 -> 0.8" in log[1]
    markers = [value for _, (value,) in rec.rows("/energy/changes", "Scalars:scalars")]
    assert markers == pytest.approx([heat["to"], heat["to"]], rel=1e-3)  # after the heat; the restitution's
    steps = [value for _, (value,) in rec.rows("/parameters/restitution", "Scalars:scalars")]
    assert steps == [1.0, 1.0, 0.8, 0.8]


@pytest.mark.parametrize(
    "text, message",
    [
        ("[[change]]\nat = 0.1\n", "change number 1: give one of restitution"),
        ("[[change]]\nrestitution = 0.5\n", "change number 1: give its time, at"),
        ('[[change]]\nat = 0.1\nheat = {factor = 2, group = "nobody"}\n', "the groups are 'discs'"),
        ("[[change]]\nat = 0.1\nkick = {disc = 5000, factor = 2}\n", "numbered from 0 to 999"),
        ("[[change]]\nat = 0.1\nheat = {}\n", "heat = {}: give factor"),
        ("[[change]]\nat = 0.1\ntc = -1\n", "tc = -1: must be 0 or more"),
        ("[[change]]\nat = 0.1\nrestitution = 0.5\ntc = 1e-6\n", "not restitution and tc"),
        ("[box]\nsize = [1, 1]\n", "holds [[change]] tables alone, not box"),
        ('[[change]]\nat = 0.1\nremove = {discs = [3], group = "discs"}\n', "give discs or group (one of them)"),
        ("[[change]]\nat = 0.1\nremove = {discs = [3, 3]}\n", "lists a disc more than once"),
        (
            "[[change]]\nat = 0.1\nremove = {discs = [999]}\n[[change]]\nat = 0.2\nkick = {disc = 999, factor = 2}\n",
            "change number 2: kick's disc = 999: the discs are numbered from 0 to 998 by then",
        ),
        ('[[change]]\nat = 0.1\nadd = {name = "hot", radius = 0.01}\n', "change number 1: add: give n (or positions)"),
        (
            '[[change]]\nat = 0.1\nadd = {name = "hot", n = 5, radius = 0.01}\n[[change]]\nat = 0.2\n'
            'heat = {factor = 2, group = "hoot"}\n',
            "the groups are 'discs', 'hot'",
        ),
        (
            '[[change]]\nat = 0.01\nadd = {name = "big", positions = [[0.5, 0.5]], radius = 0.3}\n',
            "change number 1: add: positions[0] = [0.5, 0.5] lies on a disc already there",
        ),
    ],
)
def test_a_bad_change_is_one_line_naming_the_change_and_key(tmp_path, text, message):
    from typer.testing import CliRunner

    from gasviz.cli.commands import app

    (tmp_path / "bad.toml").write_text(text)
    result = CliRunner().invoke(
        app, ["equilibrium", "--n", "1000", "--radius", "0.006", "--changes", str(tmp_path / "bad.toml"), "--no-save"]
    )
    assert result.exit_code == 2 and message in result.output, result.output
    assert "Traceback" not in result.output and len(result.output.strip().splitlines()) == 1


def test_a_session_file_replays_a_built_in_scene_with_its_changes_bit_for_bit(tmp_path):
    from typer.testing import CliRunner

    from gasviz.cli.commands import app

    (tmp_path / "changes.toml").write_text(CHANGES)
    (tmp_path / "session.toml").write_text(
        'scene = "equilibrium"\n\n[parameters]\nn = 1000\nradius = 0.006\n'
        "collisions_per_disc = 15\nseed = 4\n" + CHANGES
    )
    runner = CliRunner()
    first = runner.invoke(
        app,
        [
            "equilibrium",
            "--n",
            "1000",
            "--radius",
            "0.006",
            "--collisions-per-disc",
            "15",
            "--seed",
            "4",
            "--changes",
            str(tmp_path / "changes.toml"),
            "--no-save",
            "--final-state",
            str(tmp_path / "first.npz"),
        ],
    )
    again = runner.invoke(
        app, ["run", str(tmp_path / "session.toml"), "--no-save", "--final-state", str(tmp_path / "again.npz")]
    )
    assert first.exit_code == 0 and again.exit_code == 0, first.output + again.output
    a, b = (sim.Simulation.load(tmp_path / f"{name}.npz") for name in ("first", "again"))
    assert np.array_equal(a.positions, b.positions) and np.array_equal(a.velocities, b.velocities)
    assert a.restitution == b.restitution == (0.8, 1.0) and a.pair_collisions == b.pair_collisions
    (tmp_path / "bad.toml").write_text('scene = "equilibrium"\n\n[parameters]\nradios = 0.006\n')
    bad = runner.invoke(app, ["run", str(tmp_path / "bad.toml"), "--no-save"])
    assert bad.exit_code == 2 and "unknown key 'radios'; equilibrium's are" in bad.output


def test_a_second_projectile_falls_where_it_was_added_and_is_followed(tmp_path):
    from gasviz.scenes.crater import CraterScene

    scene = CraterScene(n=800)
    radius = scene.radius * scene.radius_ratio
    _, run, rec = run_with_changes(
        tmp_path,
        f'[[change]]\nat = 0.1\nadd = {{name = "projectile", positions = [[0.3, 0.74]], radius = '
        f"{radius!r}, mass = 25, velocity = [0, -5]}}\n",
        "crater",
        "--n",
        "800",
    )
    (added,) = run["changes"]
    assert added == {**added, "what": "add projectile: discs", "from": 801, "to": 802, "discs": [801]}
    assert run["discs"] == 802 and run["species"]["projectile"]["discs"] == 2
    change_frame = int(round(added["time"] * scene.fps))
    path = rec.rows("/box/projectile_2/path", "LineStrips2D:strips")
    first_frame, (strip,) = path[0]
    # Followed from the frame after the change: straight down, through the empty space above the bed.
    assert first_frame == change_frame + 1
    assert strip[0][0] == pytest.approx(0.3, abs=1e-6)
    assert 0.74 - 5.0 / scene.fps - 1e-6 <= strip[0][1] <= 0.74
    # The discs drawn at that frame are the 802 there are, with the new one's radius and species.
    looks = dict(rec.rows("/box/discs", "Points2D:radii"))
    assert len(looks[0]) == 801 and len(looks[first_frame]) == 802
    assert looks[first_frame][-1] == pytest.approx(radius)
    species = dict(rec.rows("/box/discs", "Points2D:class_ids"))
    assert species[first_frame][-2:] == [1, 1]


def test_discs_removed_and_added_mid_run_change_the_gas_drawn_and_counted(tmp_path):
    output, run, rec = run_with_changes(
        tmp_path,
        "[[change]]\nat = 0.02\nremove = {discs = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]}\n"
        '[[change]]\nat = 0.04\nadd = {name = "hot", n = 20, radius = 0.006, temperature = 4.0}\n',
        "equilibrium",
        "--n",
        "1000",
        "--radius",
        "0.006",
        "--collisions-per-disc",
        "10",
    )
    removed, added = run["changes"]
    assert (removed["from"], removed["to"], removed["discs"]) == (1000, 990, list(range(10)))
    assert (added["from"], added["to"], added["discs"]) == (990, 1010, list(range(990, 1010)))
    assert run["species"]["discs"]["discs"] == 990 and run["species"]["hot"]["discs"] == 20
    assert "start" in run["species"]["hot"] and not run["species"]["hot"]["start"]  # it was not there
    assert "hot: 20 discs added as it ran" in output
    sizes = {frame: len(positions) for frame, positions in rec.rows("/box/discs", "Points2D:positions")}
    assert {sizes[min(sizes)], sizes[max(sizes)]} == {1000, 1010} and 990 in sizes.values()
    species = dict(rec.rows("/box/discs", "Points2D:class_ids"))
    assert sorted(set(species[max(species)])) == [0, 1]  # the new group is a species of its own


# ---- every built-in scene takes every change it allows, from a file and live ----

# Each scene small enough to run in a second or so.
SMALL = {
    "equilibrium": dict(n=300, radius=0.01, collisions_per_disc=8.0, frames=16),
    "mixture": dict(n=300, radius=0.01, collisions_per_disc=8.0, frames=16),
    "dissipation": dict(n=300, radius=0.01, collisions_per_disc=8.0, frames=16, xis=(0.8,)),
    "crater": dict(n=300, until_time=0.2, fps=100.0),
    "cooling": dict(n=200, collisions_per_disc=40.0, frames=20),
    "atmosphere": dict(n=150, width=20.0, until_time=30.0, settle=5.0, fps=1.0),
    "brazil-nut": dict(n=200, until_time=4.0, fps=5.0),
}


def every_change(scene):
    """Each change `scene` takes, in order, as (kind, value) the way a [[change]] table writes them: the
    settings, a heat, a kick, one disc added where there is room, and a disc removed where it may be;
    and the discs it starts with."""
    start = scene.parts()[0][1].build()
    radius = 0.5 * float(np.min(start.radii))
    kinds = [
        ("restitution", 0.7),
        ("wall_restitution", 0.9),
        ("tc", 1e-5),
        ("heat", {"factor": 2.0}),
        ("kick", {"disc": 0, "factor": 2.0}),
        ("add", {"name": "extra", "n": 1, "radius": radius, "speed": 0.5}),
    ]
    return kinds + ([] if scene.no_removal else [("remove", {"discs": [2]})]), start.n


@pytest.mark.parametrize("name", list(SMALL))
def test_every_scene_takes_every_change_it_allows_from_a_file(name):
    from gasviz.scenes import SCENES, run_scene
    from gasviz.scenes.changes import changes_of, check

    scene = SCENES[name](**SMALL[name])
    kinds, discs = every_change(scene)
    span = scene.parts()[0][1].expected_duration()
    tables = [{"at": span * (k + 1) / (len(kinds) + 2), kind: value} for k, (kind, value) in enumerate(kinds)]
    scene.changes = changes_of(tables, "changes.toml")
    check(scene.changes, scene)
    for run in run_scene(scene)["runs"]:
        made = run["changes"]
        assert len(made) == len(kinds) and "changes_not_made" not in run, (run["name"], made)
        assert [entry["time"] for entry in made] == sorted(entry["time"] for entry in made)
        heat = made[3]
        assert heat["to"] == pytest.approx(2.0 * heat["from"], rel=1e-9)
        assert made[5]["to"] == made[5]["from"] + 1  # the disc added
        assert run["discs"] == discs + 1 - (0 if scene.no_removal else 1)


def test_a_change_due_after_the_run_ends_is_said_and_listed_not_made(tmp_path):
    output, run, _ = run_with_changes(
        tmp_path,
        "[[change]]\nat = 0.05\nheat = {factor = 2}\n\n[[change]]\nat = 1000\nrestitution = 0.5\n",
        "crater",
        "--n",
        "300",
    )
    (made,) = run["changes"]
    (late,) = run["changes_not_made"]
    assert late == {
        "at": 1000.0,
        "restitution": 0.5,
        "why": f"the run ended at t = {run['simulated_time']:.6g}, before its time",
    }
    assert f"  change at t = {made['time']:.6g}: heat every disc: kinetic energy" in output
    assert f"Warning: change not made: restitution = 0.5 (due at t = 1000): {late['why']}" in output
