"""Re-basing the clock and renumbering discs in cell order.

Re-basing brings every disc to the current time and restarts the engine
clock at 0, so that times stay small and precision does not decay on long
runs. Renumbering lists the discs cell by cell, so that neighbours sit close
in memory. Scheduled events stay valid: their times shift with the clock and
their partners are renumbered. Done every `sort_interval` events, counted, so
it never depends on how a run is cut into calls.

One pass in Numba with a counting sort by cell: written with numpy's argsort
and fancy indexing it took 4-5 % of the run time at every N.
"""

import math

import numpy as np

from .cells import sort_by_label
from .flight import advance_disc
from .jit import kernel
from .queue import queue_build
from .state import EV_PAIR, PAIR

WORDS = PAIR.itemsize // 8  # a disc's and its event's records, as 8-byte words
# The words are read through the disc view, which must start each block.
assert PAIR.fields["disc"][1] == 0


@kernel
def _rebase(disc, event, last_collision, params, clock, g):
    """Bring every disc to the clock's time (under gravity g, sim.field) and
    restart the clock there, the vibrating floor's phase with it; the clock
    moves in the same kernel, so that no interrupt (a Python signal handler
    runs between kernels) can leave discs and clock apart."""
    now = clock[0].now
    params[0].floor_phase = (params[0].floor_phase + params[0].floor_omega * now) % (2.0 * math.pi)
    for i in range(disc.shape[0]):
        advance_disc(disc, params, i, now, g)
        disc[i].t = 0.0
        last_collision[i] -= now
        event[i].t -= now
        event[i].t_cross -= now
    clock[0].base += now
    clock[0].now = 0.0


@kernel
def _renumber(disc, event, words, last_collision, ident, image, head, tree_t, tree_i, tree_off, counts):
    """Reorder discs by cell (stably), relink the cell lists, rebuild the
    event tree and count the re-basing done: one kernel, so that an interrupt
    comes before or after it. (One between the two kernels leaves the
    re-basing due: done again, it shifts nothing and renumbers the same.)"""
    n = disc.shape[0]
    labels = np.empty(n, np.int64)
    for i in range(n):
        labels[i] = event[i].cell
    order, _ = sort_by_label(labels, head.shape[0])
    new_index = np.empty(n, np.int64)  # where each disc goes: the inverse of the order
    for k in range(n):
        new_index[order[k]] = k
    # Scalar loops rather than row slices and copy(): those cost seconds of
    # compile time, these nothing at run time.
    old_words, old_last, old_ident = np.empty_like(words), np.empty_like(last_collision), np.empty_like(ident)
    old_image = np.empty_like(image)
    for i in range(n):
        for w in range(words.shape[1]):
            old_words[i, w] = words[i, w]
        old_last[i] = last_collision[i]
        old_ident[i] = ident[i]
        old_image[i, 0] = image[i, 0]
        old_image[i, 1] = image[i, 1]
    for i in range(n):
        k = new_index[i]
        for w in range(words.shape[1]):
            words[k, w] = old_words[i, w]
        last_collision[k] = old_last[i]
        ident[k] = old_ident[i]
        image[k, 0] = old_image[i, 0]
        image[k, 1] = old_image[i, 1]
    for c in range(head.shape[0]):
        head[c] = -1
    keys = np.empty(n)
    for k in range(n):
        e = event[k]
        if e.kind == EV_PAIR:
            e.partner = new_index[e.partner]
        c = e.cell
        # Discs of a cell are now consecutive: each links to the one after it.
        disc[k].next = k + 1 if k + 1 < n and event[k + 1].cell == c else -1
        if k == 0 or event[k - 1].cell != c:
            head[c] = k
        keys[k] = min(e.t, e.t_cross)
    queue_build(tree_t, tree_i, tree_off, keys)
    counts[0].since_sort = 0
    counts[0].sorts += 1


def rebase_and_sort(st, g=None):
    _rebase(st.disc, st.event, st.last_collision, st.params, st.clock, g)
    words = st.disc.view(np.int64).reshape(len(st.disc), WORDS)
    _renumber(
        st.disc,
        st.event,
        words,
        st.last_collision,
        st.ident,
        st.image,
        st.head,
        st.tree_t,
        st.tree_i,
        st.tree_off,
        st.counts,
    )
