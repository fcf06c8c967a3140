"""Driven walls: a floor that vibrates, y(t) = A sin(w t). (The other kind of
driven wall, a thermal one, has no motion to predict: its law is
collide.collide_wall's, its draws sim.draws'.)

A disc of radius r flying on y(t) = y + vy t - g t^2 / 2 (g >= 0: gravity
along -y, or none) meets the floor when

    f(t) = y + vy t - g t^2 / 2 - r - A sin(w (t0 + t))

falls to 0, t0 being the disc's clock. f is smooth, with |f''| <= M = |g| + A w^2,
so beyond any point where f > 0 it stays positive for at least the step

    d = 2 f / (sqrt(f'^2 + 2 M f) - f')

(the first root of the parabola f + f' d - M d^2 / 2 that bounds f from below;
written in the cancellation-free form, as sim.predict writes pair times). The
contact time is found by taking such steps: none can pass the first root, so a
contact is never missed, and each lands on a point that is still apart, so a
contact is never found early; near a crossing the steps shrink as Newton's
do, from the safe side, and they stop once the gap is within round-off of
the disc's size. A graze that never touches (f' = 0 with f > 0) still gets
steps of at least sqrt(2 f / M).
"""

import math

import numpy as np

from .jit import inline_kernel, kernel

CONTACT_GAP = 1e-12  # a gap this small a fraction of the scale (r + |A| + |y|) is contact
MOST_STEPS = 10_000  # steps before a graze closer than CONTACT_GAP is taken for the contact it is


@inline_kernel
def floor_gap(y, vy, g, r, amplitude, omega, t0, t):
    """f(t) and f'(t) (see the module's docstring)."""
    phase = omega * (t0 + t)
    return (
        y + vy * t - 0.5 * g * t * t - r - amplitude * math.sin(phase),
        vy - g * t - amplitude * omega * math.cos(phase),
    )


@inline_kernel
def vibrating_floor_time(y, vy, g, r, amplitude, omega, t0, horizon):
    """Time from now (t0 on the floor's clock) to disc's first contact with the vibrating floor, if
    before `horizon`; np.inf if not. A disc already within the contact gap and approaching meets it now."""
    bound = abs(g) + abs(amplitude) * omega * omega
    tolerance = CONTACT_GAP * (r + abs(amplitude) + abs(y))
    t = 0.0
    for _ in range(MOST_STEPS):
        f, slope = floor_gap(y, vy, g, r, amplitude, omega, t0, t)
        if f <= tolerance:
            # In contact: a meeting if closing (a disc resting on the floor as it rises closes too); one
            # within round-off of it, or a hair into it, and separating flies on.
            if slope < 0.0:
                return t
            f = tolerance
        root = math.sqrt(slope * slope + 2.0 * bound * f)
        step = 2.0 * f / (root - slope) if root - slope > 0.0 else np.inf
        t += step
        if t > horizon:
            return np.inf
    # A graze closing on contact slower than the steps (they shrink geometrically at a tangent: this
    # takes gaps far below round-off): taken as the contact it tends to.
    return t


@kernel
def floor_time(d, params, gy, horizon):
    """Time from the disc record d's clock until it meets the vibrating floor, under gravity gy (< 0)
    along y; inf if not before `horizon` (engine time)."""
    omega = params[0].floor_omega
    start = d.t + params[0].floor_phase / omega
    return vibrating_floor_time(d.y, d.vy, -gy, d.r, params[0].floor_amplitude, omega, start, horizon - d.t)


@inline_kernel
def floor_height(params, now, vibrating):
    """Where the floor is at `now`: y = A sin(w t) for a vibrating floor (vibrating not None), else 0."""
    if vibrating is None:
        return 0.0
    return params[0].floor_amplitude * math.sin(params[0].floor_phase + params[0].floor_omega * now)


@inline_kernel
def floor_velocity(params, now):
    """The vibrating floor's velocity at `now`."""
    omega = params[0].floor_omega
    return params[0].floor_amplitude * omega * math.cos(params[0].floor_phase + omega * now)
