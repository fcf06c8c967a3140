"""Changes to a running simulation, at its current time: new velocities for
some discs. A change is handled as a collision is: each changed disc is moved
to now, its counter stepped, and its next event predicted afresh. Its
partners' events with it then carry an old count and are predicted again when
they come up (sim.engine), so no other disc is predicted now.

All the changed discs take their new velocities before any is predicted: a
pair of changed discs is then predicted with both new velocities, by the
second of them, and no collision between them can be missed.
"""

import numpy as np

from .flight import advance_disc
from .jit import kernel, unowned
from .predict import predict


@kernel
def change_velocities(st, discs, velocities, px, py, g, vibrating):
    """Discs `discs` (engine indices) take `velocities` ((k, 2)) at the engine's
    `now`, in a box of periods px, py (sim.boundary), under gravity g (sim.field),
    over a vibrating floor or not (sim.driven)."""
    # Typed as the event loop's arguments (unowned views, an int64 `exclude`): one compiled predict for both.
    disc, event, head, params = unowned(st.disc), unowned(st.event), unowned(st.head), unowned(st.params)
    tree_t, tree_i, tree_off = unowned(st.tree_t), unowned(st.tree_i), unowned(st.tree_off)
    now = st.clock[0].now
    for k in range(discs.shape[0]):
        i = discs[k]
        advance_disc(disc, params, i, now, g)
        disc[i].vx = velocities[k, 0]
        disc[i].vy = velocities[k, 1]
        disc[i].counter += 1
    for k in range(discs.shape[0]):
        predict(disc, event, head, tree_t, tree_i, tree_off, params, discs[k], now, np.int64(-1), px, py, g, vibrating)
