"""Event queue: a tournament tree over one leaf per disc.

Leaf P + i holds the time of disc i's next event; each inner node holds the
earlier of its two children, so the root (node 1) is the next event of the
system. Changing one leaf walks up at most log2(P) levels, and stops as soon as
a node's winner is unchanged. Ties go to the lower disc index, which keeps the
order of simultaneous events deterministic.
"""


from .jit import inline_kernel, kernel


@inline_kernel
def _play(tree_t, tree_i, k):
    left = 2 * k
    right = left + 1
    if tree_t[right] < tree_t[left]:
        return tree_t[right], tree_i[right]
    return tree_t[left], tree_i[left]


@kernel
def queue_build(tree_t, tree_i, keys):
    """Fill the tree from the event time of every disc."""
    leaves = tree_t.shape[0] // 2
    n = keys.shape[0]
    for k in range(leaves):
        tree_t[leaves + k] = keys[k] if k < n else float("inf")
        tree_i[leaves + k] = k
    for k in range(leaves - 1, 0, -1):
        tree_t[k], tree_i[k] = _play(tree_t, tree_i, k)


@inline_kernel
def queue_update(tree_t, tree_i, i, t):
    """Set disc i's event time to t."""
    k = tree_t.shape[0] // 2 + i
    tree_t[k] = t
    k >>= 1
    while k >= 1:
        wt, wi = _play(tree_t, tree_i, k)
        if wt == tree_t[k] and wi == tree_i[k]:
            return
        tree_t[k] = wt
        tree_i[k] = wi
        k >>= 1
