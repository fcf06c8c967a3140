"""Every bad input gets a ValueError that names it."""

import numpy as np
import pytest

import sim
from sim import StopReason

GOOD = dict(positions=[(0.2, 0.2), (0.6, 0.6)], velocities=[(1.0, 0.0), (0.0, 1.0)], radii=0.05, masses=1.0)


def make(**changes):
    return sim.Simulation(**{**GOOD, **changes})


@pytest.mark.parametrize(
    "changes, message",
    [
        (dict(positions=[(0.2, 0.2, 0.0), (0.6, 0.6, 0.0)]), r"positions must have shape \(N, 2\)"),
        (dict(velocities=[(1.0, 0.0)]), "velocities has 1 rows but positions has 2"),
        (dict(positions=[(0.2, np.nan), (0.6, 0.6)]), r"positions must be finite; not so for disc\(s\) 0 "),
        (dict(velocities=[(1.0, 0.0), (np.inf, 1.0)]), r"velocities must be finite; not so for disc\(s\) 1 "),
        (dict(radii=[0.05, -0.01]), r"radii must be positive; not so for disc\(s\) 1 "),
        (dict(radii=[0.05, 0.05, 0.05]), r"radii must be a scalar or have shape \(2,\)"),
        (dict(masses=0.0), r"masses must be positive; not so for disc\(s\) 0, 1 "),
        (dict(box=(1.0, -1.0)), "box sides must be positive"),
        (dict(box=3.0), "box must be"),
        (dict(restitution=1.5), "restitution must be between 0 and 1, got 1.5"),
        (dict(wall_restitution=-0.1), "wall_restitution must be between 0 and 1, got -0.1"),
        (dict(tc=-1e-3), "tc must be non-negative"),
        (dict(positions=[(0.02, 0.2), (0.6, 0.6)]), r"disc\(s\) 0 .* reach outside the box"),
        (dict(positions=[(0.2, 0.2), (0.2, 0.29)]), r"overlapping pair\(s\) of discs, e.g. \(0, 1\)"),
        (dict(cell_size=0.05), "cell_size must be at least the largest contact distance 0.1"),
        (dict(sort_interval=-1), "sort_interval must be >= 0"),
        (dict(lookahead=-1), "lookahead must be a whole number of tree levels from 0 to 1, got -1"),
        (dict(lookahead=2.5), "lookahead must be a whole number of tree levels from 0 to 1, got 2.5"),
        (dict(lookahead=2), "lookahead must be a whole number of tree levels from 0 to 1, got 2"),
        (dict(lookahead=True), "lookahead must be a whole number of tree levels from 0 to 1, got True"),
    ],
)
def test_bad_configuration_is_named(changes, message):
    with pytest.raises(ValueError, match=message):
        make(**changes)


def test_touching_discs_and_discs_touching_walls_are_allowed():
    s = make(positions=[(0.05, 0.5), (0.15, 0.5)], velocities=[(0.0, 0.0), (-1.0, 0.0)])
    # Moving into contact: they collide at once, never pass through each other.
    s.run(max_events=1)
    assert s.pair_collisions == 1 and s.time == 0.0
    assert s.velocities[0, 0] == pytest.approx(-1.0)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(), "give a stop condition"),
        (dict(until_time=-1.0), "until_time must not be before the current time"),
        (dict(collisions_per_disc=0), "collisions_per_disc must be positive"),
        (dict(energy_fraction=1.5), r"energy_fraction must be in \[0, 1\)"),
        (dict(max_events=0), "max_events must be a positive integer"),
        (dict(max_events=2.5), "max_events must be a positive integer"),
    ],
)
def test_bad_stop_conditions_are_named(kwargs, message):
    with pytest.raises(ValueError, match=message):
        make().run(**kwargs)


def test_bad_frame_interval_is_named():
    with pytest.raises(ValueError, match="dt must be positive"):
        next(make().frames(0.0, until_time=1.0))


def test_stop_conditions_each_stop_the_run_and_say_why():
    from .helpers import gas

    s = gas(200, 0.01, seed=1, restitution=0.8)
    assert s.run(max_events=100) is StopReason.MAX_EVENTS and s.events == 100
    assert s.run(until_time=0.05) is StopReason.TIME and s.time == pytest.approx(0.05)
    assert s.run(collisions_per_disc=3) is StopReason.COLLISIONS and s.pair_collisions == 300
    assert s.run(energy_fraction=0.5) is StopReason.ENERGY
    assert s.kinetic_energy() <= 0.5 * s.initial_kinetic_energy
    assert s.kinetic_energy() > 0.45 * s.initial_kinetic_energy  # stopped at the crossing


def test_nothing_to_simulate_ends_cleanly():
    empty = sim.Simulation(np.empty((0, 2)), np.empty((0, 2)), 0.1, 1.0)
    assert empty.run(until_time=1.0) is StopReason.NO_EVENTS
    assert empty.kinetic_energy() == 0.0 and empty.collisions_per_disc == 0.0
    rest = make(velocities=np.zeros((2, 2)))
    assert rest.run(collisions_per_disc=5) is StopReason.NO_EVENTS
    frames = list(rest.frames(0.1, until_time=1.0))
    assert len(frames) == 2 and rest.stop_reason is StopReason.NO_EVENTS


def crater_bed(tc):
    """The study's crater at 1 000 bed discs: collapses without the TC model."""
    n = 1000
    r = np.sqrt(0.5 * 0.5 / (n * np.pi))
    pos = np.vstack([sim.random_positions(n, r, region=(0, 0, 1, 0.5), seed=1), [[0.5, 0.75]]])
    vel = np.zeros((n + 1, 2))
    vel[-1] = (0.0, -5.0)
    return sim.Simulation(pos, vel, np.r_[np.full(n, r), 5 * r], np.r_[np.ones(n), 25.0], restitution=0.5, tc=tc)


def test_inelastic_collapse_stops_as_stalled_and_the_tc_model_prevents_it():
    collapsing = crater_bed(tc=0.0)
    assert collapsing.run(energy_fraction=0.1, max_events=5_000_000) is StopReason.STALLED
    assert collapsing.kinetic_energy() > 0.1 * collapsing.initial_kinetic_energy
    held = crater_bed(tc=1e-5)
    assert held.run(energy_fraction=0.1, max_events=5_000_000) is StopReason.ENERGY
    assert 10_000 < held.pair_collisions < 40_000  # the study saw 16 000 - 31 000
    assert held.tc_elastic > 0


def test_progress_is_reported_during_long_runs():
    from .helpers import gas

    seen = []
    s = gas(2000, 0.004, seed=3)
    s.run(collisions_per_disc=300, progress=lambda sim_: seen.append(sim_.pair_collisions))
    assert len(seen) >= 3  # one call per chunk of 2^18 events
    assert seen == sorted(seen) and seen[-1] == s.pair_collisions


def test_more_discs_than_int32_cell_lists_hold_is_refused_before_allocating():
    with pytest.raises(ValueError, match="at most 2\\^31 - 1 discs"):
        sim.state.allocate(2**31, 1)
