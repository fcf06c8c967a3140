"""Stability at the extremes: dense packings, extreme mass ratios, zero
and tiny restitution, tiny and huge discs, contacts at the start, grazing and
simultaneous collisions, large times, and nothing to simulate.

Every run is checked the same way (`run_checked`): no disc closer than its
contact distance by more than OVERLAP of it (at any collision and in the final
positions), every disc inside the box, nothing NaN, the kinetic energy exact to
ENERGY for xi = 1 and never rising for xi < 1, and each stop a StopReason.
Measured figures are in docs/stability.md.
"""

import math
from fractions import Fraction

import numpy as np
import pytest

import sim
from sim import StopReason

from .helpers import gas

OVERLAP = 1e-9  # largest overlap allowed, relative to the contact distance
ENERGY = 1e-12  # largest relative change of kinetic energy allowed for xi = 1
BOX_SLACK = 1e-12  # how far past a wall round-off may put a disc, relative to the box


def assert_sound(s):
    """No overlap, every disc inside the box, nothing NaN."""
    pos, vel, radii = s.positions, s.velocities, s.radii
    assert np.isfinite(pos).all() and np.isfinite(vel).all()
    slack = BOX_SLACK * max(s.box)
    for axis, side in enumerate(s.box):
        assert (pos[:, axis] - radii >= -slack).all(), f"a disc reaches past the wall at {axis} = 0"
        assert (pos[:, axis] + radii <= side + slack).all(), f"a disc reaches past the wall at {axis} = {side}"
    assert s.max_overlap <= OVERLAP
    assert sim.overlapping_pairs(pos, radii, s.box, tolerance=OVERLAP)[1] == 0


def run_checked(s, stops):
    """Run to each stop condition (a dict of `run` arguments) in turn, checking the
    state and the energy at each. Returns the StopReasons."""
    elastic = s.restitution == (1.0, 1.0)
    e0 = last = s.kinetic_energy()
    reasons = []
    for stop in stops:
        reason = s.run(**stop)
        assert isinstance(reason, StopReason)
        reasons.append(reason)
        assert_sound(s)
        e = s.kinetic_energy()
        if elastic:
            assert abs(e - e0) <= ENERGY * e0
        else:
            assert e <= last + ENERGY * e0  # round-off may not make energy
        last = e
    return reasons


def run_event_by_event(s, limit=100_000):
    """One event per call until the run ends by itself; checks energy never rises
    at any event. Returns the final StopReason."""
    e0 = last = s.kinetic_energy()
    for _ in range(limit):
        reason = s.run(max_events=1)
        e = s.kinetic_energy()
        assert e <= last + ENERGY * e0
        last = e
        if reason is not StopReason.MAX_EVENTS:
            assert_sound(s)
            return reason
    raise AssertionError(f"still running after {limit} events")


def momentum(s):
    return (s.masses[:, None] * s.velocities).sum(axis=0)


def fold(x0, v, t, lo, hi):
    """Exact position at time t of a point bouncing between lo and hi, from x0 at
    speed v (exact rational arithmetic on the float inputs)."""
    span = Fraction(hi) - Fraction(lo)
    u = (Fraction(x0) - Fraction(lo) + Fraction(v) * Fraction(t)) % (2 * span)
    return float(Fraction(lo) + (u if u <= span else 2 * span - u))


def closest_approach(p1, p2, v1, v2, duration):
    """Smallest distance between two discs moving in straight lines for `duration`."""
    dx, dv = p2 - p1, v2 - v1
    speed2 = dv @ dv
    t = 0.0 if speed2 == 0 else min(max(-(dx @ dv) / speed2, 0.0), duration)
    return float(np.hypot(*(dx + dv * t)))


def lattice_gas(n, eta, seed=0, **kwargs):
    """n equal discs at packing fraction eta of the unit box, on a triangular lattice, Gaussian velocities."""
    radius = math.sqrt(eta / (n * math.pi))
    pos = sim.lattice_positions(n, radius, seed=seed)
    vel = np.random.default_rng(seed + 1).normal(size=(n, 2))
    return sim.Simulation(pos, vel, radius, 1.0, **kwargs)


# ---- dense packings ----


