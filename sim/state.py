"""The engine's state: flat arrays in two named tuples, shared by every kernel.

Each disc's hot data (what a pair prediction reads) sits in one 64-byte row of
``disc`` so that checking a neighbour costs one cache line. Positions are kept
at each disc's own local time ``disc[:, T]``; nothing is moved unless it takes
part in an event or the state is read.
"""

from collections import namedtuple

import numpy as np

# Columns of State.disc.
X, Y, VX, VY, T, R, M, T_LAST = range(8)
DISC_COLUMNS = 8

# What a disc's scheduled event (State.ev_kind) is; a cell crossing is kept apart.
EV_NONE, EV_PAIR, EV_WALL = 0, 1, 2

# Walls, as stored in State.ev_partner for wall events: x = 0, x = Lx, y = 0, y = Ly.
WALL_LEFT, WALL_RIGHT, WALL_BOTTOM, WALL_TOP = 0, 1, 2, 3

# Slots of State.counts (int64).
C_EVENTS, C_PAIR, C_WALL, C_CROSS, C_STALE, C_TC, C_SINCE_SORT, C_SORTS = range(8)
N_COUNTS = 8

# Slots of State.clock (float64). Times inside the engine are measured from
# `base`; absolute time is base + now. Re-basing keeps `now` small.
K_NOW, K_BASE, K_KE, K_WALL_IMPULSE, K_VIRIAL = range(5)
N_CLOCK = 5

# Slots of State.fpar (float64) and State.ipar (int64): fixed run parameters.
P_LX, P_LY, P_XI, P_XI_WALL, P_TC, P_CELL_W, P_CELL_H = range(7)
N_FPAR = 7
Q_NCX, Q_NCY, Q_LEAVES, Q_SORT_INTERVAL = range(4)
N_IPAR = 4

# Event kinds in the event log handed to recorders.
LOG_PAIR, LOG_WALL = 0, 1

State = namedtuple(
    "State",
    [
        "disc",        # (N, 8) float64: x, y, vx, vy, local time, radius, mass, last collision time
        "counter",     # (N,) int64: number of velocity changes of each disc
        "ev_t",        # (N,) float64: time of the disc's next pair or wall event
        "ev_kind",     # (N,) int8: EV_NONE, EV_PAIR or EV_WALL
        "ev_partner",  # (N,) int32: partner disc, or wall id
        "ev_count",    # (N,) int64: partner's counter when the event was predicted
        "cross_t",     # (N,) float64: time the disc's centre leaves its cell
        "cross_dir",   # (N,) int8: 0 -x, 1 +x, 2 -y, 3 +y
        "cell",        # (N,) int32: cell of each disc
        "head",        # (ncells,) int32: first disc in each cell, -1 if empty
        "nxt",         # (N,) int32: next disc in the same cell
        "prv",         # (N,) int32: previous disc in the same cell
        "tree_t",      # (2P,) float64: tournament tree of event times
        "tree_i",      # (2P,) int32: disc that wins each node of the tree
        "ident",       # (N,) int32: the caller's index of each disc (discs are kept in cell order)
        "species",     # (N,) int32: species label
        "fpar",        # (N_FPAR,) float64
        "ipar",        # (N_IPAR,) int64
        "counts",      # (N_COUNTS,) int64
        "clock",       # (N_CLOCK,) float64
    ],
)

EventLog = namedtuple(
    "EventLog",
    [
        "t",        # absolute time of each logged event
        "kind",     # LOG_PAIR or LOG_WALL
        "i",        # caller's index of the (first) disc
        "j",        # caller's index of the partner disc, or the wall id
        "point",    # (cap, 2) contact point
        "impulse",  # normal impulse given to disc i (to the wall for wall events)
        "n",        # (1,) int64: number of rows filled
    ],
)


def empty_log(capacity):
    """An event log that holds up to `capacity` events (0 switches logging off)."""
    return EventLog(
        t=np.empty(capacity),
        kind=np.empty(capacity, np.int8),
        i=np.empty(capacity, np.int32),
        j=np.empty(capacity, np.int32),
        point=np.empty((capacity, 2)),
        impulse=np.empty(capacity),
        n=np.zeros(1, np.int64),
    )


def allocate(n, ncells, leaves):
    """Arrays for `n` discs, `ncells` cells and a tree with `leaves` leaves."""
    return State(
        disc=np.zeros((n, DISC_COLUMNS)),
        counter=np.zeros(n, np.int64),
        ev_t=np.full(n, np.inf),
        ev_kind=np.zeros(n, np.int8),
        ev_partner=np.full(n, -1, np.int32),
        ev_count=np.zeros(n, np.int64),
        cross_t=np.full(n, np.inf),
        cross_dir=np.zeros(n, np.int8),
        cell=np.zeros(n, np.int32),
        head=np.full(ncells, -1, np.int32),
        nxt=np.full(n, -1, np.int32),
        prv=np.full(n, -1, np.int32),
        tree_t=np.full(2 * leaves, np.inf),
        tree_i=np.zeros(2 * leaves, np.int32),
        ident=np.arange(n, dtype=np.int32),
        species=np.zeros(n, np.int32),
        fpar=np.zeros(N_FPAR),
        ipar=np.zeros(N_IPAR, np.int64),
        counts=np.zeros(N_COUNTS, np.int64),
        clock=np.zeros(N_CLOCK),
    )


def nbytes(state):
    """Memory held by the state's arrays."""
    return sum(a.nbytes for a in state)
