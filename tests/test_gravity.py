"""Gravity and driven walls in the engine: flights on parabolas against their
closed forms, energy kept with gravity, a poured bed settling without stalling,
a thermal wall's outgoing velocities, a vibrating floor never passed through,
and runs saved and resumed bit for bit."""

import subprocess
import sys

import numpy as np
import pytest
from scipy import stats

import sim
from sim.state import WALL_BOTTOM, WALL_RIGHT

G = 1.0


def wall_events(simulation, until, dt=0.01):
    """(times, walls, contact points, velocities of the frame after) of every wall collision until `until`."""
    times, walls, points = [], [], []
    for frame in simulation.frames(dt, until_time=until):
        wall = frame.events.kind == sim.Events.WALL
        times += list(frame.events.t[wall])
        walls += list(frame.events.j[wall])
        points += list(frame.events.point[wall])
    return np.array(times), np.array(walls), np.array(points)


def test_a_dropped_disc_bounces_at_the_closed_forms_times_and_heights():
    """Dropped from rest at height h above contact, a disc first lands at sqrt(2 h / g) with speed
    sqrt(2 g h); each bounce with restitution xi multiplies the speed by xi, so the k-th flight lasts
    2 xi^k v / g and rises to xi^(2k) h."""
    r, h, xi = 0.01, 0.78, 0.9
    drop = sim.Simulation([[0.5, r + h]], [[0.0, 0.0]], r, 1.0, gravity=(0.0, -G), wall_restitution=xi)
    times, walls, points = wall_events(drop, until=12.0)
    v = np.sqrt(2 * G * h)
    expected = np.sqrt(2 * h / G) + np.concatenate([[0.0], np.cumsum(2 * v * xi ** np.arange(1, 20) / G)])
    k = len(times)
    assert k >= 5 and (walls == WALL_BOTTOM).all()
    assert times == pytest.approx(expected[:k], rel=1e-12)
    assert points[:, 1] == pytest.approx(0.0, abs=1e-15)
    # Height reached after the k-th bounce, read from the energy it carries.
    apex = r + xi ** (2 * k) * h
    assert drop.kinetic_energy() + drop.potential_energy() == pytest.approx(G * apex, rel=1e-12)


def test_a_disc_on_a_tilted_parabola_meets_the_wall_its_closed_form_meets():
    """Gravity (0.3, -1) from rest at (0.5, 0.9): y = 0.9 - t^2 / 2 reaches the floor (y = r) at
    t = 1.334, before x = 0.5 + 0.15 t^2 would reach the right wall (x = 1 - r) at t = 1.807; the
    floor is met, at that time."""
    r = 0.01
    gx, gy = 0.3, -1.0
    x0, y0 = 0.5, 0.9
    disc = sim.Simulation([[x0, y0]], [[0.0, 0.0]], r, 1.0, gravity=(gx, gy), box=(1.0, 3.0))
    times, walls, _ = wall_events(disc, until=1.5)
    t_floor = np.sqrt(2 * (y0 - r) / -gy)
    t_right = np.sqrt(2 * (1.0 - r - x0) / gx)
    assert walls[0] == (WALL_BOTTOM if t_floor < t_right else WALL_RIGHT)
    assert times[0] == pytest.approx(min(t_floor, t_right), rel=1e-12)
    # Between events the position follows the parabola.
    disc = sim.Simulation([[x0, y0]], [[0.2, 0.1]], r, 1.0, gravity=(gx, gy), box=(1.0, 3.0))
    disc.run(until_time=0.5)
    t = 0.5
    assert disc.positions[0] == pytest.approx([x0 + 0.2 * t + gx * t * t / 2, y0 + 0.1 * t + gy * t * t / 2], rel=1e-14)
    assert disc.velocities[0] == pytest.approx([0.2 + gx * t, 0.1 + gy * t], rel=1e-14)


def gas(n=1000, radius=0.006, seed=1, **kwargs):
    rng = np.random.default_rng(seed)
    return sim.Simulation(
        sim.random_positions(n, radius, seed=seed + 1), rng.normal(size=(n, 2)), radius, 1.0, **kwargs
    )


