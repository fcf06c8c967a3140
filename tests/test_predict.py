"""The prediction kernels on their own: pair_time (sim.predict) and cross_time (sim.cells).

Both are Numba kernels called here from Python on records laid out as the
engine lays them out (sim.state.allocate). Expected times are analytic, or
computed in 80-digit decimal arithmetic from the exact values of the doubles.
"""

import math
from decimal import Decimal, localcontext

import numpy as np
import pytest

from sim.cells import cross_time
from sim.predict import pair_time
from sim.state import allocate

NO_FIELD = allocate(1, 1).params  # parameters without gravity (pair_time reads gravity there only under one)
R = 0.25  # radius of most discs below: a power of two, so contact distances are exact


def discs(*rows):
    """Disc records from rows (x, y, vx, vy, r) or (x, y, vx, vy, r, t), t being
    the local time of the position."""
    disc = allocate(len(rows), 1).disc
    for k, row in enumerate(rows):
        x, y, vx, vy, r, t = row if len(row) == 6 else (*row, 0.0)
        disc["x"][k], disc["y"][k], disc["vx"][k], disc["vy"][k], disc["r"][k], disc["t"][k] = x, y, vx, vy, r, t
    return disc


def pair_at_zero(a, b):
    """pair_time of discs a and b, both at local time 0, predicted at time 0."""
    return pair_time(discs(a, b), NO_FIELD, 0, 1, 0.0, None)


def quadratic_terms(a, b, number=float):
    """|dv|^2, dx.dv and |dx|^2 - contact^2 of the pair, in `number` arithmetic."""
    (x1, y1, vx1, vy1, r1), (x2, y2, vx2, vy2, r2) = ([number(v) for v in row] for row in (a, b))
    dx, dy, dvx, dvy, contact = x2 - x1, y2 - y1, vx2 - vx1, vy2 - vy1, r1 + r2
    return dvx * dvx + dvy * dvy, dx * dvx + dy * dvy, dx * dx + dy * dy - contact * contact


def reference_time(a, b):
    """The earlier root of |dx + dv t| = contact, to 80 digits, from the exact inputs."""
    with localcontext() as ctx:
        ctx.prec = 80
        qa, qb, qc = quadratic_terms(a, b, Decimal)
        return (-qb - (qb * qb - qa * qc).sqrt()) / qa


def naive_time(a, b):
    """The textbook root (-b - sqrt(b^2 - ac)) / a in doubles: what the kernel avoids."""
    qa, qb, qc = quadratic_terms(a, b)
    return (-qb - math.sqrt(qb * qb - qa * qc)) / qa


def relative_error(t, reference):
    return float(abs(Decimal(t) - reference) / reference)


# ---- pair_time ----


@pytest.mark.parametrize(
    "a, b",
    [
        # Along x, one disc at rest: gap 1.5 closed at 0.75.
        ((0.0, 0.0, 0.5, 0.0, R), (2.0, 0.0, -0.25, 0.0, R)),
        # Along y, unequal radii.
        ((0.3, 0.1, 0.0, 1.0, 0.01), (0.3, 0.9, 0.0, -0.3, 0.02)),
        # Along a 3-4-5 diagonal, the pair drifting sideways together as well.
        ((0.0, 0.0, 0.6 + 2.0, 0.8 - 1.0, 0.1), (3.0, 4.0, -0.6 + 2.0, -0.8 - 1.0, 0.15)),
    ],
)
def test_head_on_discs_touch_after_the_gap_over_the_closing_speed(a, b):
    distance = math.hypot(b[0] - a[0], b[1] - a[1])
    closing = math.hypot(b[2] - a[2], b[3] - a[3])
    expected = (distance - (a[4] + b[4])) / closing
    assert pair_at_zero(a, b) == pytest.approx(expected, rel=1e-14)
    # The pair is symmetric: j meets i when i meets j.
    assert pair_at_zero(b, a) == pytest.approx(expected, rel=1e-14)


def test_the_time_counts_from_now_whatever_each_discs_local_time():
    # The pair of the first case above (touching at t = 2), the moving disc
    # recorded at t = 0.5 and the other at t = 0, predicted at now = 1.
    disc = discs((0.0, 0.0, 0.5, 0.0, R, 0.0), (2.0 - 0.25 * 0.5, 0.0, -0.25, 0.0, R, 0.5))
    assert pair_time(disc, NO_FIELD, 0, 1, 1.0, None) == 1.0


