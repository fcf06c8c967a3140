"""The event loop: pop the earliest event, check it is still valid, advance the
discs it involves, apply the law, predict again. Everything runs in Numba.

Each disc holds one scheduled pair/wall event and its next cell crossing; the
queue holds the earlier of the two. A pair event is stale once its partner's
counter has moved on; the disc is then predicted afresh.
"""

import numpy as np

from .cells import (
    cell_insert,
    cell_order,
    cell_remove,
    cells_build,
    cells_link,
    cross_time,
)
from .collide import advance_disc, collide_pair, collide_wall
from .jit import kernel
from .predict import predict, scan_cells, schedule
from .queue import queue_build
from .state import (
    C_CROSS,
    C_EVENTS,
    C_PAIR,
    C_SINCE_SORT,
    C_SORTS,
    C_STALE,
    C_WALL,
    EV_PAIR,
    EV_WALL,
    K_BASE,
    K_KE,
    K_NOW,
    Q_NCX,
    Q_SORT_INTERVAL,
    T_LAST,
    T,
)

# Why advance() returned.
STOP_TIME, STOP_COLLISIONS, STOP_ENERGY, STOP_MAX_EVENTS, STOP_NO_EVENTS, STOP_LOG_FULL = range(6)


@kernel
def initialize(st):
    """List discs in cells and predict every disc's first event (engine time 0)."""
    cells_build(st.disc, st.cell, st.head, st.nxt, st.prv, st.fpar, st.ipar)
    queue_build(st.tree_t, st.tree_i, np.full(st.disc.shape[0], np.inf))
    for i in range(st.disc.shape[0]):
        predict(st, i, 0.0)


@kernel
def cross_cell(st, i, now):
    """Disc i's centre leaves its cell: move it to the next cell and look for
    partners in the row or column of cells that just came into reach."""
    advance_disc(st.disc, i, now)
    ncx = st.ipar[Q_NCX]
    side = st.cross_dir[i]
    if side == 0:
        c = st.cell[i] - 1
    elif side == 1:
        c = st.cell[i] + 1
    elif side == 2:
        c = st.cell[i] - ncx
    else:
        c = st.cell[i] + ncx
    cell_remove(st.head, st.nxt, st.prv, st.cell, i)
    cell_insert(st.head, st.nxt, st.prv, st.cell, i, c)
    cx = c % ncx
    cy = c // ncx
    if side == 0:
        scan_cells(st, i, now, cx - 1, cx - 1, cy - 1, cy + 1)
    elif side == 1:
        scan_cells(st, i, now, cx + 1, cx + 1, cy - 1, cy + 1)
    elif side == 2:
        scan_cells(st, i, now, cx - 1, cx + 1, cy - 1, cy - 1)
    else:
        scan_cells(st, i, now, cx - 1, cx + 1, cy + 1, cy + 1)
    st.cross_t[i], st.cross_dir[i] = cross_time(st.disc, st.cell, st.fpar, st.ipar, i)
    schedule(st, i)


@kernel
def rebase_and_sort(st):
    """Bring every disc to the current time, restart the engine clock at 0, and
    renumber discs cell by cell so that neighbours sit close in memory.

    Re-basing keeps times small so that precision does not decay on long runs;
    the order keeps cache misses down at large N. Scheduled events stay valid:
    their times shift with the clock and their partners are renumbered.
    """
    now = st.clock[K_NOW]
    disc = st.disc
    n = disc.shape[0]
    for i in range(n):
        advance_disc(disc, i, now)
        disc[i, T] = 0.0
        disc[i, T_LAST] -= now
        st.ev_t[i] -= now
        st.cross_t[i] -= now
    st.clock[K_BASE] += now
    st.clock[K_NOW] = 0.0

    order = cell_order(st.head, st.nxt)
    new_index = np.empty(n, np.int32)
    for k in range(n):
        new_index[order[k]] = k
    disc[:] = disc[order]
    for a in (st.ev_t, st.cross_t):
        a[:] = a[order]
    for a in (st.counter, st.ev_count):
        a[:] = a[order]
    for a in (st.ev_partner, st.cell, st.ident, st.species):
        a[:] = a[order]
    for a in (st.ev_kind, st.cross_dir):
        a[:] = a[order]
    for k in range(n):
        if st.ev_kind[k] == EV_PAIR:
            st.ev_partner[k] = new_index[st.ev_partner[k]]
    cells_link(st.cell, st.head, st.nxt, st.prv)
    queue_build(st.tree_t, st.tree_i, np.minimum(st.ev_t, st.cross_t))
    st.counts[C_SINCE_SORT] = 0
    st.counts[C_SORTS] += 1


@kernel
def advance(st, log, t_stop, pair_target, ke_target, max_events):
    """Process events in time order until the first stop condition.

    t_stop is on the engine clock; pair_target is a total number of pair
    collisions; ke_target a kinetic energy; max_events a number of events of
    any kind in this call. Returns one of the STOP_ codes.
    """
    counts = st.counts
    done = 0
    logging = log.t.shape[0] > 0
    while True:
        if done >= max_events:
            return STOP_MAX_EVENTS
        t = st.tree_t[1]
        if t == np.inf:
            return STOP_NO_EVENTS
        if t > t_stop:
            st.clock[K_NOW] = t_stop
            return STOP_TIME
        i = st.tree_i[1]
        st.clock[K_NOW] = t
        done += 1
        counts[C_EVENTS] += 1
        counts[C_SINCE_SORT] += 1
        collided = False
        if st.cross_t[i] < st.ev_t[i]:
            counts[C_CROSS] += 1
            cross_cell(st, i, t)
        elif st.ev_kind[i] == EV_PAIR:
            j = st.ev_partner[i]
            if st.counter[j] != st.ev_count[i]:
                counts[C_STALE] += 1
                advance_disc(st.disc, i, t)
                predict(st, i, t)
            else:
                advance_disc(st.disc, i, t)
                advance_disc(st.disc, j, t)
                collide_pair(st, log, i, j, t)
                st.counter[i] += 1
                st.counter[j] += 1
                counts[C_PAIR] += 1
                predict(st, i, t)
                predict(st, j, t)
                collided = True
        elif st.ev_kind[i] == EV_WALL:
            advance_disc(st.disc, i, t)
            collide_wall(st, log, i, st.ev_partner[i], t)
            st.counter[i] += 1
            counts[C_WALL] += 1
            predict(st, i, t)
            collided = True

        if collided:
            if counts[C_PAIR] >= pair_target:
                return STOP_COLLISIONS
            if st.clock[K_KE] <= ke_target:
                return STOP_ENERGY
            if logging and log.n[0] >= log.t.shape[0]:
                return STOP_LOG_FULL
        interval = st.ipar[Q_SORT_INTERVAL]
        if interval > 0 and counts[C_SINCE_SORT] >= interval:
            shift = st.clock[K_NOW]
            rebase_and_sort(st)
            t_stop -= shift