@pytest.mark.parametrize("eta", [0.80, 0.85])
@pytest.mark.parametrize("xi, tc", [(1.0, 0.0), (0.9, 1e-4)])
@pytest.mark.parametrize("pairs", [100_000, pytest.param(1_000_000, marks=pytest.mark.slow)])
def test_dense_packing_keeps_discs_apart_and_energy(eta, xi, tc, pairs):
    n = 2000  # 0.85 on a lattice does not fit in the unit box with fewer (walls)
    s = lattice_gas(n, eta, restitution=xi, tc=tc)
    stops = [dict(collisions_per_disc=2 * pairs * k / 10 / n) for k in range(1, 11)]
    assert run_checked(s, stops) == [StopReason.COLLISIONS] * 10
    assert s.pair_collisions == pairs
    if xi < 1:
        assert s.tc_elastic > 0 and s.kinetic_energy() < s.initial_kinetic_energy


# ---- extreme mass ratios ----


@pytest.mark.parametrize("mass_ratio", [1e6, 1e-6])
@pytest.mark.parametrize("u1, u2", [(1.0, 0.0), (0.0, -1.0), (0.7, -0.3), (2.0, 1.5)])
def test_head_on_pair_at_extreme_mass_ratio_matches_the_1d_elastic_result(mass_ratio, u1, u2):
    m1, m2 = 1.0, mass_ratio
    drift = 0.25  # a common sideways velocity, which the collision must leave alone
    s = sim.Simulation([(4.8, 0.5), (5.2, 0.5)], [(u1, drift), (u2, drift)], 0.05, [m1, m2], box=(10.0, 1.0))
    p0, e0 = momentum(s), s.kinetic_energy()
    assert s.run(collisions_per_disc=1) is StopReason.COLLISIONS
    assert s.pair_collisions == 1 and s.wall_collisions == 0
    v = s.velocities
    scale = max(abs(u1), abs(u2))
    assert v[0, 0] == pytest.approx(((m1 - m2) * u1 + 2 * m2 * u2) / (m1 + m2), rel=1e-14, abs=1e-15 * scale)
    assert v[1, 0] == pytest.approx(((m2 - m1) * u2 + 2 * m1 * u1) / (m1 + m2), rel=1e-14, abs=1e-15 * scale)
    assert v[:, 1] == pytest.approx([drift, drift], rel=1e-15)
    # Round-off is relative to the discs' own momenta, which can dwarf the total.
    own = np.abs(s.masses[:, None] * v).max()
    assert np.abs(momentum(s) - p0).max() <= 1e-15 * own
    assert s.kinetic_energy() == pytest.approx(e0, rel=1e-14)
    assert_sound(s)


@pytest.mark.parametrize("digits", [2, 3, 4, 5])
@pytest.mark.parametrize("heavy_first", [False, True])
def test_collisions_of_a_heavy_disc_pushing_a_light_one_into_a_wall_count_the_digits_of_pi(digits, heavy_first):
    # Galperin's billiard: with a mass ratio of 100^(k-1) the number of collisions
    # (pair and wall) is the first k digits of pi; one collision lost or added shows.
    mass_ratio = 100.0 ** (digits - 1)
    pos, vel, masses = [(0.3, 0.5), (0.6, 0.5)], [(0.0, 0.0), (-1.0, 0.0)], [1.0, mass_ratio]
    if heavy_first:  # the same scene with the discs listed the other way round
        pos, vel, masses = pos[::-1], vel[::-1], masses[::-1]
    s = sim.Simulation(pos, vel, 0.01, masses, box=(10.0, 1.0))
    # The heavy disc is back at speed ~1 long before t = 9 and nothing catches it up.
    assert run_checked(s, [dict(until_time=9.0)]) == [StopReason.TIME]
    assert s.pair_collisions + s.wall_collisions == int(str(math.pi).replace(".", "")[:digits])


@pytest.mark.parametrize("mass_ratio", [1e6, 1e-6])
@pytest.mark.parametrize("heavy_share", [0.5, 0.05])
@pytest.mark.parametrize("same_temperature", [False, True])
def test_mixture_at_extreme_mass_ratio_keeps_energy_and_discs_apart(mass_ratio, heavy_share, same_temperature):
    n = 400
    masses = np.where(np.random.default_rng(0).random(n) < heavy_share, mass_ratio, 1.0)
    start = gas(n, 0.01, seed=1)
    vel = start.velocities / np.sqrt(masses)[:, None] if same_temperature else start.velocities
    s = sim.Simulation(start.positions, vel, start.radii, masses, species=(masses != 1.0).astype(int))
    assert run_checked(s, [dict(collisions_per_disc=20 * k) for k in range(1, 11)]) == [StopReason.COLLISIONS] * 10
    assert s.pair_collisions == 200 * n // 2
    assert all(np.isfinite(e) and e > 0 for e in s.kinetic_energy(by_species=True).values())


