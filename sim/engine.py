"""The event loop: pop the earliest event, check it is still valid, advance the
discs it involves, apply the law, predict again. Everything runs in Numba.

Each disc holds one scheduled pair/wall event and its next cell crossing; the
queue holds the earlier of the two. A pair event is stale once its partner's
counter has moved on; the disc is then predicted afresh.
"""

import numpy as np

from .cells import cell_insert, cell_remove, cells_build, cross_time, prefetch_cells
from .collide import collide_pair, collide_wall
from .flight import advance_disc
from .jit import inline_kernel, kernel, prefetch, unowned
from .predict import nearest_pair, on_ring, predict, schedule, wall_time
from .queue import prefetch_path, queue_build, runner_up
from .state import (
    EV_PAIR,
    EV_WALL,
    F_IMPULSE,
    F_PX,
    F_PY,
    F_TIME,
    G_I,
    G_J,
    G_KIND,
    LOG_PAIR,
    LOG_WALL,
    prefetching,
)

# Why advance() returned. STOP_SORT: the clock is due to be re-based and the
# discs renumbered (done by the caller, then the run goes on). STOP_STALLED:
# a whole window of events left the clock where it was (inelastic collapse).
(STOP_TIME, STOP_COLLISIONS, STOP_ENERGY, STOP_MAX_EVENTS, STOP_NO_EVENTS, STOP_LOG_FULL, STOP_SORT, STOP_STALLED) = (
    range(8)
)

NOT_LOGGED = -1  # an event that changed nothing (a stale pair event)

# Events per window of the stall check, and how little the clock may advance
# in one (relative to the time) before the run is called stalled. A healthy
# run advances by about one mean free time per N events.
STALL_WINDOW = 1 << 20
STALL_ADVANCE = 1e-12


@kernel
def initialize(st, px, py, g, vibrating):
    """List discs in cells and predict every disc's first event (engine time 0),
    in a box of periods px, py (sim.boundary), under gravity g (sim.field) and
    over a vibrating floor or not (sim.driven)."""
    cells_build(st.disc, st.event, st.head, st.params)
    queue_build(st.tree_t, st.tree_i, st.tree_off, np.full(st.disc.shape[0], np.inf))
    # The arguments typed as the event loop's (unowned views, an int64 `exclude`): one compiled predict for both.
    disc, event, head, params = unowned(st.disc), unowned(st.event), unowned(st.head), unowned(st.params)
    tree_t, tree_i, tree_off = unowned(st.tree_t), unowned(st.tree_i), unowned(st.tree_off)
    for i in range(disc.shape[0]):
        predict(disc, event, head, tree_t, tree_i, tree_off, params, i, 0.0, np.int64(-1), px, py, g, vibrating)


@inline_kernel
def cross_cell(disc, event, head, tree_t, tree_i, tree_off, params, image, i, now, px, py, g, vibrating):
    """Disc i's centre leaves its cell: move it to the next cell (across a
    periodic seam: to the first or last, its coordinate shifted by the period
    and its image count stepped) and look for a wall (in the outer ring) and
    partners in the row or column of cells that just came into reach, earlier
    than its scheduled event."""
    advance_disc(disc, params, i, now, g)
    e = event[i]
    side = e.side
    # Arithmetic rather than branches on the side, which is unpredictable:
    # sides 0, 1 step along x (-1, +1), sides 2, 3 along y.
    along_x = side < 2
    step = 2 * (side & 1) - 1
    dx = step if along_x else 0
    dy = 0 if along_x else step
    cx = e.cx + dx
    cy = e.cy + dy
    # Across a periodic seam (wrap: +1 past the last cell, -1 before the first; always 0 between walls,
    # where this compiles to nothing: sim.boundary): the first or last cell, the coordinate shifted by
    # the period, the image count stepped.
    wrap_x = (px is not None) * ((cx >= params[0].ncx) - (cx < 0))
    wrap_y = (py is not None) * ((cy >= params[0].ncy) - (cy < 0))
    if wrap_x != 0:
        cx -= wrap_x * params[0].ncx
        disc[i].x -= wrap_x * params[0].lx
        image[i, 0] += wrap_x
    if wrap_y != 0:
        cy -= wrap_y * params[0].ncy
        disc[i].y -= wrap_y * params[0].ly
        image[i, 1] += wrap_y
    cell_remove(disc, event, head, i)
    cell_insert(disc, event, head, params, i, cx, cy)
    best = e.t
    t_cross, side = cross_time(disc, event, params, i, px, py, g)
    if on_ring(params, cx, cy, px, py):
        t_wall, wall = wall_time(disc, params, i, cy == 0, t_cross, px, py, g, vibrating)
        if t_wall < best:
            best = t_wall
            e.kind = EV_WALL
            e.partner = wall
    # The new row or column of neighbour cells, on the side the disc moved to.
    across_x = 1 - along_x
    x0, x1 = cx + dx - across_x, cx + dx + across_x
    y0, y1 = cy + dy - along_x, cy + dy + along_x
    dt, j = nearest_pair(disc, head, params, i, now, best - now, x0, x1, y0, y1, np.int64(-1), px, py, g)
    if j >= 0:
        best = now + dt
        e.kind = EV_PAIR
        e.partner = j
        e.count = disc[j].counter
    schedule(event, tree_t, tree_i, tree_off, i, best, t_cross, side)


