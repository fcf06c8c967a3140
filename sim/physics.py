"""What a run's physics is besides discs in a box: gravity and walls that drive.

The settings live in the params record (sim.state.PARAMS: gx, gy, wall_kT,
seed, floor_amplitude, floor_omega, floor_phase), where the kernels read
them. Whether a run has each kind at all is handed to the kernels apart, as
the box's periods are (sim.boundary): `g` is None without gravity, else the
gravity vector; `vibrating` None where the floor is still, else True; and
`thermal` None where no wall is thermal, else True. None and a value are
different types to Numba, so each combination is compiled apart and a
weightless run between plain walls runs the kernels it ran before any of them
existed, with no test of any in its event loop. Only the event loop takes
`thermal`: the walls' temperatures change no prediction, only the wall law.
"""

import math

import numpy as np

from .state import WALL_BOTTOM, WALL_LEFT, WALL_RIGHT, WALL_TOP

WALLS = {"left": WALL_LEFT, "right": WALL_RIGHT, "bottom": WALL_BOTTOM, "top": WALL_TOP}


def settings(gravity, wall_temperature, floor_vibration, seed, periodic):
    """The params record's fields for this physics ({name: value}), or a ValueError naming what is wrong.

    gravity: (gx, gy) or None; wall_temperature: {wall name: kT} for thermal walls (None: none);
    floor_vibration: (amplitude, angular frequency) of a floor at y = A sin(w t), or None; seed: the
    thermal walls' draws' key; periodic: (x, y) flags (no wall, so no driven wall, on a periodic axis)."""
    gx, gy = _gravity(gravity)
    if (gx != 0.0 and periodic[0]) or (gy != 0.0 and periodic[1]):
        raise ValueError(
            f"gravity must be across the periodic axes only (along one a disc would fall for "
            f"ever): got gravity {gravity!r} with periodic {tuple(periodic)!r}"
        )
    kT = np.zeros(4)
    for name, value in (wall_temperature or {}).items():
        if name not in WALLS:
            raise ValueError(f"wall_temperature names walls {', '.join(WALLS)}, got {name!r}")
        value = float(value)
        if not (math.isfinite(value) and value > 0.0):
            raise ValueError(f"wall_temperature of the {name} wall must be positive and finite, got {value!r}")
        if periodic[0 if name in ("left", "right") else 1]:
            raise ValueError(f"the {name} wall cannot be thermal: that axis is periodic")
        kT[WALLS[name]] = value
    amplitude, omega = 0.0, 0.0
    if floor_vibration is not None:
        try:
            amplitude, omega = (float(v) for v in floor_vibration)
        except (TypeError, ValueError):
            raise ValueError(
                f"floor_vibration must be (amplitude, angular frequency), got {floor_vibration!r}"
            ) from None
        if not (math.isfinite(amplitude) and amplitude > 0 and math.isfinite(omega) and omega > 0):
            raise ValueError(
                f"floor_vibration's amplitude and angular frequency must be positive and finite, "
                f"got {floor_vibration!r}"
            )
        if periodic[1]:
            raise ValueError("the floor cannot vibrate: the y axis is periodic")
        if not gy < 0.0:
            # Without a pull to the floor, a disc hovering over it would be searched for a contact for ever.
            raise ValueError(f"a vibrating floor needs gravity towards it (gy < 0), got gravity {gravity!r}")
        if kT[WALL_BOTTOM] > 0:
            raise ValueError("the floor is either thermal or vibrating, not both")
    if isinstance(seed, (bool, np.bool_)) or int(seed) != seed or not 0 <= seed < 2**63:
        raise ValueError(f"seed must be a whole number from 0 to 2^63 - 1, got {seed!r}")
    return {
        "gx": gx,
        "gy": gy,
        "wall_kT": kT,
        "seed": int(seed),
        "floor_amplitude": amplitude,
        "floor_omega": omega,
        "floor_phase": 0.0,
    }


def _gravity(gravity):
    if gravity is None:
        return 0.0, 0.0
    try:
        gx, gy = (float(v) for v in gravity)
    except (TypeError, ValueError):
        raise ValueError(f"gravity must be (gx, gy), got {gravity!r}") from None
    if not (math.isfinite(gx) and math.isfinite(gy)):
        raise ValueError(f"gravity must be finite, got {gravity!r}")
    return gx, gy


def check_rest(positions, velocities, radii, box, periodic, xi_wall, params):
    """A ValueError where gravity would hold a disc against a plain wall for ever at one instant: a disc
    touching a wall gravity pulls it into, at zero speed across it (the wall is met again at once, the
    law leaves it at zero, and the clock never moves), or a wall restitution of 0, which leaves every
    disc that lands so. Thermal and vibrating walls send the disc off, and are left out."""
    gravity, _, _ = kinds(params)  # params: the params record, or sim.physics.settings' fields
    if gravity is None:
        return
    slack = 1e-9 * max(box)
    for axis, (side, g, flag) in enumerate(zip(box, gravity, periodic)):
        if g == 0.0 or flag:
            continue
        name = ("left" if g < 0 else "right") if axis == 0 else ("bottom" if g < 0 else "top")
        if params["wall_kT"][WALLS[name]] > 0 or (name == "bottom" and params["floor_amplitude"] > 0):
            continue
        if xi_wall == 0.0:
            raise ValueError(
                f"a wall restitution of 0 under gravity leaves a disc landing on the {name} wall at "
                f"rest against it, met again at once for ever: give it one above 0"
            )
        gap = positions[:, axis] - radii if g < 0 else side - radii - positions[:, axis]
        stuck = np.flatnonzero((gap <= slack) & (velocities[:, axis] == 0.0))
        if len(stuck):
            shown = ", ".join(str(i) for i in stuck[:10]) + (", ..." if len(stuck) > 10 else "")
            raise ValueError(
                f"disc(s) {shown} rest on the {name} wall at zero speed across it: under gravity the "
                f"engine would meet that wall again at once for ever; start them a little above it, "
                f"or moving"
            )


def kinds(params):
    """(g, vibrating, thermal), the kernels' compile-time arguments for the physics in the params record
    `params` (see the module's docstring)."""
    g = (float(params["gx"]), float(params["gy"])) if params["gx"] != 0.0 or params["gy"] != 0.0 else None
    vibrating = True if params["floor_amplitude"] != 0.0 else None
    thermal = True if np.any(params["wall_kT"] > 0.0) else None
    return g, vibrating, thermal


def floor_phase(params, now):
    """The vibrating floor's phase at engine time `now`, modulo 2 pi, as re-basing moves it (rebase._rebase)."""
    return float(params["floor_phase"] + params["floor_omega"] * now) % (2.0 * math.pi)


def floor_height(params, now):
    """Where the floor is at engine time `now` (0 for one at rest), as driven.floor_height has it, but for
    the phase taken modulo 2 pi first (for checks and read-outs: not bit for bit the kernels' height)."""
    return float(params["floor_amplitude"]) * math.sin(floor_phase(params, now))


def potential_energy(positions, masses, gravity):
    """-sum m g.x: the potential energy of uniform gravity (0 at the origin), 0 without it."""
    if gravity is None:
        return 0.0
    return float(-(masses * (positions @ np.asarray(gravity))).sum())