@pytest.mark.parametrize("gravity", [(0.0, -2.0), (0.7, -1.3)])
def test_with_gravity_an_elastic_gas_keeps_its_energy_to_round_off(gravity):
    """Kinetic plus potential energy over 10^6 pair collisions, to 1e-12 relative; the engine's running
    energy agrees, and no pair is ever found overlapping beyond round-off. (A periodic box in gravity
    keeps its energy too: test_atmosphere's elastic gases hold the floor's temperature.)"""
    g = gas(gravity=gravity, sort_interval=20_000)
    e0 = g.kinetic_energy() + g.potential_energy()
    g.run(collisions_per_disc=2000)
    e1 = g.kinetic_energy() + g.potential_energy()
    assert g.pair_collisions == 10**6 and g.sorts > 10
    assert abs(e1 / e0 - 1) < 1e-12
    assert float(g._st.clock[0]["kinetic_energy"]) == pytest.approx(e1, rel=1e-12)
    assert g.max_overlap < 1e-10
    # The gas fell: its centre of mass lies below the box's middle along the gravity.
    assert (g.positions.mean(axis=0) - 0.5) @ np.array(gravity) > 0


def test_gravity_zero_is_the_weightless_run_bit_for_bit():
    a, b = gas(n=400, restitution=0.9), gas(n=400, restitution=0.9, gravity=(0.0, 0.0))
    for s in (a, b):
        s.run(collisions_per_disc=20)
    assert b.gravity is None
    assert np.array_equal(a.positions, b.positions) and np.array_equal(a.velocities, b.velocities)


def test_a_poured_bed_settles_under_the_tc_model_without_stalling_or_overlapping():
    """Discs dropped into a box with restitution 0.8 come to rest on the floor: the run goes on past
    the collapse (no stall), no pair overlaps, and the kinetic energy falls below a thousandth of the
    potential energy given up."""
    n, r = 400, 0.01
    rng = np.random.default_rng(3)
    positions = sim.random_positions(n, r, seed=3)
    bed = sim.Simulation(positions, 0.1 * rng.normal(size=(n, 2)), r, 1.0, gravity=(0.0, -G), restitution=0.8, tc=1e-3)
    pe0 = bed.potential_energy()
    bed.run(until_time=4.0)
    assert bed.stop_reason == sim.StopReason.TIME and bed.time == 4.0
    assert bed.max_overlap < 1e-9
    assert (bed.positions[:, 1] >= r * (1 - 1e-12)).all()
    assert bed.kinetic_energy() < 1e-3 * (pe0 - bed.potential_energy())
    # Resting: the bed's height is that of discs packed in layers on the floor (400 discs of
    # diameter 0.02 make 8 rows of 50 at most packing; a random pour stacks a little higher).
    assert bed.positions[:, 1].max() < 0.25


def test_a_thermal_wall_sends_a_disc_off_with_the_flux_weighted_maxwell_law():
    """A disc in gravity between a thermal floor at kT = 0.5 and plain walls: the velocity it leaves the
    floor with, over 3000 visits, has a Rayleigh normal component of scale sqrt(kT / m) and a normal
    tangential one (Kolmogorov-Smirnov); the walls' draws are keyed on the seed."""
    kT, m = 0.5, 2.0

    def leaving_velocities(seed):
        disc = sim.Simulation(
            [[0.5, 0.5]],
            [[0.3, -0.4]],
            0.01,
            m,
            gravity=(0.0, -1.0),
            wall_temperature={"bottom": kT},
            seed=seed,
            cell_size=1.0,
        )
        out = []
        while len(out) < 3000:
            before = disc.wall_collisions
            disc.run(max_events=1)
            if disc.wall_collisions > before and disc.positions[0, 1] < 0.011:
                out.append(disc.velocities[0])
        return np.array(out)

    v = leaving_velocities(seed=7)
    scale = np.sqrt(kT / m)
    assert stats.kstest(v[:, 1], stats.rayleigh(scale=scale).cdf).pvalue > 1e-3
    assert stats.kstest(v[:, 0], stats.norm(scale=scale).cdf).pvalue > 1e-3
    assert np.array_equal(v, leaving_velocities(seed=7)) and not np.array_equal(v[:10], leaving_velocities(8)[:10])


