"""A saved state, loaded, continues bit for bit; a bad file is refused whole."""

import os
import re
import zipfile

import numpy as np
import pytest

import sim
from tests.helpers import gas

N = 400
RADIUS = 0.008


def state_of(simulation):
    return (
        simulation.positions,
        simulation.velocities,
        simulation.time,
        simulation.events,
        simulation.pair_collisions,
        simulation.wall_collisions,
        simulation.cell_crossings,
        simulation.stale_events,
        simulation.tc_elastic,
        simulation.sorts,
        simulation.collision_counts,
        simulation.kinetic_energy(),
        simulation.wall_impulse,
        simulation.virial,
        simulation.max_overlap,
    )


def assert_same(a, b):
    for x, y in zip(state_of(a), state_of(b), strict=True):
        assert np.array_equal(x, y)


@pytest.mark.parametrize(
    "settings",
    [
        {},  # elastic, default re-basing (none within this run)
        {"restitution": 0.9, "tc": 1e-3, "sort_interval": 700},  # inelastic, TC model at work, many re-basings
        {"restitution": 0.95, "wall_restitution": 0.5, "sort_interval": 1},  # re-based at every event
    ],
)
def test_a_loaded_state_continues_bit_for_bit(tmp_path, settings):
    masses = np.where(np.arange(N) % 2, 1.0, 4.0)
    whole = gas(N, RADIUS, seed=3, masses=masses, **settings)
    whole.run(collisions_per_disc=20)

    first = gas(N, RADIUS, seed=3, masses=masses, **settings)
    first.run(collisions_per_disc=10)
    first.save(tmp_path / "half.npz")
    resumed = sim.Simulation.load(tmp_path / "half.npz")
    assert_same(resumed, first)
    assert resumed.stop_reason == sim.StopReason.COLLISIONS
    resumed.run(collisions_per_disc=20)
    assert_same(resumed, whole)
    if settings.get("sort_interval"):
        assert first.sorts > 0 and resumed.sorts > first.sorts  # re-based before the save and after the load
    if settings.get("tc"):
        assert first.tc_elastic > 0 and resumed.tc_elastic > first.tc_elastic
    # The loaded simulation keeps the saved one's constants and settings.
    for name in ("radii", "masses", "species", "box", "restitution", "tc", "initial_kinetic_energy", "n"):
        assert np.array_equal(getattr(resumed, name), getattr(whole, name))


def test_a_loaded_state_goes_on_by_frames_as_the_original(tmp_path):
    original = gas(N, RADIUS, seed=5, sort_interval=300)
    original.run(until_time=0.05)
    original.save(tmp_path / "s.npz")
    copy = sim.Simulation.load(tmp_path / "s.npz")
    a = list(original.frames(0.01, until_time=0.1))
    b = list(copy.frames(0.01, until_time=0.1))
    assert len(a) == len(b) == 6
    for fa, fb in zip(a, b):
        assert fa.time == fb.time and np.array_equal(fa.positions, fb.positions)
        assert np.array_equal(fa.events.t, fb.events.t) and np.array_equal(fa.events.i, fb.events.i)


def test_the_file_holds_the_state_in_the_callers_order(tmp_path):
    simulation = gas(N, RADIUS, seed=1, masses=np.linspace(1, 2, N), restitution=0.8, tc=1e-4, species=np.arange(N) % 3)
    simulation.run(collisions_per_disc=3)
    simulation.save(tmp_path / "s.npz")
    with np.load(tmp_path / "s.npz") as data:
        assert np.array_equal(data["positions"], simulation.positions)
        assert np.array_equal(data["velocities"], simulation.velocities)
        assert np.array_equal(data["masses"], np.linspace(1, 2, N))
        assert np.array_equal(data["species"], np.arange(N) % 3)
        assert data["time"] == simulation.time and tuple(data["restitution"]) == (0.8, 0.8)
        assert float(data["tc"]) == 1e-4 and tuple(data["box"]) == (1.0, 1.0)
        counters = dict(zip(data["counter_names"].tolist(), data["counters"].tolist()))
        assert counters["pair"] == simulation.pair_collisions and counters["events"] == simulation.events
        assert int(data["version"]) == 3 and data["periodic"].tolist() == [False, False]
    assert sim.saving.species_names(tmp_path / "s.npz") == {}
    simulation.save(tmp_path / "named.npz", species_names={0: "light", 1: "heavy", 2: "tracer"})
    assert sim.saving.species_names(tmp_path / "named.npz") == {0: "light", 1: "heavy", 2: "tracer"}


def rewrite(source, target, **changes):
    """A copy of the state file `source` at `target` with some arrays changed."""
    with np.load(source) as data:
        arrays = {name: data[name] for name in data.files}
    arrays.update(changes)
    np.savez(target, **arrays)
    return target


@pytest.fixture(scope="module")
def saved(tmp_path_factory):
    simulation = gas(300, RADIUS, seed=2)
    simulation.run(collisions_per_disc=2)
    path = tmp_path_factory.mktemp("state") / "s.npz"
    simulation.save(path)
    with np.load(path) as data:
        return path, {name: data[name] for name in data.files}


def test_a_file_of_another_version_is_refused(saved, tmp_path):
    path, _ = saved
    with pytest.raises(ValueError, match="format version 4; this gasviz reads versions 1, 2, 3"):
        sim.Simulation.load(rewrite(path, tmp_path / "v4.npz", version=np.array(4)))