# ---- zero and tiny restitution ----


@pytest.mark.parametrize("xi", [0.0, 0.01])
def test_disc_onto_a_wall_at_low_restitution_is_scaled_by_xi_and_the_run_ends_by_itself(xi):
    s = sim.Simulation([(0.5, 0.5)], [(1.0, 0.4)], 0.1, 1.0, restitution=xi)
    reason = s.run(until_time=0.5)  # the wall x = 0.9 is reached at t = 0.4
    assert s.wall_collisions == 1
    assert reason is (StopReason.NO_EVENTS if xi == 0 else StopReason.TIME)
    assert s.velocities[0].tolist() == [-xi * 1.0, xi * 0.4]  # the study's law, tangential part too
    assert_sound(s)
    # xi = 0.01: the disc slows by 100 at every wall until its next wall is beyond
    # the largest float time; nothing is left to happen and the run says so.
    assert run_event_by_event(s) is StopReason.NO_EVENTS
    assert s.kinetic_energy() <= 1e-300


@pytest.mark.parametrize("xi", [0.0, 0.01])
def test_head_on_pair_at_low_restitution_leaves_at_xi_times_the_speed_and_the_run_ends(xi):
    s = sim.Simulation([(0.3, 0.5), (0.7, 0.5)], [(1.0, 0.0), (-1.0, 0.0)], 0.05, 1.0, restitution=xi)
    s.run(collisions_per_disc=1)
    assert s.velocities == pytest.approx(np.array([[-xi, 0.0], [xi, 0.0]]), abs=1e-15)
    met = s.positions
    assert met[1, 0] - met[0, 0] == pytest.approx(0.1, rel=1e-14)
    assert run_event_by_event(s) is StopReason.NO_EVENTS
    if xi == 0:
        assert s.pair_collisions == 1 and s.wall_collisions == 0
        assert np.array_equal(s.positions, met)  # both stopped where they met


def dense_bed(eta, xi, tc, n=1000):
    """The study's crater scene with a triangular-lattice bed at packing eta of
    the lower half (the study's bed is random at 0.5)."""
    r = math.sqrt(eta * 0.5 / (n * math.pi))
    pos = np.vstack([sim.lattice_positions(n, r, region=(0, 0, 1, 0.5), seed=1), [[0.5, 0.75]]])
    vel = np.zeros((n + 1, 2))
    vel[-1] = (0.0, -5.0)
    return sim.Simulation(pos, vel, np.r_[np.full(n, r), 5 * r], np.r_[np.ones(n), 25.0], restitution=xi, tc=tc)


@pytest.mark.parametrize("eta", [0.80, 0.85])
def test_dense_bed_at_low_restitution_collapses_without_the_tc_model(eta):
    s = dense_bed(eta, 0.01, tc=0.0)
    assert run_checked(s, [dict(energy_fraction=0.1, max_events=5_000_000)]) == [StopReason.STALLED]
    assert s.kinetic_energy() > 0.5 * s.initial_kinetic_energy  # stuck long before the bed took the energy
    assert s.events < 5_000_000


@pytest.mark.parametrize("eta", [0.80, 0.85])
@pytest.mark.parametrize("xi", [0.01, 0.0])
def test_dense_bed_at_low_restitution_finishes_with_the_tc_model(eta, xi):
    s = dense_bed(eta, xi, tc=1e-5)
    stops = [dict(energy_fraction=f, max_events=5_000_000) for f in (0.8, 0.5, 0.3, 0.1)]
    assert run_checked(s, stops) == [StopReason.ENERGY] * 4
    assert s.tc_elastic > 0
    assert s.pair_collisions < 200_000  # measured 40 000 - 44 000


# ---- speeds and masses across their whole range ----


