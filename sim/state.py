"""The engine's state: flat arrays in a named tuple, shared by every kernel.

Each disc's hot data (what a pair prediction reads) sits in one 64-byte row of
``disc`` so that checking a neighbour costs one cache line. Positions are kept
at each disc's own local time ``disc[:, T]``; nothing is moved unless it takes
part in an event or the state is read.

Hot kernels take the arrays they need as arguments: in Numba, every read of a
named tuple's field costs a reference-count update, far more than the physics.
"""

from collections import namedtuple

import numpy as np

# Columns of State.disc.
X, Y, VX, VY, T, R, M, T_LAST = range(8)
DISC_COLUMNS = 8

# Columns of State.sched, State.info and State.links.
S_EVENT, S_CROSS = 0, 1
I_KIND, I_PARTNER, I_COUNT, I_SIDE = range(4)
L_CELL, L_NEXT, L_PREV = range(3)

# What a disc's scheduled event (info[:, I_KIND]) is; a cell crossing is kept apart.
EV_NONE, EV_PAIR, EV_WALL = 0, 1, 2

# Walls, as stored in info[:, I_PARTNER] for wall events: x = 0, x = Lx, y = 0, y = Ly.
WALL_LEFT, WALL_RIGHT, WALL_BOTTOM, WALL_TOP = 0, 1, 2, 3

# Slots of State.counts (int64).
C_EVENTS, C_PAIR, C_WALL, C_CROSS, C_STALE, C_TC, C_SINCE_SORT, C_SORTS, C_LOGGED = range(9)
N_COUNTS = 9

# Slots of State.clock (float64). Times inside the engine are measured from
# `base`; absolute time is base + now. Re-basing keeps `now` small.
# K_OVERLAP: the largest overlap seen at a pair collision, relative to the contact distance.
K_NOW, K_BASE, K_KE, K_WALL_IMPULSE, K_VIRIAL, K_OVERLAP = range(6)
N_CLOCK = 6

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
        "disc",     # (N, 8) float64: x, y, vx, vy, local time, radius, mass, last collision time
        "sched",    # (N, 2) float64: time of the next pair or wall event, time of leaving the cell
        "info",     # (N, 4) int64: event kind, partner (disc or wall), partner's counter, side of exit
        "counter",  # (N,) int64: number of velocity changes of each disc
        "links",    # (N, 3) int64: cell, next and previous disc in the same cell (-1: none)
        "head",     # (ncells,) int64: first disc in each cell, -1 if empty
        "tree_t",   # (2P,) float64: tournament tree of event times
        "tree_i",   # (2P,) int64: disc that wins each node of the tree
        "ident",    # (N,) int64: the caller's index of each disc (discs are kept in cell order)
        "species",  # (N,) int64: species label
        "fpar",     # (N_FPAR,) float64
        "ipar",     # (N_IPAR,) int64
        "counts",   # (N_COUNTS,) int64
        "clock",    # (N_CLOCK,) float64
    ],
)

# The event log handed to recorders: one row per collision, in time order,
# filled up to State.counts[C_LOGGED].
# logf columns: absolute time, contact point x, y, size of the normal impulse.
# logi columns: LOG_PAIR or LOG_WALL, caller's index of disc i, of partner j (or the wall id).
F_TIME, F_PX, F_PY, F_IMPULSE = range(4)
G_KIND, G_I, G_J = range(3)


def empty_log(capacity):
    """Arrays for an event log of `capacity` rows (0 switches logging off)."""
    return np.empty((capacity, 4)), np.empty((capacity, 3), np.int64)


def allocate(n, ncells, leaves):
    """Arrays for `n` discs, `ncells` cells and a tree with `leaves` leaves."""
    return State(
        disc=np.zeros((n, DISC_COLUMNS)),
        sched=np.full((n, 2), np.inf),
        info=np.zeros((n, 4), np.int64),
        counter=np.zeros(n, np.int64),
        links=np.full((n, 3), -1, np.int64),
        head=np.full(ncells, -1, np.int64),
        tree_t=np.full(2 * leaves, np.inf),
        tree_i=np.zeros(2 * leaves, np.int64),
        ident=np.arange(n, dtype=np.int64),
        species=np.zeros(n, np.int64),
        fpar=np.zeros(N_FPAR),
        ipar=np.zeros(N_IPAR, np.int64),
        counts=np.zeros(N_COUNTS, np.int64),
        clock=np.zeros(N_CLOCK),
    )


def nbytes(state):
    """Memory held by the state's arrays."""
    return sum(a.nbytes for a in state)
