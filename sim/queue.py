"""Event queue: a tournament tree with 8 children per node over one leaf per disc.

Level 0 is the root; the last level holds one leaf per disc (the time of its
next event). Each inner node holds the earliest of its 8 children and which
disc that is, so the root is the next event of the system. Changing a leaf
walks up one node per level and stops as soon as a node is unchanged.

Why 8 children: at large N the lower levels of the tree are not in cache, and
each level visited costs a cache miss. Eight times fill one 64-byte line, and
8 children need a third of the levels of a binary tree.

Ties go to the lower disc index, which keeps simultaneous events in a fixed order.
"""

import numpy as np

from .jit import inline_kernel, kernel, prefetch, unsigned

FAN = 8
SHIFT = 3  # log2(FAN)


def tree_levels(n):
    """Offsets of each level in the flat tree arrays (root first) and their total size.

    Every level is padded to a multiple of FAN entries so that each node's
    children start on a cache-line boundary.
    """
    sizes = [max(-(-n // FAN) * FAN, FAN)]
    while sizes[-1] > FAN:
        sizes.append(-(-(sizes[-1] // FAN) // FAN) * FAN)
    sizes.append(1)  # the root
    sizes.reverse()
    offsets = np.zeros(len(sizes) + 1, np.int64)
    for level, size in enumerate(sizes):
        # Children blocks start on multiples of FAN entries.
        offsets[level + 1] = -(-(offsets[level] + size) // FAN) * FAN
    return offsets[:-1], int(offsets[-1])


@inline_kernel
def _winner(tree_t, tree_i, first):
    """The earliest of the FAN entries from `first` on: (time, disc)."""
    best = tree_t[unsigned(first)]
    k = first
    for c in range(first + 1, first + FAN):
        t = tree_t[unsigned(c)]
        if t < best:
            best = t
            k = c
    return best, tree_i[unsigned(k)]


@kernel
def queue_build(tree_t, tree_i, tree_off, keys):
    """Fill the tree from the event time of every disc."""
    tree_t[:] = np.inf
    tree_i[:] = 0
    depth = tree_off.shape[0] - 1
    for k in range(keys.shape[0]):
        tree_t[tree_off[depth] + k] = keys[k]
        tree_i[tree_off[depth] + k] = k
    for level in range(depth - 1, -1, -1):
        below = tree_off[level + 1]
        below_end = tree_off[level + 2] if level + 2 <= depth else tree_t.shape[0]
        for k in range((below_end - below) // FAN):
            tree_t[tree_off[level] + k], tree_i[tree_off[level] + k] = _winner(tree_t, tree_i, below + k * FAN)


@inline_kernel
def queue_update(tree_t, tree_i, tree_off, i, t):
    """Set disc i's event time to t."""
    level = tree_off.shape[0] - 1
    tree_t[unsigned(tree_off[level] + i)] = t
    pos = i
    while level > 0:
        pos >>= SHIFT
        level -= 1
        wt, wi = _winner(tree_t, tree_i, tree_off[unsigned(level + 1)] + (pos << SHIFT))
        node = unsigned(tree_off[unsigned(level)] + pos)
        if wt == tree_t[node] and wi == tree_i[node]:
            return
        tree_t[node] = wt
        tree_i[node] = wi


@inline_kernel
def prefetch_path(tree_t, tree_i, tree_off, i):
    """Prefetch the nodes that updating disc i's leaf may visit: their
    addresses follow from i alone, so the walk up need not wait level by level."""
    level = tree_off.shape[0] - 1
    pos = i
    while level > 0:
        prefetch(tree_t, tree_off[level] + pos)
        prefetch(tree_i, tree_off[level] + pos)
        pos >>= SHIFT
        level -= 1


@inline_kernel
def runner_up(tree_t, tree_i, tree_off, levels):
    """The disc whose event comes next after the root's, looked for among the
    siblings of the root's path in the top `levels` levels only (they stay in
    cache); -1 when levels is 0. A miss can only be a disc in the same
    bottom subtree as the root's, or one rescheduled before it."""
    depth = tree_off.shape[0] - 1
    winner = tree_i[0]
    best = np.inf
    second = -1
    for level in range(1, levels + 1):
        mine = tree_off[level] + (winner >> (SHIFT * (depth - level)))
        first = tree_off[level] + (((mine - tree_off[level]) >> SHIFT) << SHIFT)
        for c in range(first, first + FAN):
            # Selects, not branches: which sibling wins is unpredictable.
            t = tree_t[c] if c != mine else np.inf
            second = tree_i[c] if t < best else second
            best = min(t, best)
    return second