@pytest.mark.parametrize("speeds, masses", [(-332, 0), (332, 0), (0, -332), (0, 332), (-332, 332)])
def test_speeds_and_masses_from_1e_100_to_1e100_give_the_same_gas_scaled(speeds, masses):
    # Hard discs have no scale of speed or mass: velocities times 2^k run the same trajectory 2^k times
    # faster, masses times 2^j the same one, bit for bit, where float64 holds the numbers. 2^332 = 8.7e99,
    # the edge of the scenes' ranges (gasviz.scenes.checks.SPEEDS, MASSES); t_c scales with time.
    pos = sim.random_positions(300, 0.01, seed=1)
    vel = np.random.default_rng(2).normal(size=(300, 2))
    mass = np.where(np.arange(300) % 2, 1.0, 4.0)

    def run(k, j):
        s = sim.Simulation(pos, vel * 2.0**k, 0.01, mass * 2.0**j, restitution=0.9, tc=1e-3 * 2.0**-k)
        s.run(until_time=2.0 * 2.0**-k)
        return s

    reference, scaled = run(0, 0), run(speeds, masses)
    assert scaled.pair_collisions == reference.pair_collisions > 1000 and scaled.tc_elastic == reference.tc_elastic
    assert np.array_equal(scaled.positions, reference.positions)
    assert np.array_equal(scaled.velocities * 2.0**-speeds, reference.velocities)
    assert scaled.kinetic_energy() == reference.kinetic_energy() * 2.0 ** (2 * speeds + masses)


# ---- tiny discs and discs nearly as large as the box ----


def test_tiny_discs_in_a_tiny_box_behave_like_a_scaled_gas():
    # r = 1e-7 in a 1e-5 box: nothing in the engine may assume lengths of order 1.
    side, n = 1e-5, 1000
    r = math.sqrt(0.3 * side**2 / (n * math.pi))
    pos = sim.random_positions(n, r, region=(0, 0, side, side), seed=4)
    vel = np.random.default_rng(5).normal(size=(n, 2))
    s = sim.Simulation(pos, vel, r, 1.0, box=(side, side))
    assert r == pytest.approx(9.77e-8, rel=1e-3)
    assert run_checked(s, [dict(collisions_per_disc=20 * k) for k in range(1, 6)]) == [StopReason.COLLISIONS] * 5
    assert s.wall_collisions > 0


def test_a_cloud_of_tiny_discs_in_the_unit_box_spreads_without_overlaps():
    # Near 0.2 one ulp of a position is 1.4e-10 of the contact distance 2e-7:
    # OVERLAP is 7 ulps here, and under 2 near 0.5 (measured there: 8.5e-10).
    r, side, n = 1e-7, 1e-5, 1000
    pos = sim.random_positions(n, r, region=(0.2, 0.2, 0.2 + side, 0.2 + side), seed=0)
    vel = np.random.default_rng(1).normal(size=(n, 2))
    s = sim.Simulation(pos, vel, r, 1.0)
    assert run_checked(s, [dict(until_time=k * 1e-5) for k in range(1, 6)]) == [StopReason.TIME] * 5
    assert s.pair_collisions > 5000


def test_tiny_discs_among_large_ones():
    rng = np.random.default_rng(2)
    large = sim.random_positions(100, 0.03, seed=3)
    # Uniform centres (random_positions cannot place discs this small, see below),
    # keeping those clear of every large disc; two tiny ones meet with odds ~1e-8.
    tiny = rng.uniform(1e-7, 1 - 1e-7, size=(300, 2))
    distance = np.hypot(*(tiny[:, None, :] - large[None, :, :]).transpose(2, 0, 1)).min(axis=1)
    tiny = tiny[distance > 0.03 + 1e-6]
    pos = np.vstack([large, tiny])
    radii = np.r_[np.full(len(large), 0.03), np.full(len(tiny), 1e-7)]
    s = sim.Simulation(pos, rng.normal(size=(len(pos), 2)), radii, 1.0)
    assert run_checked(s, [dict(collisions_per_disc=10 * k) for k in range(1, 6)]) == [StopReason.COLLISIONS] * 5
    tiny_collided = s.collision_counts[len(large) :]
    assert (tiny_collided > 0).mean() > 0.9


def distance_at_first_hit(s, pos, vel, **stop):
    """Run to `stop`; the distance of the first pair collision's discs at its time,
    from their straight paths from `pos` at `vel` (the run must have no event before it)."""
    events = sim.Events.concatenate([f.events for f in s.frames(1.0, **stop)])
    pair = np.flatnonzero(events.kind == sim.Events.PAIR)[0]
    i, j, t = events.i[pair], events.j[pair], events.t[pair]
    return float(np.hypot(*((pos[j] + vel[j] * t) - (pos[i] + vel[i] * t))))