@pytest.mark.parametrize(
    "impact, hits",
    [
        (1 - 1e-12, True),
        (1 - 1e-6, True),
        # Exactly tangent: they touch without exchanging any impulse, so no event.
        (1.0, False),
        (1 + 1e-12, False),
        (1 + 1e-6, False),
    ],
)
def test_a_grazing_pair_collides_only_if_the_impact_parameter_is_below_the_contact_distance(impact, hits):
    # Disc b comes along -x at unit speed, its path offset by impact x contact distance.
    a = (0.0, 0.0, 0.0, 0.0, R)
    b = (3.0, impact * 2 * R, -1.0, 0.0, R)
    t = pair_at_zero(a, b)
    if hits:
        # Near tangency the time is sensitive to the offset: compare with the exact root.
        assert relative_error(t, reference_time(a, b)) < 1e-12
        assert 3.0 - 2 * R < t < 3.0
    else:
        assert t == np.inf


@pytest.mark.parametrize(
    "a, b",
    [
        ((0.0, 0.0, 0.0, 0.0, R), (2.0, 0.0, 1.0, 0.0, R)),  # head-on, moving apart
        ((0.0, 0.0, -0.1, 0.3, R), (1.0, 0.7, 0.2, 0.4, R)),  # oblique, moving apart
        ((0.0, 0.0, 0.3, -0.2, R), (1.0, 0.0, 0.3, -0.2, R)),  # same velocity
        ((0.0, 0.0, 0.0, 0.0, R), (1.0, 0.0, 0.0, 1.0, R)),  # passing sideways, never closer
    ],
)
def test_a_pair_that_is_not_approaching_never_collides(a, b):
    assert pair_at_zero(a, b) == np.inf
    assert pair_at_zero(b, a) == np.inf


def test_a_disc_never_collides_with_itself():
    disc = discs((0.5, 0.5, 1.0, -2.0, R))
    assert pair_time(disc, NO_FIELD, 0, 0, 0.0, None) == np.inf


@pytest.mark.parametrize(
    "separation",
    [
        2 * R,  # touching exactly
        2 * R * (1 - 2**-52),  # overlapping by one ulp, as round-off leaves pairs after a collision
        2 * R * (1 - 1e-9),  # overlapping by more than round-off: still no negative time
    ],
)
def test_a_touching_pair_that_approaches_collides_now(separation):
    assert pair_at_zero((0.0, 0.0, 0.3, 0.0, R), (separation, 0.0, -0.2, 0.1, R)) == 0.0


@pytest.mark.parametrize("separation", [2 * R, 2 * R * (1 - 2**-52)])
@pytest.mark.parametrize("velocity", [(0.2, 0.1), (0.0, 0.5)], ids=["receding", "sliding past"])
def test_a_touching_pair_that_does_not_approach_never_collides(separation, velocity):
    assert pair_at_zero((0.0, 0.0, 0.0, 0.0, R), (separation, 0.0, *velocity, R)) == np.inf


@pytest.mark.parametrize(
    "a, b",
    [
        # 10 apart closing at 1e-9: touch after ~1e10.
        ((0.0, 0.0, 0.0, 0.0, 0.01), (10.0, 0.013, -1e-9, 0.0, 0.01)),
        ((0.1, 0.2, 3e-10, 1e-10, 0.01), (10.3, -4.1, -7.2e-10, 5.3e-10, 0.012)),
    ],
)
def test_a_far_slow_pair_is_predicted_to_full_precision(a, b):
    reference = reference_time(a, b)
    assert reference > 1e9
    assert relative_error(pair_at_zero(a, b), reference) < 1e-15


@pytest.mark.parametrize(
    "a, b",
    [
        # Nearly touching: -b and sqrt(b^2 - ac) nearly cancel. The gap 2^-26 keeps
        # |dx|^2 exact, so any error is the root's own.
        ((0.0, 0.0, 0.0, 0.0, R), (2 * R + 2**-26, 0.0, -0.7, 0.0, R)),
        # Far off and nearly grazing: b^2 and ac nearly cancel in the discriminant.
        ((0.0, 0.0, 0.0, 0.0, 0.01), (1000.0, 0.0199, -0.7, 0.0, 0.01)),
    ],
    ids=["nearly touching", "far and grazing"],
)
def test_the_root_keeps_full_precision_where_the_textbook_formula_loses_digits(a, b):
    reference = reference_time(a, b)
    # The case is a hard one: the textbook formula loses at least 4 digits...
    assert relative_error(naive_time(a, b), reference) > 1e-12
    # ...and the kernel none.
    assert relative_error(pair_at_zero(a, b), reference) < 1e-15


