"""Random draws keyed on what they are for, not on how many came before.

A thermal wall gives a disc a new velocity at each of its collisions with it.
Drawn from a stream, that velocity would depend on every draw made before it
(by every disc, in event order), and a run saved and resumed, or one whose
events were re-ordered by round-off, would draw differently. Here each draw is
a pure function of (seed, disc, the disc's collision count, which number of
that collision): a counter-based generator. Each key is mixed to 64 random
bits by SplitMix64's finaliser (Steele, Lea and Flood, OOPSLA 2014; their
generator, this finaliser applied to a counter stepped by GOLDEN, passes
BigCrush), applied three times with the key's parts folded in between, so
that keys differing in one part alone give unrelated bits
(tests/test_driven.py checks the draws' laws and their independence).
"""

import math

import numpy as np

from .jit import inline_kernel

GOLDEN = np.uint64(0x9E3779B97F4A7C15)  # SplitMix64's increment: 2^64 / golden ratio
MIX_1 = np.uint64(0xBF58476D1CE4E5B9)
MIX_2 = np.uint64(0x94D049BB133111EB)
TOP_53 = 1.0 / 9007199254740992.0  # 2^-53: a 53-bit integer to a double in [0, 1)


@inline_kernel
def mix(z):
    """SplitMix64's finaliser: 64 bits to 64 bits, a bijection whose every output bit depends on every input bit."""
    z = (z ^ (z >> np.uint64(30))) * MIX_1
    z = (z ^ (z >> np.uint64(27))) * MIX_2
    return z ^ (z >> np.uint64(31))


@inline_kernel
def bits(seed, disc, count, k):
    """64 random bits for draw k of disc `disc`'s collision number `count` in the run of `seed`."""
    z = mix(np.uint64(seed) * GOLDEN + np.uint64(disc))
    z = mix(z ^ (np.uint64(count) * GOLDEN + np.uint64(k) + np.uint64(1)))
    return mix(z + GOLDEN)


@inline_kernel
def uniform(seed, disc, count, k):
    """A uniform draw in (0, 1] (never 0: its logarithm is taken)."""
    return (float(bits(seed, disc, count, k) >> np.uint64(11)) + 1.0) * TOP_53


@inline_kernel
def thermal_velocity(seed, disc, count, kT, mass, nx, ny):
    """A velocity leaving a wall of temperature kT whose normal into the box is (nx, ny), for a disc of
    `mass`: drawn from the flux-weighted Maxwell law. In 2D the normal speed then has the density
    (m v / kT) exp(-m v^2 / 2 kT) (a Rayleigh law: sqrt(-2 kT ln u / m)), the tangential component the
    plain Maxwell law (normal, variance kT / m; Box-Muller)."""
    scale = math.sqrt(kT / mass)
    normal = scale * math.sqrt(-2.0 * math.log(uniform(seed, disc, count, 0)))
    tangent = (
        scale
        * math.sqrt(-2.0 * math.log(uniform(seed, disc, count, 1)))
        * math.cos(2.0 * math.pi * uniform(seed, disc, count, 2))
    )
    return normal * nx - tangent * ny, normal * ny + tangent * nx