def vibrated_bed(n=150, amplitude=0.01, omega=30.0, seed=3, **kwargs):
    positions = sim.random_positions(2 * n, 0.01, seed=seed)
    positions = positions[positions[:, 1] > 0.02][:n]
    return sim.Simulation(
        positions,
        np.zeros((n, 2)),
        0.01,
        1.0,
        gravity=(0.0, -G),
        restitution=0.9,
        tc=1e-4,
        floor_vibration=(amplitude, omega),
        **kwargs,
    )


def test_discs_meet_a_vibrating_floor_where_it_is_and_never_pass_it():
    """Over a bed on a floor at y = A sin(w t) (A w^2 / g = 9), every floor collision's contact point
    is where the floor is at that time, and at every frame no disc reaches below it."""
    amplitude, omega = 0.01, 30.0
    bed = vibrated_bed(amplitude=amplitude, omega=omega)
    floor = []
    lowest = np.inf
    for frame in bed.frames(0.002, until_time=10.0):
        events = frame.events
        on_floor = (events.kind == sim.Events.WALL) & (events.j == WALL_BOTTOM)
        floor.append(events.point[on_floor, 1] - amplitude * np.sin(omega * events.t[on_floor]))
        lowest = min(lowest, (frame.positions[:, 1] - 0.01 - amplitude * np.sin(omega * frame.time)).min())
    floor = np.concatenate(floor)
    assert len(floor) > 1000
    assert np.abs(floor).max() < 1e-12
    assert lowest > -1e-10
    assert bed.max_overlap < 1e-9
    # The floor puts energy in: the bed is lifted off it (its centre of mass above the resting bed's).
    assert bed.positions[:, 1].mean() > 0.06


@pytest.mark.parametrize(
    "physics",
    [
        {"gravity": (0.0, -1.0)},
        {"gravity": (0.0, -1.0), "wall_temperature": {"bottom": 1.5}},
        {"gravity": (0.0, -1.0), "floor_vibration": (0.005, 40.0)},
    ],
)
def test_gravity_and_driven_walls_continue_bit_for_bit_after_saving(tmp_path, physics):
    """Run straight on, or saved half-way, loaded and run on: the same trajectory, bit for bit, through
    re-basings (which move the vibrating floor's phase) and thermal draws."""

    def start():
        return gas(n=300, radius=0.008, restitution=0.9, tc=1e-4, sort_interval=3000, **physics)

    straight = start()
    straight.run(until_time=2.0)
    half = start()
    half.run(until_time=1.0)
    half.save(tmp_path / "half.npz")
    resumed = sim.Simulation.load(tmp_path / "half.npz")
    assert resumed.gravity == (0.0, -1.0)
    assert resumed.wall_temperature == physics.get("wall_temperature", {})
    assert resumed.floor_vibration == physics.get("floor_vibration")
    resumed.run(until_time=2.0)
    assert straight.sorts > 5
    assert np.array_equal(straight.positions, resumed.positions)
    assert np.array_equal(straight.velocities, resumed.velocities)
    assert straight.pair_collisions == resumed.pair_collisions


@pytest.mark.parametrize(
    "settings, message",
    [
        ({"gravity": (1.0, 0.0), "periodic": True}, "gravity must be across the periodic axes"),
        ({"gravity": (0.0, float("nan"))}, "gravity must be finite"),
        ({"gravity": 9.8}, "gravity must be (gx, gy)"),
        ({"wall_temperature": {"floor": 1.0}}, "wall_temperature names walls left, right, bottom, top, got 'floor'"),
        ({"wall_temperature": {"bottom": -1.0}}, "wall_temperature of the bottom wall must be positive"),
        ({"wall_temperature": {"left": 1.0}, "periodic": (True, False)}, "the left wall cannot be thermal"),
        ({"floor_vibration": (0.01, 10.0)}, "a vibrating floor needs gravity towards it"),
        ({"floor_vibration": (0.01, -10.0), "gravity": (0, -1)}, "must be positive and finite"),
        (
            {"floor_vibration": (0.01, 10.0), "gravity": (0, -1), "wall_temperature": {"bottom": 1.0}},
            "either thermal or vibrating",
        ),
        (
            {"floor_vibration": (0.98, 1.0), "gravity": (0, -1)},
            "floor_vibration's amplitude 0.98 leaves no room under the top wall for the largest disc (diameter 0.02)",
        ),
    ],
)
def test_bad_physics_is_refused_with_a_message_naming_it(settings, message):
    with pytest.raises(ValueError, match=message.replace("(", r"\(").replace(")", r"\)")):
        sim.Simulation([[0.5, 0.5]], [[0.0, 0.0]], 0.01, 1.0, **settings)