def test_a_file_of_version_2_loads_without_gravity_or_driven_walls_and_continues_bit_for_bit(saved, tmp_path):
    """Version 2 wrote the parameters' record before gravity and driven walls joined it."""
    from sim.state import PARAMS_2

    path, arrays = saved
    old = np.zeros(1, PARAMS_2)
    for name in PARAMS_2.names:
        old[name] = arrays["engine/params"][name]
    resumed = sim.Simulation.load(rewrite(path, tmp_path / "v2.npz", version=np.array(2), **{"engine/params": old}))
    assert resumed.gravity is None and resumed.wall_temperature == {} and resumed.floor_vibration is None
    straight = sim.Simulation.load(path)
    for s in (resumed, straight):
        s.run(collisions_per_disc=6)
    assert_same(resumed, straight)


def test_a_truncated_file_is_refused(saved, tmp_path):
    path, _ = saved
    data = path.read_bytes()
    for keep in (len(data) // 2, len(data) - 100, 10):
        cut = tmp_path / f"cut{keep}.npz"
        cut.write_bytes(data[:keep])
        with pytest.raises(ValueError, match="truncated or damaged"):
            sim.Simulation.load(cut)


def test_a_file_that_is_no_state_is_refused(tmp_path):
    np.savez(tmp_path / "other.npz", x=np.zeros(3))
    with pytest.raises(ValueError, match="is no gasviz simulation state"):
        sim.Simulation.load(tmp_path / "other.npz")
    with zipfile.ZipFile(tmp_path / "empty.npz", "w"):
        pass
    with pytest.raises(ValueError, match="no gasviz simulation state"):
        sim.Simulation.load(tmp_path / "empty.npz")


def inconsistent(arrays):
    """(what is changed, the message it must get)."""
    moved = arrays["positions"].copy()
    moved[7, 0] += 1e-12
    shuffled = arrays["engine/ident"].copy()
    shuffled[0] = shuffled[1]
    head = arrays["engine/head"].copy()
    first = np.flatnonzero(head >= 0)[0]
    head[first] = -1
    loop = arrays["engine/pair"].copy()
    k = arrays["engine/head"][first]
    loop["disc"]["next"][k] = k
    layout = arrays["engine/params"].astype([(name, "f8") for name in arrays["engine/params"].dtype.names])
    return [
        ({"positions": moved}, "positions disagrees with the engine's records"),
        ({"positions": arrays["positions"][:-1]}, "positions has shape"),
        ({"masses": arrays["masses"] * 2}, "masses disagrees"),
        ({"engine/ident": shuffled}, "not an ordering"),
        ({"engine/head": head}, "listed in no cell"),
        ({"engine/pair": loop}, "runs in a circle|listed in"),
        ({"engine/params": layout}, "another layout"),
        ({"counters": arrays["counters"] + 1}, "counters disagree"),
    ]


def params_with(arrays, **fields):
    params = arrays["engine/params"].copy()
    for name, value in fields.items():
        params[0][name] = value
    return {"engine/params": params}


@pytest.mark.parametrize(
    "fields, message",
    [
        ({"wall_kT": [0.0, 0.0, -1.0, 0.0]}, "engine/params: the walls' temperatures must be finite and not below 0"),
        ({"wall_kT": [np.nan, 0.0, 0.0, 0.0]}, "the walls' temperatures must be finite"),
        ({"gx": np.inf}, "engine/params: gravity must be finite"),
        ({"floor_amplitude": 0.01, "floor_omega": -2.0}, "floor_vibration's amplitude and angular frequency"),
        ({"floor_amplitude": 0.01, "floor_omega": 2.0}, "a vibrating floor needs gravity towards it"),
        ({"floor_phase": np.nan}, "the floor's phase must be finite"),
    ],
)
def test_a_state_whose_physics_simulation_would_refuse_is_refused_naming_it(saved, tmp_path, fields, message):
    """Gravity and the walls' settings have no readable copy to agree with: they are checked as
    Simulation checks them, so a damaged file cannot run a physics no one could ask for."""
    path, arrays = saved
    with pytest.raises(ValueError, match=re.escape(message)):
        sim.Simulation.load(rewrite(path, tmp_path / "bad.npz", **params_with(arrays, **fields)))


def test_inconsistent_arrays_are_refused_with_what_is_wrong(saved, tmp_path):
    path, arrays = saved
    for k, (changes, message) in enumerate(inconsistent(arrays)):
        with pytest.raises(ValueError, match=message):
            sim.Simulation.load(rewrite(path, tmp_path / f"bad{k}.npz", **changes))
    lacking = {name: value for name, value in arrays.items() if name != "engine/clock"}
    np.savez(tmp_path / "lacking.npz", **lacking)
    with pytest.raises(ValueError, match="lacks engine/clock"):
        sim.Simulation.load(tmp_path / "lacking.npz")


def test_save_replaces_a_file_whole_and_leaves_nothing_beside_it(saved, tmp_path):
    path, _ = saved
    target = tmp_path / "state.npz"
    target.write_bytes(b"older")
    simulation = sim.Simulation.load(path)
    simulation.save(target)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["state.npz"]
    mask = os.umask(0)
    os.umask(mask)
    assert oct(target.stat().st_mode & 0o777) == oct(0o666 & ~mask)  # as any file the user writes
    assert_same(sim.Simulation.load(target), simulation)