def test_tiny_discs_meeting_from_afar_touch_at_their_contact_distance():
    r = 1e-7
    worst = 0.0
    for distance in (0.1, 0.2, 0.4):  # L / R = 5e5 to 2e6
        for b in (0.0, 0.3, 0.6, 0.9, -0.4):  # impact parameter, in contact distances
            pos = np.array([(0.5 - distance / 2, 0.3), (0.5 + distance / 2, 0.3 + b * 2 * r)])
            vel = np.array([(1.0, 0.3), (-1.0, 0.3)])
            s = sim.Simulation(pos, vel, r, 1.0)
            at_hit = distance_at_first_hit(s, pos, vel, collisions_per_disc=1, max_events=100)
            worst = max(worst, abs(at_hit / (2 * r) - 1))
            assert s.max_overlap <= OVERLAP, f"L = {distance}, b = {b} R: overlap {s.max_overlap:.2g}"
    # The positions themselves resolve the contact to ~3e-10 of it here.
    assert worst <= OVERLAP, f"met {worst:.2g} of contact away from it"


def test_random_positions_places_tiny_discs_in_the_unit_box():
    # A grid of cells r sqrt(2) wide asked for 364 TiB here; the grid now has at most n cells.
    pos = sim.random_positions(300, 1e-7, seed=4)
    assert pos.shape == (300, 2)
    assert sim.overlapping_pairs(pos, np.full(300, 1e-7), (1.0, 1.0))[1] == 0


def test_one_disc_nearly_as_large_as_the_box_stays_on_its_exact_path():
    r, v, t_end = 0.499, (0.3, 0.7), 100.0
    s = sim.Simulation([(0.5, 0.5)], [v], r, 1.0)
    assert run_checked(s, [dict(until_time=t_end)]) == [StopReason.TIME]
    exact = [fold(0.5, v[k], t_end, r, 1 - r) for k in range(2)]
    assert np.abs(s.positions[0] - exact).max() < 1e-9  # measured 2.3e-11 after 50 000 bounces
    # The centre moves in a 0.002 x 0.002 square: 30 / 0.002 bounces in x, 70 / 0.002 in y.
    assert s.wall_collisions == 15_000 + 35_000
    assert np.abs(s.velocities[0]).tolist() == list(v)


@pytest.mark.parametrize(
    "box, r, pos",
    [
        ((1.0, 1.0), 0.2925, [(0.2925, 0.2925), (0.7075, 0.7075)]),  # the largest pair that fits is 0.2929
        ((2.0, 1.0), 0.499, [(0.5, 0.5), (1.5, 0.5)]),
    ],
)
@pytest.mark.parametrize("xi, tc", [(1.0, 0.0), (0.9, 1e-3)])
def test_two_discs_nearly_filling_the_box(box, r, pos, xi, tc):
    s = sim.Simulation(pos, [(0.3, 0.7), (-0.5, 0.2)], r, [1.0, 2.0], box=box, restitution=xi, tc=tc)
    # t = 30: about 18 000 pair collisions in the unit box; a slow round-off drift of
    # 1e-17 per collision there makes longer elastic runs leave 1e-12 (docs/stability.md).
    assert run_checked(s, [dict(until_time=3.0 * k) for k in range(1, 11)]) == [StopReason.TIME] * 10
    assert s.pair_collisions > 0 and s.wall_collisions > 0


# ---- contacts at the start ----


@pytest.mark.parametrize("wall", [0, 1, 2, 3])
@pytest.mark.parametrize("xi", [1.0, 0.01, 0.0])
def test_disc_touching_a_wall_and_moving_into_it_bounces_at_once(wall, xi):
    r, box = 0.1, (1.0, 2.0)
    axis, far = divmod(wall, 2)
    pos, vel = [0.5, 0.7], [0.2, 0.3]
    pos[axis] = box[axis] - r if far else r
    vel[axis] = 1.0 if far else -1.0
    s = sim.Simulation([pos], [vel], r, 1.0, box=box, restitution=xi)
    s.run(max_events=1)
    assert s.wall_collisions == 1 and s.time == 0.0
    expected = [xi * vel[0], xi * vel[1]]
    expected[axis] = -xi * vel[axis]
    assert s.velocities[0].tolist() == expected
    assert_sound(s)
    # Moving away from the wall it touches, a disc does not hit it.
    vel[axis] = -vel[axis]
    away = sim.Simulation([pos], [vel], r, 1.0, box=box, restitution=xi)
    away.run(until_time=0.1)
    assert away.wall_collisions == 0


