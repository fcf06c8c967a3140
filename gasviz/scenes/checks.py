"""Scene parameters checked before anything is built: each alone against its
declaration (`parameters.Parameter`), and here the checks of several together.
Each error names the parameters at fault and the value given, and says the
range that works; the command line names the parameters as its options.

The ranges keep the engine's float64 arithmetic exact enough and finite: a
kinetic energy or a time that overflows turns into inf and NaN, and a run
with such values never ends.
"""

import math

# Speeds and masses have no scale of their own: a gas across these ranges runs the same trajectory, scaled,
# bit for bit (tests/test_stability.py).
SPEEDS = (1e-100, 1e100)
MASSES = (1e-100, 1e100)
MASS_RATIOS = (1e-12, 1e12)
TESTED_MASS_RATIOS = (1e-6, 1e6)  # mixtures at 1e6 and 1e-6 keep energy to 1e-12; beyond, the round-off grows
SMALLEST_RADIUS = 1e-12  # contacts must stay far above the round-off of positions in a unit box (1e-16)
TESTED_RADII = (1e-7, 0.499)  # at 1e-7 in the unit box the overlaps reach 1e-9 of the contact distance
LARGEST_ENERGY = 1e300  # the total kinetic energy; float64 ends at 1.8e308
MOST_FRAMES = 100_000  # frames of one run: more than a viewer can show, and files of many GB
MOST_DISCS = 2**31 - 1  # the engine's disc indices
MOST_COLLISIONS = 1e9  # pair collisions per disc in a stop rule: the engine counts pairs in int64
# Random placement jams near 0.547: the engine's limit, sim.placement.RSA_LIMIT (tested equal), repeated
# here because importing the engine loads Numba, and the command line's --help reads this.
RANDOM_PACKING = 0.54


class ParameterError(ValueError):
    """Parameters out of range. `template` speaks of them as {name} fields:
    str(error) fills them with the parameters' names, `spelled(spell)` with
    what `spell(name)` makes of each (the command line: its options)."""

    def __init__(self, template, *names):
        self.template = template
        self.names = names
        super().__init__(self.spelled(str))

    def spelled(self, spell):
        return self.template.format(**{name: spell(name) for name in self.names})


def span(low, high, low_included, high_included=True):
    """The range of a number, in words."""
    if high == math.inf:
        if low == 0:
            return "0 or more (and finite)" if low_included else "a positive finite number"
        return f"{low:g} or more (and finite)" if low_included else f"above {low:g} (and finite)"
    if low_included and high_included:
        return f"from {low:g} to {high:g}"
    if not (low_included or high_included):
        return f"between {low:g} and {high:g}, both excluded"
    return f"above {low:g} and at most {high:g}" if high_included else f"from {low:g} to below {high:g}"


def listed(names):
    """{a}, {b} and {c}, and the verb that goes with them."""
    fields = [f"{{{name}}}" for name in names]
    return (
        " and ".join([", ".join(fields[:-1]), fields[-1]]) if len(fields) > 1 else fields[0],
        "give" if len(fields) > 1 else "gives",
    )


def energy(total, names):
    """The total kinetic energy the parameters give, below LARGEST_ENERGY."""
    if not total <= LARGEST_ENERGY:
        fields, verb = listed(names)
        raise ParameterError(
            f"{fields} {verb} a kinetic energy of {total:.3g}, beyond what float64 holds in a run "
            f"(at most {LARGEST_ENERGY:g}): choose smaller speeds or masses",
            *names,
        )


def frames(expected, names):
    """The frames a run is expected to make, at most MOST_FRAMES."""
    if not expected <= MOST_FRAMES:
        fields, verb = listed(names)
        raise ParameterError(
            f"{fields} {verb} about {expected:.3g} frames, more than {MOST_FRAMES:,}: choose a lower "
            f"frame rate or a shorter run",
            *names,
        )


def placement(n, radius, area, names):
    """n discs of `radius` fit at random in `area`."""
    packing = n * math.pi * radius**2 / area
    if packing > RANDOM_PACKING:
        fields, _ = listed(names)
        raise ParameterError(
            f"{fields}: {n} discs of radius {radius:g} would fill {packing:.3g} of the box; random "
            f"placement jams near 0.547, so at most {RANDOM_PACKING}",
            *names,
        )


def discs_in_rows(n, layers, default, width, what="discs"):
    """The number of `what`: `n`, or `layers` (by default `default`) rows of them across `width`
    diameters, where a scene takes either (giving both is an error, as are more than MOST_DISCS)."""
    if n is not None and layers is not None:
        raise ParameterError(f"{{n}} and {{layers}} both set the {what}' number: give one of them", "n", "layers")
    if n is None:
        n = max(1, round((default if layers is None else layers) * width))
    if not n <= MOST_DISCS:
        raise ParameterError(f"{{layers}} x {{width}} makes {n:,} discs, more than {MOST_DISCS:,}", "layers", "width")
    return n
