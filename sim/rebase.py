"""Re-basing the clock and renumbering discs in cell order.

Re-basing brings every disc to the current time and restarts the engine
clock at 0, so that times stay small and precision does not decay on long
runs. Renumbering lists the discs cell by cell, so that neighbours sit close
in memory. Scheduled events stay valid: their times shift with the clock and
their partners are renumbered. Done every `sort_interval` events, counted, so
it never depends on how a run is cut into calls.
"""

import numpy as np

from .queue import queue_build
from .state import C_SINCE_SORT, C_SORTS, EV_PAIR, K_BASE, K_NOW, T_LAST


def rebase_and_sort(st):
    now = st.clock[K_NOW]
    disc, event = st.disc, st.event
    n = len(disc)
    lag = now - disc["t"]
    disc["x"] += disc["vx"] * lag
    disc["y"] += disc["vy"] * lag
    disc["t"] = 0.0
    st.body[:, T_LAST] -= now
    event["t"] -= now
    event["t_cross"] -= now
    st.clock[K_BASE] += now
    st.clock[K_NOW] = 0.0

    order = np.argsort(event["cell"], kind="stable")
    new_index = np.empty(n, np.int64)
    new_index[order] = np.arange(n)
    for a in (disc, event, st.body, st.ident, st.species):
        a[:] = a[order]
    pair = event["kind"] == EV_PAIR
    event["partner"][pair] = new_index[event["partner"][pair]]

    # Discs of a cell are now consecutive: link each to the one after it.
    cell = event["cell"]
    same = cell[1:] == cell[:-1]
    following = np.arange(1, n)
    disc["next"] = -1
    disc["next"][:-1][same] = following[same]
    st.head[:] = -1
    first = np.flatnonzero(np.r_[True, ~same]) if n else np.empty(0, np.int64)
    st.head[cell[first]] = first

    queue_build(st.tree_t, st.tree_i, st.tree_off, np.minimum(event["t"], event["t_cross"]))
    st.counts[C_SINCE_SORT] = 0
    st.counts[C_SORTS] += 1