# ---- cross_time ----

CELL = 0.25  # cells of a 4 x 4 grid over the unit box; a power of two, so boundaries are exact


def grid_with_one_disc(x, y, vx, vy, cx, cy, t=0.0):
    """disc, event, params for one disc labelled with cell (cx, cy) of a 4 x 4 grid."""
    st = allocate(1, 16)
    st.params[0]["cell_width"] = st.params[0]["cell_height"] = CELL
    st.params[0]["ncx"] = st.params[0]["ncy"] = 4
    st.disc["x"][0], st.disc["y"][0], st.disc["vx"][0], st.disc["vy"][0], st.disc["t"][0] = x, y, vx, vy, t
    st.event["cx"][0], st.event["cy"][0] = cx, cy
    return st.disc, st.event, st.params


SIDE_LEFT, SIDE_RIGHT, SIDE_DOWN, SIDE_UP = 0, 1, 2, 3


@pytest.mark.parametrize(
    "velocity, side, boundary",
    [
        ((0.5, 0.0), SIDE_RIGHT, 0.5),
        ((-0.5, 0.0), SIDE_LEFT, 0.25),
        ((0.0, 0.25), SIDE_UP, 0.75),
        ((0.0, -2.0), SIDE_DOWN, 0.5),
        # Diagonal: the nearer side in time wins (y: 0.0625 / 0.25 before x: 0.125 / 0.25).
        ((0.25, 0.25), SIDE_UP, 0.75),
    ],
    ids=["right", "left", "up", "down", "diagonal"],
)
def test_a_disc_leaves_its_cell_when_its_centre_reaches_the_side_it_heads_for(velocity, side, boundary):
    # Cell (1, 2) spans [0.25, 0.5] x [0.5, 0.75]; the position is at local time 1.5.
    x, y, t0 = 0.375, 0.6875, 1.5
    t, leaves_by = cross_time(*grid_with_one_disc(x, y, *velocity, cx=1, cy=2, t=t0), 0, None, None, None)
    assert leaves_by == side
    # Dyadic inputs: the centre is on the boundary exactly at the returned engine time.
    coordinate, speed = (x, velocity[0]) if side in (SIDE_LEFT, SIDE_RIGHT) else (y, velocity[1])
    assert coordinate + speed * (t - t0) == boundary


def test_a_disc_at_rest_never_leaves_its_cell():
    t, _ = cross_time(*grid_with_one_disc(0.375, 0.6875, 0.0, 0.0, cx=1, cy=2), 0, None, None, None)
    assert t == np.inf


@pytest.mark.parametrize("velocity", [(1.0, 0.0), (0.0, 1.0), (1.0, 1.0)])
def test_a_disc_heading_out_of_the_box_meets_no_cell_side(velocity):
    # Corner cell (3, 3): past its outer sides is the wall, which turns the disc first.
    t, _ = cross_time(*grid_with_one_disc(0.875, 0.875, *velocity, cx=3, cy=3), 0, None, None, None)
    assert t == np.inf


@pytest.mark.parametrize(
    "x, y, vx, vy, side",
    [
        (np.nextafter(0.5, 1.0), 0.6, 1e-6, 0.0, SIDE_RIGHT),
        (np.nextafter(0.25, 0.0), 0.6, -1e-6, 0.0, SIDE_LEFT),
        (0.3, np.nextafter(0.75, 1.0), 0.0, 1e-6, SIDE_UP),
        (0.3, np.nextafter(0.5, 0.0), 0.0, -1e-6, SIDE_DOWN),
    ],
)
def test_a_centre_a_hair_past_its_side_leaves_now_not_in_the_past(x, y, vx, vy, side):
    # Still labelled cell (1, 2), as round-off can leave it after a collision.
    # Slow, so the unclamped time (1e-10 before t0) would not round back to t0.
    t0 = 2.0
    t, leaves_by = cross_time(*grid_with_one_disc(x, y, vx, vy, cx=1, cy=2, t=t0), 0, None, None, None)
    assert t == t0
    assert leaves_by == side
