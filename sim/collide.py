"""Collision laws: pair and wall, with restitution and the TC model.

TC model (Luding & McNamara 1998): a collision of a disc that already collided
less than t_c ago is elastic. It is what stops inelastic collapse. Unlike the
box's kind and the fields, it is not compiled apart: t_c is a number a run may
change as it goes (Simulation.set_tc), and a run without it pays one test of
a number held in a register per collision.
"""

import math

import numpy as np

from .draws import thermal_velocity
from .driven import floor_height, floor_velocity
from .jit import inline_kernel
from .state import WALL_BOTTOM, WALL_LEFT, WALL_RIGHT, WALL_TOP


@inline_kernel
def restitution(last_collision, params, counts, xi, now, i, j):
    """Restitution for a collision of i (and j >= 0) at `now` under the TC model."""
    tc = params[0].tc
    if tc > 0.0:
        recent = now - last_collision[i] < tc or (j >= 0 and now - last_collision[j] < tc)
        last_collision[i] = now
        if j >= 0:
            last_collision[j] = now
        if recent and xi < 1.0:
            counts[0].tc_elastic += 1
            return 1.0
    return xi


@inline_kernel
def collide_pair(disc, event, last_collision, params, counts, clock, i, j, now, px, py):
    """Apply the pair law to discs i and j, both at `now` and touching (across
    a periodic seam at their nearest image: px, py, see sim.boundary).
    Returns the contact point and the size of the normal impulse.

    v_i' = v_i + (1+xi) m_j/(m_i+m_j) (dv.dx)/|dx|^2 dx, and the opposite for j.
    At contact |dx|^2 = R_ij^2; using |dx|^2 makes the elastic map conserve
    energy exactly even where round-off leaves |dx| a hair off R_ij.
    """
    a = disc[i]
    b = disc[j]
    dx = b.x - a.x
    dy = b.y - a.y
    # Across a periodic seam, the nearest image: |dx| < L, so rounding dx / L
    # gives its multiple (between walls the tests are constants: sim.boundary).
    seam_x, seam_y = px is not None, py is not None
    if seam_x & (abs(dx) > 0.5 * params[0].lx):
        dx -= params[0].lx * math.floor(dx / params[0].lx + 0.5)
    if seam_y & (abs(dy) > 0.5 * params[0].ly):
        dy -= params[0].ly * math.floor(dy / params[0].ly + 0.5)
    approach = dx * (b.vx - a.vx) + dy * (b.vy - a.vy)
    dist2 = dx * dx + dy * dy
    xi = restitution(last_collision, params, counts, params[0].xi, now, i, j)
    mi = event[i].m
    mj = event[j].m
    f = (1.0 + xi) * approach / (dist2 * (mi + mj))
    ke_before = 0.5 * (mi * (a.vx**2 + a.vy**2) + mj * (b.vx**2 + b.vy**2))
    a.vx += f * mj * dx
    a.vy += f * mj * dy
    b.vx -= f * mi * dx
    b.vy -= f * mi * dy
    ke_after = 0.5 * (mi * (a.vx**2 + a.vy**2) + mj * (b.vx**2 + b.vy**2))
    clock[0].kinetic_energy += ke_after - ke_before
    dist = math.sqrt(dist2)
    overlap = 1.0 - dist / (a.r + b.r)
    if overlap > clock[0].overlap:
        clock[0].overlap = overlap
    impulse = -f * mi * mj * dist  # >= 0: the pair was approaching
    clock[0].virial += impulse * dist
    s = a.r / dist
    contact_x, contact_y = a.x + s * dx, a.y + s * dy
    # A contact point beyond a periodic seam, folded into the box.
    if seam_x & ((contact_x < 0.0) | (contact_x >= params[0].lx)):
        contact_x -= params[0].lx * math.floor(contact_x / params[0].lx)
    if seam_y & ((contact_y < 0.0) | (contact_y >= params[0].ly)):
        contact_y -= params[0].ly * math.floor(contact_y / params[0].ly)
    return contact_x, contact_y, impulse


@inline_kernel
def collide_wall(disc, event, last_collision, params, counts, clock, ident, i, wall, now, vibrating, thermal):
    """Apply the wall law to disc i, at `now` and touching `wall`. The study's
    law: the normal component is reversed and both are scaled by xi. In the
    kernels compiled for them (not None: sim.physics), a thermal wall sends
    the disc off with a velocity drawn at its temperature, and a vibrating
    floor (sim.driven) applies the study's law in the floor's frame. Returns
    the contact point and the normal impulse given to the wall."""
    xi = restitution(last_collision, params, counts, params[0].xi_wall, now, i, np.int64(-1))
    d = disc[i]
    m = event[i].m
    vx = d.vx
    vy = d.vy
    ke_before = 0.5 * m * (vx * vx + vy * vy)
    along_x = (wall == WALL_LEFT) | (wall == WALL_RIGHT)
    px = (0.0 if wall == WALL_LEFT else params[0].lx) if along_x else d.x
    py = d.y if along_x else (params[0].ly if wall == WALL_TOP else floor_height(params, now, vibrating))
    kT = params[0].wall_kT[wall] if thermal is not None else 0.0
    floor_speed = 0.0
    if (vibrating is not None) & (wall == WALL_BOTTOM):
        floor_speed = floor_velocity(params, now)

    if kT > 0.0:
        # Into the box: +x off the left wall, -x off the right, +y off the floor, -y off the top.
        nx = (wall == WALL_LEFT) - (wall == WALL_RIGHT) if along_x else 0
        ny = 0 if along_x else (wall == WALL_BOTTOM) - (wall == WALL_TOP)
        impulse = m * abs(vx * nx + vy * ny)
        vx, vy = thermal_velocity(params[0].seed, ident[i], disc[i].counter, kT, m, float(nx), float(ny))
        impulse += m * abs(vx * nx + vy * ny)
    elif along_x:
        impulse = (1.0 + xi) * m * abs(vx)
        vx = -xi * vx
        vy = xi * vy
    else:
        # The floor's frame: at rest but for a vibrating floor.
        impulse = (1.0 + xi) * m * abs(vy - floor_speed)
        vx = xi * vx
        vy = -xi * vy if vibrating is None else floor_speed - xi * (vy - floor_speed)
    d.vx = vx
    d.vy = vy
    clock[0].kinetic_energy += 0.5 * m * (vx * vx + vy * vy) - ke_before
    clock[0].wall_impulse += impulse
    return px, py, impulse
