"""A scene's parameters, declared once: name, default, unit, range and help.

The declaration is the one source for everything that speaks of a parameter:
the scene's constructor checks each value against it, the summary and the
recording list the values under its names, the quality presets fill them in,
and the command line makes one option of each, with the unit, the range and
the default in its help (`gasviz.cli`).
"""

import dataclasses
import math
import numbers
import warnings
from typing import Optional

from .checks import ParameterError, span

# The groups of a command's options in --help.
PHYSICS = "Physics"
RUN = "Run"
RECORDING = "Frames and recording"


@dataclasses.dataclass(frozen=True)
class Parameter:
    """One parameter of a scene.

    kind: "number" (a float in the range low..high, ends included as said),
    "count" (a whole number from low to high), "numbers" (a non-empty list of
    numbers in the range), "choice" (one of `choices`) or "flag" (a bool).
    optional: None is a value too (what it means: in `help`).
    option: its command-line name, where it is not --name-with-dashes.
    aliases: names it had before (kept for one release): Python takes them as
    keywords, with a DeprecationWarning, and the command line as hidden options.
    tested: (low, high), where the stability tests cover less than the range
    taken: the help then gives both, the range that works and the hard limit.
    """

    name: str
    default: object
    help: str
    unit: str = ""
    kind: str = "number"
    low: float = 0.0
    high: float = math.inf
    low_included: bool = False
    high_included: bool = True
    optional: bool = False
    choices: tuple = ()
    group: str = PHYSICS
    option: Optional[str] = None
    aliases: tuple = ()
    tested: Optional[tuple] = None

    def but(self, **changes):
        """The same parameter with some fields changed (another scene's default, say)."""
        return dataclasses.replace(self, **changes)

    @property
    def flag(self):
        return self.option or "--" + self.name.replace("_", "-")

    def check(self, value):
        """`value` if it is in range (a float for a number), else ParameterError naming it."""
        if value is None and self.optional:
            return None
        if self.kind == "number":
            return self._number(value)
        if self.kind == "numbers":
            if isinstance(value, (str, bytes)) or not hasattr(value, "__iter__") or not len(value := list(value)):
                raise ParameterError(f"{{{self.name}}} must be one number or more, got {value!r}", self.name)
            return tuple(self._number(v) for v in value)
        if self.kind == "count":
            if isinstance(value, bool) or not isinstance(value, numbers.Integral) or not self.low <= value <= self.high:
                raise ParameterError(f"{{{self.name}}} must be {self.range()}, got {value!r}", self.name)
            return int(value)
        if self.kind == "choice":
            if value not in self.choices:
                raise ParameterError(
                    f"{{{self.name}}} must be one of {', '.join(self.choices)}, got {value!r}", self.name
                )
            return value
        if not isinstance(value, bool):
            raise ParameterError(f"{{{self.name}}} must be True or False, got {value!r}", self.name)
        return value

    def _number(self, value):
        real = isinstance(value, numbers.Real) and not isinstance(value, bool)
        if not (
            real
            and math.isfinite(value)
            and (value >= self.low if self.low_included else value > self.low)
            and (value <= self.high if self.high_included else value < self.high)
        ):
            raise ParameterError(f"{{{self.name}}} must be {self.range()}, got {value!r}", self.name)
        return float(value)

    def range(self):
        """The values that work, in words."""
        if self.kind in ("number", "numbers"):
            return span(self.low, self.high, self.low_included, self.high_included)
        if self.kind == "count":
            return f"a whole number from {self.low:g}" + (f" to {int(self.high):,}" if self.high < math.inf else " up")
        return ""

    def described(self):
        """The help text with the unit and the range: what --help shows."""
        taken = self.range()
        if self.tested is not None:
            taken = f"works from {self.tested[0]:g} to {self.tested[1]:g} (tested); the limit: {taken}"
        extra = "; ".join(part for part in (self.unit, taken) if part)
        return f"{self.help} [{extra}]" if extra else self.help


def numbers_in(text):
    """The numbers in `text`, separated by commas; ValueError saying what is wrong."""
    try:
        values = [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise ValueError(f"must be numbers separated by commas, got {text!r}") from None
    if not values:
        raise ValueError("give at least one value")
    return values


def scannable(parameters):
    """The parameters a scan may vary, by their option names (mass-ratio): the physics' numbers and counts."""
    return {p.flag[2:]: p for p in parameters if p.group == PHYSICS and p.kind in ("number", "count")}


def spelling(parameters):
    """name -> its command-line option (an old name: its own; a name no parameter has: --name-with-dashes)."""
    flags = {p.name: p.flag for p in parameters}
    return lambda name: flags.get(name, "--" + name.replace("_", "-"))


def declared(parameters, name):
    """The parameter called `name` among `parameters`, or None."""
    return next((p for p in parameters if p.name == name), None)


class Renamed(DeprecationWarning):
    """An old name of a parameter was used (see Parameter.aliases); `spelled(spell)` names both as `spell` does."""

    def __init__(self, old, new):
        self.old, self.new = old, new
        super().__init__(self.spelled(str))

    def spelled(self, spell):
        return f"{spell(self.old)} is now {spell(self.new)}; the old name goes in the next release"


def renamed(parameters, given):
    """`given` with each parameter's old name (its aliases) replaced by its
    name: a Renamed warning for each old name, a ParameterError where both
    names are given."""
    out = dict(given)
    for p in parameters:
        for alias in p.aliases:
            if alias not in out:
                continue
            if p.name in out:
                raise ParameterError(f"{{{alias}}} is the old name of {{{p.name}}}: give one of them", alias, p.name)
            warnings.warn(Renamed(alias, p.name), stacklevel=5)  # at the caller of Scene(...)
            out[p.name] = out.pop(alias)
    return out


def resolve(parameters, preset, given, scene):
    """The value of every parameter: its default, then the preset's, then the
    one given (which wins); each checked. An old name (see `renamed`) stands
    for its parameter; a name no parameter has is a TypeError, as an unknown
    keyword argument is."""
    given = renamed(parameters, given)
    names = {p.name for p in parameters}
    for name in given:
        if name not in names:
            raise TypeError(f"{scene} has no parameter {name!r}; it has {', '.join(sorted(names))}")
    values = {p.name: p.default for p in parameters} | preset | given
    return {p.name: p.check(values[p.name]) for p in parameters}