@inline_kernel
def prefetch_event(disc, event, head, tree_t, tree_i, tree_off, params, k):
    """Prefetch what disc k's scheduled event will read: its partner (a wall
    id or -1 prefetches a line never read, harmlessly), the cells around it
    and its path in the tree. k's own records must be in cache or on their
    way; k = -1 (no guess) does nothing."""
    if k < 0:
        return
    e = event[k]
    prefetch(disc, e.partner)
    prefetch_cells(head, params, e.cell)
    prefetch_path(tree_t, tree_i, tree_off, k)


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
def advance(st, logf, logi, t_stop, pair_target, ke_target, max_events, px, py, g, vibrating, thermal):
    """Process events in time order until the first stop condition.

    t_stop is on the engine clock; pair_target is a total number of pair
    collisions; ke_target a kinetic energy; max_events a number of events of
    any kind in this call; px, py the box's periods (sim.boundary: None for
    walls; each kind of box has its own compiled loop), g gravity (sim.field),
    vibrating whether the floor vibrates (sim.driven) and thermal whether any
    wall is thermal (collide.collide_wall), each None for none and its own
    compiled loop too. Collisions are logged to (logf, logi) while they have
    room. Returns one of the STOP_ codes.
    """
    # The state's arrays, taken out once: each read of a named tuple's field
    # costs a reference-count update in Numba. Counters live in locals (LLVM
    # keeps them in registers) and are written back on the way out.
    disc, event, last_collision, head = (
        unowned(st.disc),
        unowned(st.event),
        unowned(st.last_collision),
        unowned(st.head),
    )
    tree_t, tree_i, tree_off = unowned(st.tree_t), unowned(st.tree_i), unowned(st.tree_off)
    params, counts, clock, ident = unowned(st.params), unowned(st.counts), unowned(st.clock), unowned(st.ident)
    image = unowned(st.image)
    capacity = logf.shape[0]
    interval = params[0].sort_interval
    n_pair = counts[0].pair
    n_wall = counts[0].wall
    n_cross = counts[0].cross
    n_stale = counts[0].stale
    since_sort = counts[0].since_sort
    logged = counts[0].logged
    window = counts[0].window
    lookahead = params[0].lookahead
    cold = prefetching(disc)
    done = 0
    code = STOP_MAX_EVENTS
    while done < max_events:
        if interval > 0 and since_sort >= interval:
            code = STOP_SORT
            break
        t = tree_t[0]
        if t == np.inf:
            code = STOP_NO_EVENTS
            break
        if t > t_stop:
            clock[0].now = t_stop
            code = STOP_TIME
            break
        i = tree_i[0]
        # A two-stage pipeline across events (at large N, where records are
        # cold): fetch the likely next event's records now, and halfway through
        # this event what that one will read.
        after = runner_up(tree_t, tree_i, tree_off, lookahead)
        prefetch(disc, after)
        prefetch(event, after)
        clock[0].now = t
        done += 1
        since_sort += 1
        window += 1
        if window >= STALL_WINDOW:
            absolute = t + clock[0].base
            if absolute - clock[0].window_start <= STALL_ADVANCE * abs(absolute):
                code = STOP_STALLED
                break
            clock[0].window_start = absolute
            window = 0
        e = event[i]
        # Whatever the event, disc i's leaf is updated and cells around it are
        # scanned (for a crossing, those of the next cell, mostly the same).
        if cold:
            prefetch_cells(head, params, e.cell)
            prefetch_path(tree_t, tree_i, tree_off, i)
        if e.t_cross < e.t:
            n_cross += 1
            prefetch_event(disc, event, head, tree_t, tree_i, tree_off, params, after)
            cross_cell(disc, event, head, tree_t, tree_i, tree_off, params, image, i, t, px, py, g, vibrating)
            continue
        j = e.partner
        advance_disc(disc, params, i, t, g)
        kind = NOT_LOGGED
        second = -1  # the partner of a pair that collides: predicted after i
        if e.kind == EV_PAIR:
            if disc[j].counter != e.count:
                n_stale += 1
            else:
                if cold:
                    prefetch_cells(head, params, event[j].cell)
                    prefetch_path(tree_t, tree_i, tree_off, j)
                advance_disc(disc, params, j, t, g)
                contact = collide_pair(disc, event, last_collision, params, counts, clock, i, j, t, px, py)
                kind = LOG_PAIR
                n_pair += 1
                disc[i].counter += 1
                disc[j].counter += 1
                second = j
        elif e.kind == EV_WALL:
            contact = collide_wall(
                disc, event, last_collision, params, counts, clock, ident, i, j, t, vibrating, thermal
            )
            kind = LOG_WALL
            n_wall += 1
            disc[i].counter += 1
        else:  # never: an event of neither kind is at t = inf, after any crossing
            continue
        prefetch_event(disc, event, head, tree_t, tree_i, tree_off, params, after)
        # One call site for the one or two discs to predict: each inlined copy
        # of predict (and its neighbour scan) costs seconds of compile time.
        # The two of a pair exclude each other: they can only separate.
        k, exclude = i, second
        for _ in range(2 if second >= 0 else 1):
            predict(disc, event, head, tree_t, tree_i, tree_off, params, k, t, exclude, px, py, g, vibrating)
            k, exclude = second, i
        if kind == NOT_LOGGED:  # a stale event: nothing happened
            continue
        if capacity > 0:
            partner = ident[j] if kind == LOG_PAIR else j
            log_event(logf, logi, logged, t + clock[0].base, kind, ident[i], partner, contact)
            logged += 1
        if n_pair >= pair_target:
            code = STOP_COLLISIONS
            break
        if clock[0].kinetic_energy <= ke_target:
            code = STOP_ENERGY
            break
        if logged >= capacity > 0:
            code = STOP_LOG_FULL
            break
    counts[0].events += done
    counts[0].pair = n_pair
    counts[0].wall = n_wall
    counts[0].cross = n_cross
    counts[0].stale = n_stale
    counts[0].since_sort = since_sort
    counts[0].logged = logged
    counts[0].window = window
    return code
