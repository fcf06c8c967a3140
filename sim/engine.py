"""The event loop: pop the earliest event, check it is still valid, advance the
discs it involves, apply the law, predict again. Everything runs in Numba.

Each disc holds one scheduled pair/wall event and its next cell crossing; the
queue holds the earlier of the two. A pair event is stale once its partner's
counter has moved on; the disc is then predicted afresh.
"""

import numpy as np

from .cells import cell_insert, cell_order, cell_remove, cells_build, cells_link, cross_time
from .collide import advance_disc, collide_pair, collide_wall
from .jit import inline_kernel, kernel
from .predict import nearest_pair, on_ring, predict, wall_time
from .queue import queue_build, queue_update
from .state import (
    C_CROSS,
    C_EVENTS,
    C_LOGGED,
    C_PAIR,
    C_SINCE_SORT,
    C_SORTS,
    C_STALE,
    C_WALL,
    EV_PAIR,
    EV_WALL,
    F_IMPULSE,
    F_PX,
    F_PY,
    F_TIME,
    G_I,
    G_J,
    G_KIND,
    I_COUNT,
    I_KIND,
    I_PARTNER,
    I_SIDE,
    K_BASE,
    K_KE,
    K_NOW,
    L_CELL,
    LOG_PAIR,
    LOG_WALL,
    Q_NCX,
    Q_SORT_INTERVAL,
    S_CROSS,
    S_EVENT,
    T_LAST,
    T,
)

# Why advance() returned.
STOP_TIME, STOP_COLLISIONS, STOP_ENERGY, STOP_MAX_EVENTS, STOP_NO_EVENTS, STOP_LOG_FULL = range(6)


@kernel
def initialize(st):
    """List discs in cells and predict every disc's first event (engine time 0)."""
    cells_build(st.disc, st.head, st.links, st.fpar, st.ipar)
    queue_build(st.tree_t, st.tree_i, np.full(st.disc.shape[0], np.inf))
    for i in range(st.disc.shape[0]):
        predict(st.disc, st.head, st.links, st.sched, st.info, st.counter, st.tree_t, st.tree_i,
                st.fpar, st.ipar, i, 0.0)


@inline_kernel
def cross_cell(disc, head, links, sched, info, counter, tree_t, tree_i, fpar, ipar, i, now):
    """Disc i's centre leaves its cell: move it to the next cell and look for
    a wall (in the outer ring) and partners in the row or column of cells that
    just came into reach, earlier than its scheduled event."""
    advance_disc(disc, i, now)
    ncx = ipar[Q_NCX]
    side = info[i, I_SIDE]
    c = links[i, L_CELL]
    if side == 0:
        c -= 1
    elif side == 1:
        c += 1
    elif side == 2:
        c -= ncx
    else:
        c += ncx
    cell_remove(head, links, i)
    cell_insert(head, links, i, c)
    cx = c % ncx
    cy = c // ncx
    best = sched[i, S_EVENT]
    if on_ring(ipar, cx, cy):
        t_wall, wall = wall_time(disc, fpar, i)
        if t_wall < best:
            best = t_wall
            info[i, I_KIND] = EV_WALL
            info[i, I_PARTNER] = wall
    # The new row or column of neighbour cells, on the side the disc moved to.
    if side == 0:
        x0, x1, y0, y1 = cx - 1, cx - 1, cy - 1, cy + 1
    elif side == 1:
        x0, x1, y0, y1 = cx + 1, cx + 1, cy - 1, cy + 1
    elif side == 2:
        x0, x1, y0, y1 = cx - 1, cx + 1, cy - 1, cy - 1
    else:
        x0, x1, y0, y1 = cx - 1, cx + 1, cy + 1, cy + 1
    dt, j = nearest_pair(disc, head, links, ipar, i, now, best - now, x0, x1, y0, y1)
    if j >= 0:
        best = now + dt
        info[i, I_KIND] = EV_PAIR
        info[i, I_PARTNER] = j
        info[i, I_COUNT] = counter[j]
    t_cross, side = cross_time(disc, links, fpar, ipar, i)
    sched[i, S_EVENT] = best
    sched[i, S_CROSS] = t_cross
    info[i, I_SIDE] = side
    queue_update(tree_t, tree_i, i, min(best, t_cross))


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
        st.sched[i, S_EVENT] -= now
        st.sched[i, S_CROSS] -= now
    st.clock[K_BASE] += now
    st.clock[K_NOW] = 0.0

    order = cell_order(st.head, st.links)
    new_index = np.empty(n, np.int64)
    for k in range(n):
        new_index[order[k]] = k
    disc[:] = disc[order]
    st.sched[:] = st.sched[order]
    st.info[:] = st.info[order]
    st.links[:] = st.links[order]
    for a in (st.counter, st.ident, st.species):
        a[:] = a[order]
    for k in range(n):
        if st.info[k, I_KIND] == EV_PAIR:
            st.info[k, I_PARTNER] = new_index[st.info[k, I_PARTNER]]
    cells_link(st.head, st.links)
    queue_build(st.tree_t, st.tree_i, np.minimum(st.sched[:, S_EVENT], st.sched[:, S_CROSS]))
    st.counts[C_SINCE_SORT] = 0
    st.counts[C_SORTS] += 1


