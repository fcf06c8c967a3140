"""What a side of the box is: a pair of walls, or periodic.

Each axis is given to the kernels as a `period`: None for walls at 0 and L,
or L itself for a periodic axis. The two are different types to Numba, so
every kernel is compiled apart for each kind of box it runs in, and a test
`period is None` in a kernel is settled while it compiles: a walled run's
kernels are the walled code alone, with no test of the box's kind in the
event loop, and a periodic box's kernels are compiled only when a periodic
box is run. The kernels do their periodic arithmetic on the box's sides in
`params` and test the period only for its type, written out where they need
it rather than in small functions of their own: each such function is one
more compilation, and eight of them made the first run's compile 15 % longer.

On a periodic axis a disc is listed in cells 0..n-1 like any other, and its
coordinate is kept in [0, L): it wraps by L when it crosses the seam between
the last cell and the first (a cell crossing, so the wrap is exact in time),
and its image count records it. Pairs are predicted with the partner's cells
taken modulo n, the query disc shifted by the cell's image (see
predict.nearest_pair), and collide at their nearest image
(collide.collide_pair); a box of at least 3 cells along the axis makes that
image the nearest one, and the only.
"""


def periods(box, periodic):
    """What the kernels take for each axis: its side where it is periodic, else None."""
    return tuple(float(side) if flag else None for side, flag in zip(box, periodic))