@pytest.mark.parametrize("count", [2, 3, 5])
@pytest.mark.parametrize("angle", [0.0, math.pi / 4, 0.3])
def test_touching_chain_struck_at_one_end_passes_the_speed_to_the_other(count, angle):
    # Newton's cradle: every contact exists at t = 0 (on a slant, to round-off), so
    # every collision is at once and none is passed through.
    r = 0.05
    along = np.array([math.cos(angle), math.sin(angle)])
    pos = np.array([0.5, 0.5]) + (np.arange(count)[:, None] - (count - 1) / 2) * 2 * r * along
    vel = np.zeros((count, 2))
    vel[0] = along
    s = sim.Simulation(pos, vel, r, 1.0)
    assert run_checked(s, [dict(until_time=0.01)]) == [StopReason.TIME]
    assert s.pair_collisions >= count - 1
    assert np.abs(s.velocities[:-1]).max() < 1e-14
    assert s.velocities[-1] == pytest.approx(along, abs=1e-14)


@pytest.mark.parametrize("count", [1, 2, 4])
def test_touching_chain_against_a_wall_sends_the_striker_back(count):
    # The first disc touches the wall x = 0, each next one touches the one before;
    # the last comes in at once, the pulse runs to the wall and back.
    r = 0.05
    pos = np.array([(r + 2 * r * k, 0.5) for k in range(count + 1)])
    vel = np.zeros((count + 1, 2))
    vel[-1] = (-1.0, 0.0)
    s = sim.Simulation(pos, vel, r, 1.0)
    assert run_checked(s, [dict(until_time=0.01)]) == [StopReason.TIME]
    assert s.wall_collisions == 1 and s.pair_collisions >= 2 * count
    assert np.abs(s.velocities[:-1]).max() < 1e-14
    assert s.velocities[-1] == pytest.approx((1.0, 0.0), abs=1e-14)


@pytest.mark.parametrize("velocities", [[(3.0, 3.0), (3.0, 2.5)], [(1.0, 1.0), (1.0, 0.9)]])
def test_touching_discs_sliding_past_each_other_do_not_stall(velocities):
    # Centres one ulp apart in y, touching in x: the normal approach (~1e-17) is
    # below what the velocities can resolve, so the pair law changes nothing and
    # pair_time predicts the same collision at the same instant. Before the engine
    # skipped a pair's immediate re-collision: STALLED at t = 0 after 2^20 collisions.
    s = sim.Simulation([(0.25, 0.4), (0.45, np.nextafter(0.4, 1.0))], velocities, 0.1, 1.0)
    assert s.run(until_time=0.01) is StopReason.TIME
    assert_sound(s)


# ---- grazing collisions ----


@pytest.mark.parametrize("offset", [-1e-12, -1e-13, -1e-15, 0.0, 1e-15, 1e-13, 1e-12])
@pytest.mark.parametrize("angle", [0.0, 0.3, 1.0])
def test_grazing_pair_touches_with_a_tiny_deflection_or_misses_never_overlaps(offset, angle):
    # Equal discs, opposite unit velocities, impact parameter (1 + offset) R.
    r = 0.05
    contact = 2 * r
    along = np.array([math.cos(angle), math.sin(angle)])
    across = np.array([-along[1], along[0]])
    impact = contact * (1 + offset)
    p0 = np.array([0.5, 0.5]) - 0.2 * along - across * impact / 2
    p1 = np.array([0.5, 0.5]) + 0.2 * along + across * impact / 2
    v_in = np.array([along, -along])
    s = sim.Simulation([p0, p1], v_in, r, 1.0)
    t_end = 0.4  # they pass at t = 0.2, far from any wall
    frames = list(s.frames(t_end, until_time=t_end))
    events = sim.Events.concatenate([f.events for f in frames])
    assert s.wall_collisions == 0
    assert_sound(s)
    assert s.kinetic_energy() == pytest.approx(1.0, rel=1e-15)
    assert np.abs(momentum(s)).max() <= 1e-15
    if s.pair_collisions:
        assert s.pair_collisions == 1
        t_hit = events.t[0]
        at_hit = [p0 + v_in[0] * t_hit, p1 + v_in[1] * t_hit]
        before = closest_approach(p0, p1, *v_in, t_hit)
        after = closest_approach(*at_hit, *s.velocities, t_end - t_hit)
        assert min(before, after) >= contact * (1 - OVERLAP)
        assert before <= contact * (1 + OVERLAP)  # and not bounced off from a distance
        # Hard-disc law: each disc turns by chi = pi - 2 arcsin(b / R), |dv| = 2 sqrt(1 - (b/R)^2).
        kick = np.linalg.norm(s.velocities - v_in, axis=1)
        if offset <= -1e-13:  # clear of the ~1e-15 resolution of b / R here
            assert kick == pytest.approx(2 * math.sqrt(1 - (1 + offset) ** 2) * np.ones(2), rel=2e-2)
        else:
            assert kick.max() <= 2 * math.sqrt(2 * 1e-14)
    else:
        assert offset > -1e-13  # a clear hit is never missed
        assert closest_approach(p0, p1, *v_in, t_end) >= contact * (1 - 1e-14)
        assert np.array_equal(s.velocities, v_in)
    if offset >= 1e-13:
        assert s.pair_collisions == 0  # a clear miss is never hit


