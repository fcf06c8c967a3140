"""The engine's state: flat arrays in a named tuple, shared by every kernel.

What a pair prediction reads of a neighbour (position, velocity, local time,
radius, link to the next disc of its cell, collision counter) sits in one 64-byte record
of ``disc``, and what an event needs of a disc in one record of ``event``: at
large N each cache line touched costs more than the arithmetic. Positions are
kept at each disc's own local time ``disc["t"]``; nothing is moved unless it
takes part in an event or the state is read.

Hot kernels take the arrays they need as arguments: in Numba, every read of a
named tuple's field costs a reference-count update, far more than the physics.
"""

import mmap
from collections import namedtuple

import numpy as np

from .flight import flown
from .jit import inline_kernel
from .queue import tree_levels

DISC = np.dtype(
    [
        ("x", "f8"),
        ("y", "f8"),
        ("vx", "f8"),
        ("vy", "f8"),
        ("t", "f8"),  # local time of the position
        ("r", "f8"),  # radius
        ("next", "i8"),  # next disc listed in the same cell, -1 at the end
        ("counter", "i8"),  # number of velocity changes: partners read it to spot stale events
    ],
    align=True,
)

EVENT = np.dtype(
    [
        ("t", "f8"),  # time of the next pair or wall event
        ("t_cross", "f8"),  # time the centre leaves its cell
        ("partner", "i8"),  # partner disc, or wall id
        ("count", "i8"),  # partner's counter when the event was predicted
        ("cell", "i8"),  # the cell the disc is listed in, cy * ncx + cx
        ("m", "f8"),  # mass: a collision reads it, in the block it already fetched
        ("kind", "i4"),  # EV_NONE, EV_PAIR or EV_WALL
        ("side", "i4"),  # side of the cell it leaves by: 0 -x, 1 +x, 2 -y, 3 +y
        # The cell's column and row, kept beside its index: recovering them with
        # an integer division took about 15 cycles, several times per event.
        ("cx", "i4"),
        ("cy", "i4"),
    ],
    align=True,
)

# From this many discs on, the state (about 170 bytes a disc) outgrows the 2 MB
# second-level cache and the event loop prefetches what each event will read.
# Below it everything is in cache already, and prefetching only costs
# instructions: 8 % of those of a collision at 4 096 discs, packing 0.7.
PREFETCH_FROM = 16_384


@inline_kernel
def prefetching(disc):
    """Whether the event loop prefetches, for a state of disc.shape[0] discs."""
    return disc.shape[0] >= PREFETCH_FROM


# A disc and its event side by side in one 128-byte block (see allocate), and
# the two views of such blocks the kernels work on.
PAIR = np.dtype([("disc", DISC), ("event", EVENT)], align=True)


def _within(dtype, offset, itemsize):
    """`dtype`'s fields, `offset` bytes into records of `itemsize` bytes."""
    return np.dtype(
        {
            "names": dtype.names,
            "formats": [dtype.fields[f][0] for f in dtype.names],
            "offsets": [offset + dtype.fields[f][1] for f in dtype.names],
            "itemsize": itemsize,
        }
    )


DISC_IN_PAIR = _within(DISC, PAIR.fields["disc"][1], PAIR.itemsize)
EVENT_IN_PAIR = _within(EVENT, PAIR.fields["event"][1], PAIR.itemsize)

# What a disc's scheduled event (event["kind"]) is; a cell crossing is kept apart.
EV_NONE, EV_PAIR, EV_WALL = 0, 1, 2

# Walls, as stored in event["partner"] for wall events: x = 0, x = Lx, y = 0, y = Ly.
WALL_LEFT, WALL_RIGHT, WALL_BOTTOM, WALL_TOP = 0, 1, 2, 3