def test_a_floor_whose_stroke_leaves_the_largest_disc_room_under_the_top_wall_runs():
    """At the top of its stroke (A = 0.97) the floor leaves a disc of diameter 0.02 a gap of 0.01."""
    shaken = sim.Simulation([[0.5, 0.5]], [[0.0, 0.0]], 0.01, 1.0, gravity=(0.0, -1.0), floor_vibration=(0.97, 1.0))
    assert shaken.run(until_time=10.0) == sim.StopReason.TIME and shaken.wall_collisions > 0
    assert shaken.floor + 0.01 - 1e-12 <= shaken.positions[0, 1] <= 0.99 + 1e-12


def test_a_disc_at_rest_against_a_wall_gravity_pulls_it_into_is_refused():
    """Met again at once, left at rest by the law, and again, the clock never moving: refused before the
    run, as is a wall restitution of 0, which leaves every disc that lands so. A disc a little above the
    floor, or on a thermal floor, runs."""
    r = 0.01
    with pytest.raises(ValueError, match=r"disc\(s\) 0 rest on the bottom wall at zero speed"):
        sim.Simulation([[0.5, r]], [[0.3, 0.0]], r, 1.0, gravity=(0.0, -1.0))
    with pytest.raises(ValueError, match="a wall restitution of 0 under gravity"):
        sim.Simulation([[0.5, 0.5]], [[0.0, 0.0]], r, 1.0, gravity=(0.0, -1.0), wall_restitution=0.0)
    with pytest.raises(ValueError, match="rest on the left wall"):
        sim.Simulation([[r, 0.5]], [[0.0, 0.0]], r, 1.0, gravity=(-1.0, 0.0), periodic=(False, True))
    above = sim.Simulation([[0.5, r + 1e-6]], [[0.0, 0.0]], r, 1.0, gravity=(0.0, -1.0), wall_restitution=0.5, tc=1e-4)
    assert above.run(until_time=1.0) == sim.StopReason.TIME
    leaving = sim.Simulation([[0.5, r]], [[0.0, 0.1]], r, 1.0, gravity=(0.0, -1.0))
    with pytest.raises(ValueError, match="rest on the bottom wall"):
        leaving.set_velocities([[0.3, 0.0]])
    with pytest.raises(ValueError, match="wall restitution of 0"):
        leaving.set_restitution(1.0, wall=0.0)
    thermal = sim.Simulation([[0.5, r]], [[0.0, 0.0]], r, 1.0, gravity=(0.0, -1.0), wall_temperature={"bottom": 1.0})
    assert thermal.run(until_time=1.0) == sim.StopReason.TIME and thermal.wall_collisions > 0


def test_load_kernels_takes_gravity_across_whichever_axis_has_walls():
    from sim.warmup import tiny_gas

    assert tiny_gas((False, True), gravity=True, thermal=True).gravity == (-1.0, 0.0)
    assert tiny_gas((True, False), gravity=True, thermal=True).wall_temperature == {"bottom": 1.0}
    shaken = tiny_gas((True, False), gravity=True, thermal=True, vibrating=True)
    assert shaken.floor_vibration is not None and shaken.wall_temperature == {"top": 1.0}


def test_energy_fraction_is_refused_under_gravity_which_trades_kinetic_energy_with_height():
    s = sim.Simulation([[0.5, 0.5]], [[0.0, 0.0]], 0.01, 1.0, gravity=(0.0, -1.0))
    with pytest.raises(ValueError, match="energy_fraction stops at a fraction of the kinetic energy"):
        s.run(energy_fraction=0.5)


def test_a_weightless_run_between_plain_walls_compiles_no_kernel_for_gravity_or_driven_walls():
    """In a fresh process, a walled run loads the event loop compiled for none of gravity, a vibrating
    floor and thermal walls (its last three arguments' types)."""
    code = (
        "import numpy as np, sim; from sim import engine\n"
        "sim.Simulation(sim.random_positions(50, 0.01, seed=0), np.ones((50, 2)), 0.01, 1.0)"
        ".run(collisions_per_disc=2)\n"
        "print([str(s[-3:]) for s in engine.advance.signatures])"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "['(none, none, none)']"