# ---- exactly simultaneous events ----


def assert_mirrored(pos, vel, axis, centre=0.5, pairs=((0, 1),)):
    """Discs i and j are mirror images across the line `axis` = centre."""
    for i, j in pairs:
        other = 1 - axis
        assert pos[i, axis] + pos[j, axis] == pytest.approx(2 * centre, abs=1e-12)
        assert pos[i, other] == pytest.approx(pos[j, other], abs=1e-12)
        assert vel[i, axis] == pytest.approx(-vel[j, axis], abs=1e-12)
        assert vel[i, other] == pytest.approx(vel[j, other], abs=1e-12)


def test_mirror_pair_hits_both_walls_at_once_and_each_other_and_stays_mirrored():
    r, speed, t_end = 0.05, 0.7, 1000.0
    s = sim.Simulation([(0.4, 0.5), (0.6, 0.5)], [(-speed, 0.0), (speed, 0.0)], r, 1.0)
    checkpoints = [dict(until_time=t_end * k / 10) for k in range(1, 11)]
    for stop in checkpoints:
        assert run_checked(s, [stop]) == [StopReason.TIME]
        assert_mirrored(s.positions, s.velocities, axis=0)
    # Out to the walls (0.35 at 0.7), then every 2 x 0.4 / 0.7 a round trip with
    # both walls at once at one end and the pair collision at the other.
    first, trip = 0.35 / speed, 0.8 / speed
    assert s.wall_collisions == 2 * (1 + int((t_end - first) // trip))
    assert s.pair_collisions == 1 + int((t_end - first - trip / 2) // trip)
    assert np.abs(s.velocities[:, 0]).tolist() == pytest.approx([speed, speed], rel=1e-13)


def test_four_discs_into_the_four_corners_and_back_to_the_middle_stay_symmetric():
    # Each disc meets two walls at once in its corner (8 wall events at t = 0.25),
    # then the four meet in the middle with all four contacts at the same instant.
    r, q = 0.05, 0.2
    pos = [(0.5 - q, 0.5 - q), (0.5 + q, 0.5 - q), (0.5 - q, 0.5 + q), (0.5 + q, 0.5 + q)]
    vel = [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)]
    s = sim.Simulation(pos, vel, r, 1.0)
    times = []
    for frame in s.frames(0.05, until_time=3.0):
        times.extend(frame.events.t[frame.events.kind == sim.Events.WALL][:8].tolist())
        assert_mirrored(frame.positions, frame.velocities, axis=0, pairs=((0, 1), (2, 3)))
        assert_mirrored(frame.positions, frame.velocities, axis=1, pairs=((0, 2), (1, 3)))
    assert times[:8] == pytest.approx([0.25] * 8, abs=1e-15)
    assert s.pair_collisions > 0
    assert s.kinetic_energy() == pytest.approx(4.0, rel=ENERGY)
    assert_sound(s)


@pytest.mark.parametrize("reverse", [False, True])
def test_two_discs_striking_a_resting_one_from_both_sides_at_once_bounce_back_symmetrically(reverse):
    # A three-body contact, resolved as binary collisions in turn: for equal
    # masses in a line the outer discs leave at their speed and the middle stays.
    pos, vel = [(0.3, 0.5), (0.5, 0.5), (0.7, 0.5)], [(1.0, 0.0), (0.0, 0.0), (-1.0, 0.0)]
    if reverse:
        pos, vel = pos[::-1], vel[::-1]
    s = sim.Simulation(pos, vel, 0.05, 1.0)
    assert run_checked(s, [dict(until_time=0.2)]) == [StopReason.TIME]
    v = s.velocities[::-1] if reverse else s.velocities
    assert v == pytest.approx(np.array([[-1.0, 0.0], [0.0, 0.0], [1.0, 0.0]]), abs=1e-14)
    assert_mirrored(s.positions, s.velocities, axis=0, pairs=((0, 2),))


# ---- large times: re-basing the clock ----


@pytest.mark.parametrize("sort_interval", [64, None])
def test_one_disc_to_a_large_time_stays_on_its_exact_path(sort_interval):
    v, t_end = (0.3, 0.7), 1e5
    s = sim.Simulation([(0.5, 0.5)], [v], 0.1, 1.0, sort_interval=sort_interval)
    assert run_checked(s, [dict(until_time=t_end * k / 4) for k in range(1, 5)]) == [StopReason.TIME] * 4
    assert s.time == t_end
    exact = [fold(0.5, v[k], t_end, 0.1, 0.9) for k in range(2)]
    # Measured 7e-10 (every 64 events) and 1.8e-9 (default); 9e-8 never re-based.
    assert np.abs(s.positions[0] - exact).max() < 1e-8
    assert s.wall_collisions == int(3e4 / 0.8 + 0.5) + int(7e4 / 0.8 + 0.5)
    assert s.sorts >= (1900 if sort_interval else 7)


def test_small_gas_runs_to_a_million_time_units_with_frequent_rebasing():
    # Speeds of 1e-3: t = 1e6 is about 1000 unit-speed times; re-based every 256 events.
    s = gas(50, 0.03, seed=9)
    s = sim.Simulation(s.positions, 1e-3 * s.velocities, s.radii, 1.0, sort_interval=256)
    stops = [dict(until_time=1e5 * k) for k in range(1, 11)]
    assert run_checked(s, stops) == [StopReason.TIME] * 10
    assert s.time == 1e6
    assert s.sorts > 500 and s.pair_collisions > 10_000


# ---- nothing to simulate ----

STOPS = [dict(until_time=1.0), dict(collisions_per_disc=5), dict(energy_fraction=0.5), dict(max_events=100)]


@pytest.mark.parametrize("stop", STOPS)
def test_zero_discs_end_cleanly_under_every_stop_condition(stop):
    s = sim.Simulation(np.empty((0, 2)), np.empty((0, 2)), 0.1, 1.0)
    if "collisions_per_disc" in stop:  # a pair target alone can never be met: refused up front
        with pytest.raises(ValueError, match="collisions_per_disc can never be reached with 0 disc"):
            s.run(**stop)
        return
    assert s.run(**stop) is StopReason.NO_EVENTS
    assert s.events == 0 and s.time <= 1.0 and s.positions.shape == (0, 2)
    frames = list(s.frames(0.1, **stop))
    assert len(frames) == 2 and s.stop_reason is StopReason.NO_EVENTS


@pytest.mark.parametrize("stop", STOPS)
def test_a_dense_packing_at_rest_ends_at_once_and_nothing_moves(stop):
    s = lattice_gas(2000, 0.85)
    s = sim.Simulation(s.positions, np.zeros((s.n, 2)), s.radii, 1.0)
    start = s.positions
    assert s.run(**stop) is StopReason.NO_EVENTS
    assert s.events == 0 and np.array_equal(s.positions, start)


def test_one_disc_at_rest_or_moving_stops_cleanly():
    rest = sim.Simulation([(0.5, 0.5)], [(0.0, 0.0)], 0.1, 1.0)
    assert rest.run(until_time=1.0) is StopReason.NO_EVENTS
    moving = sim.Simulation([(0.5, 0.5)], [(0.3, 0.7)], 0.1, 1.0)
    assert moving.run(until_time=10.0) is StopReason.TIME
    assert moving.positions[0] == pytest.approx(
        [fold(0.5, 0.3, 10.0, 0.1, 0.9), fold(0.5, 0.7, 10.0, 0.1, 0.9)], abs=1e-14
    )
    assert moving.run(max_events=50) is StopReason.MAX_EVENTS
    # A lone disc has no partner: a pair target stops only at the event limit.
    assert moving.run(collisions_per_disc=1, max_events=10_000) is StopReason.MAX_EVENTS
    assert moving.pair_collisions == 0


def test_a_lone_disc_with_only_a_pair_target_is_refused_not_run_for_ever():
    s = sim.Simulation([(0.5, 0.5)], [(0.3, 0.7)], 0.1, 1.0)
    with pytest.raises(ValueError, match="collisions_per_disc can never be reached with 1 disc"):
        s.run(collisions_per_disc=1)
    assert s.events == 0