# One record each (arrays of length 1, read as params[0].xi in the kernels):
# the run's fixed parameters, its counters, and its clock with the sums that
# run along with it (energy, impulses).
PARAMS = np.dtype(
    [
        ("lx", "f8"),
        ("ly", "f8"),  # the box's sides
        ("xi", "f8"),
        ("xi_wall", "f8"),  # restitution of pair and wall collisions
        ("tc", "f8"),  # the TC model's contact duration (0: off)
        ("cell_width", "f8"),
        ("cell_height", "f8"),
        ("ncx", "i8"),
        ("ncy", "i8"),  # cells along x and y
        ("sort_interval", "i8"),  # events between re-basings (0: never)
        ("lookahead", "i8"),  # tree levels searched for the next event to prefetch (0: none)
        # Read only by the kernels compiled for them (sim.flight, sim.field, sim.driven, collide's wall law):
        ("gx", "f8"),
        ("gy", "f8"),  # uniform gravity
        ("wall_kT", "f8", (4,)),  # each wall's temperature (as kT), in WALL_ order; 0: a plain wall
        ("seed", "u8"),  # the key of a thermal wall's draws (sim.draws)
        ("floor_amplitude", "f8"),
        ("floor_omega", "f8"),  # the floor at y = A sin(w t); A = 0: at rest
        ("floor_phase", "f8"),  # w times the clock's base, modulo 2 pi: the floor's phase at engine time 0
    ]
)
# The parameters' record as saving's versions 1 and 2 wrote it, before gravity and driven walls.
PARAMS_2 = np.dtype(PARAMS.descr[: PARAMS.names.index("gx")])
COUNTS = np.dtype(
    [
        (name, "i8")
        for name in (
            "events",
            "pair",
            "wall",
            "cross",
            "stale",
            "tc_elastic",  # collisions the TC model made elastic
            "since_sort",
            "sorts",  # events since the last re-basing, and re-basings
            "logged",  # rows of the event log filled
            "window",  # events in the current window of the stall check
        )
    ]
)
# Times inside the engine are measured from `base`; absolute time is base + now.
# Re-basing keeps `now` small.
CLOCK = np.dtype(
    [
        ("now", "f8"),
        ("base", "f8"),
        ("kinetic_energy", "f8"),
        ("wall_impulse", "f8"),
        ("virial", "f8"),
        ("overlap", "f8"),  # the largest overlap seen at a pair collision, over the contact distance
        ("window_start", "f8"),  # absolute time when the current window of the stall check began
    ]
)

# Event kinds in the event log handed to recorders.
LOG_PAIR, LOG_WALL = 0, 1

State = namedtuple(
    "State",
    [
        "disc",  # (N,) DISC records
        "event",  # (N,) EVENT records
        "last_collision",  # (N,) float64: time of each disc's last collision (what only the TC model reads)
        "head",  # (ncells,) int32: first disc in each cell, -1 if empty (int32: more cells per cache line)
        "tree_t",  # float64: tournament tree of event times (sim.queue)
        "tree_i",  # int64: disc that wins each node of the tree
        "tree_off",  # int64: where each level of the tree starts, root first
        "ident",  # (N,) int64: the caller's index of each disc (discs are kept in cell order)
        "image",  # (N, 2) int64: times each disc has wrapped across a periodic seam, +1 towards +x (+y)
        "params",  # (1,) PARAMS
        "counts",  # (1,) COUNTS
        "clock",  # (1,) CLOCK
    ],
)

# The event log handed to recorders: one row per collision, in time order,
# filled up to State.counts[0].logged.
# logf columns: absolute time, contact point x, y, size of the normal impulse.
# logi columns: LOG_PAIR or LOG_WALL, caller's index of disc i, of partner j (or the wall id).
F_TIME, F_PX, F_PY, F_IMPULSE = range(4)
G_KIND, G_I, G_J = range(3)


def empty_log(capacity):
    """Arrays for an event log of `capacity` rows (0 switches logging off)."""
    return np.empty((capacity, 4)), np.empty((capacity, 3), np.int64)


HUGE_PAGE = 2 << 20