@inline_kernel
def log_event(logf, logi, k, t, kind, i, j, contact):
    logf[k, F_TIME] = t
    logf[k, F_PX] = contact[0]
    logf[k, F_PY] = contact[1]
    logf[k, F_IMPULSE] = contact[2]
    logi[k, G_KIND] = kind
    logi[k, G_I] = i
    logi[k, G_J] = j


@kernel
def advance(st, logf, logi, t_stop, pair_target, ke_target, max_events):
    """Process events in time order until the first stop condition.

    t_stop is on the engine clock; pair_target is a total number of pair
    collisions; ke_target a kinetic energy; max_events a number of events of
    any kind in this call. Collisions are logged to (logf, logi) while they
    have room. Returns one of the STOP_ codes.
    """
    # The state's arrays, taken out once: each read of a named tuple's field
    # costs a reference-count update in Numba. Counters live in locals (LLVM
    # keeps them in registers) and are written back on the way out.
    disc, sched, info, counter, links, head = st.disc, st.sched, st.info, st.counter, st.links, st.head
    tree_t, tree_i, fpar, ipar, counts, clock = st.tree_t, st.tree_i, st.fpar, st.ipar, st.counts, st.clock
    ident = st.ident
    capacity = logf.shape[0]
    interval = ipar[Q_SORT_INTERVAL]
    n_pair = counts[C_PAIR]
    n_wall = counts[C_WALL]
    n_cross = counts[C_CROSS]
    n_stale = counts[C_STALE]
    since_sort = counts[C_SINCE_SORT]
    logged = counts[C_LOGGED]
    done = 0
    code = STOP_MAX_EVENTS
    while done < max_events:
        t = tree_t[1]
        if t == np.inf:
            code = STOP_NO_EVENTS
            break
        if t > t_stop:
            clock[K_NOW] = t_stop
            code = STOP_TIME
            break
        i = tree_i[1]
        clock[K_NOW] = t
        done += 1
        since_sort += 1
        if sched[i, S_CROSS] < sched[i, S_EVENT]:
            n_cross += 1
            cross_cell(disc, head, links, sched, info, counter, tree_t, tree_i, fpar, ipar, i, t)
        elif info[i, I_KIND] == EV_PAIR:
            j = info[i, I_PARTNER]
            advance_disc(disc, i, t)
            if counter[j] != info[i, I_COUNT]:
                n_stale += 1
                predict(disc, head, links, sched, info, counter, tree_t, tree_i, fpar, ipar, i, t)
            else:
                advance_disc(disc, j, t)
                contact = collide_pair(disc, fpar, counts, clock, i, j, t)
                counter[i] += 1
                counter[j] += 1
                n_pair += 1
                predict(disc, head, links, sched, info, counter, tree_t, tree_i, fpar, ipar, i, t)
                predict(disc, head, links, sched, info, counter, tree_t, tree_i, fpar, ipar, j, t)
                if capacity > 0:
                    log_event(logf, logi, logged, t + clock[K_BASE], LOG_PAIR, ident[i], ident[j], contact)
                    logged += 1
                if n_pair >= pair_target:
                    code = STOP_COLLISIONS
                    break
                if clock[K_KE] <= ke_target:
                    code = STOP_ENERGY
                    break
                if logged >= capacity > 0:
                    code = STOP_LOG_FULL
                    break
        elif info[i, I_KIND] == EV_WALL:
            advance_disc(disc, i, t)
            wall = info[i, I_PARTNER]
            contact = collide_wall(disc, fpar, counts, clock, i, wall, t)
            counter[i] += 1
            n_wall += 1
            predict(disc, head, links, sched, info, counter, tree_t, tree_i, fpar, ipar, i, t)
            if capacity > 0:
                log_event(logf, logi, logged, t + clock[K_BASE], LOG_WALL, ident[i], wall, contact)
                logged += 1
            if clock[K_KE] <= ke_target:
                code = STOP_ENERGY
                break
            if logged >= capacity > 0:
                code = STOP_LOG_FULL
                break
        if interval > 0 and since_sort >= interval:
            shift = clock[K_NOW]
            rebase_and_sort(st)
            since_sort = 0
            t_stop -= shift
    counts[C_EVENTS] += done
    counts[C_PAIR] = n_pair
    counts[C_WALL] = n_wall
    counts[C_CROSS] = n_cross
    counts[C_STALE] = n_stale
    counts[C_SINCE_SORT] = since_sort
    counts[C_LOGGED] = logged
    return code