def records(n, dtype):
    """n zeroed records of `dtype`, starting on a 128-byte boundary (so each
    64-byte record sits in one cache line, each 128-byte one in an aligned pair).

    Arrays of a huge page or more are mapped on their own and offered huge
    pages: the event loop reads discs all over memory, and with 4 kB pages
    nearly every such read also misses the TLB (at N = 10^6 the state spans
    50 000 pages; in 2 MB pages, 100)."""
    size = n * dtype.itemsize
    if size < HUGE_PAGE or not hasattr(mmap, "MADV_HUGEPAGE"):
        raw = np.zeros(size + 128, np.uint8)
        skip = -raw.ctypes.data % 128  # 128: a disc's and its event's lines make one aligned pair
        return raw[skip : skip + size].view(dtype)
    # Private (shared anonymous memory gets no huge pages), zeroed, with room to
    # start on a huge-page boundary.
    region = mmap.mmap(-1, size + HUGE_PAGE, flags=mmap.MAP_PRIVATE | mmap.MAP_ANONYMOUS)
    raw = np.frombuffer(region, np.uint8)
    skip = -raw.ctypes.data % HUGE_PAGE
    region.madvise(mmap.MADV_HUGEPAGE, skip, size)
    return raw[skip : skip + size].view(dtype)


def allocate(n, ncells):
    """Arrays for `n` discs and `ncells` cells."""
    if n >= 2**31:
        raise ValueError(f"at most 2^31 - 1 discs (cell lists hold int32 indices), got {n}")
    tree_off, tree_size = tree_levels(n)
    # A disc's record and its event's share one 128-byte block: the memory
    # system fetches the two lines of such a block together, so the popped
    # disc's event and its disc record cost one miss.
    pair = records(n, PAIR)
    disc, event = pair.view(DISC_IN_PAIR), pair.view(EVENT_IN_PAIR)
    disc["next"] = -1
    event["t"] = event["t_cross"] = np.inf
    event["partner"] = -1
    tree_t = records(tree_size, np.dtype(np.float64))
    tree_t[:] = np.inf
    head = records(ncells, np.dtype(np.int32))
    head[:] = -1
    return State(
        disc=disc,
        event=event,
        last_collision=records(n, np.dtype(np.float64)),
        head=head,
        tree_t=tree_t,
        tree_i=records(tree_size, np.dtype(np.int64)),
        tree_off=tree_off,
        ident=np.arange(n, dtype=np.int64),
        image=np.zeros((n, 2), np.int64),
        params=np.zeros(1, PARAMS),
        counts=np.zeros(1, COUNTS),
        clock=np.zeros(1, CLOCK),
    )


def caller_order(values, ident):
    """Per-disc `values` in the engine's order, put back in the caller's (`ident`)."""
    out = np.empty_like(values)
    out[ident] = values
    return out


def discs_at(disc, params, ident, now, periods, gravity=None):
    """(positions, velocities), (N, 2) each, of the discs at engine time `now`, in the caller's order
    (`ident`), each moved on along its flight (flight.flown; under `gravity`, the kernels' flag, on its
    parabola), the positions folded into [0, L) on each periodic axis (`periods`: L, or None for walls;
    sim.boundary): a disc's coordinate wraps at the seam exactly, and round-off may leave it an ulp past."""
    positions, velocities = flown(disc, params, ident, now, gravity)
    for axis, period in enumerate(periods):
        if period is not None:
            positions[:, axis] = fold(positions[:, axis], period)
    return positions, velocities


def fold(values, period):
    """Coordinates folded into [0, period): np.mod gives the period itself for
    a coordinate an ulp below 0, which is 0 here."""
    folded = np.mod(values, period)
    return np.where(folded >= period, 0.0, folded)


def nbytes(state):
    """Memory held by the state's arrays (disc and event views of one block counted once)."""
    return sum(a.nbytes for a in state) - state.event.nbytes // 2 - state.disc.nbytes // 2
