"""A scene's declared parameters as notebook widgets: a slider over a number's
range (logarithmic where it spans decades), a choice, a box for a flag, text
for a list or an optional value; and what a widget says, read back as the
parameter takes it."""

import html
import math
import threading

import ipywidgets as widgets
import numpy as np

from ..scenes.checks import ParameterError
from ..scenes.parameters import numbers_in


# A slider spans at most this ratio of its parameter's default either way
# where the declared range is open or wider (mass 1e-6 to 1e6, say).
SLIDER_DECADES = 3


SLIDER_STEPS = 1000


INT_SLIDER_MOST = 10_000  # a count with a wider range gets a box, not a slider


def in_background(button, status, job, name):
    """Run `job` on a thread of its own (the kernel stays free for the viewer's
    events; the engine's kernels release the GIL) with `button` disabled; what
    it returns, or the error it raises, goes into `status`, where the user looks."""

    def work():
        button.disabled = True
        try:
            status.value = job() or status.value
        except Exception as error:
            status.value = f"<span style='color:#c00'>{html.escape(str(error) or type(error).__name__)}</span>"
        finally:
            button.disabled = False

    threading.Thread(target=work, name=name, daemon=True).start()


LABELLED = dict(style={"description_width": "190px"}, layout=widgets.Layout(width="470px"))


def label_of(parameter):
    return parameter.name.replace("_", " ") + (f" ({parameter.unit})" if parameter.unit else "")


def control(parameter, value):
    """The widget for one declared parameter, showing `value`: a slider over the
    parameter's range for a number (logarithmic where it spans decades), a
    choice for a choice, a box for a flag, text for a list or an optional value."""
    common = dict(description=label_of(parameter), tooltip=parameter.described(), **LABELLED)
    kind = parameter.kind
    if kind == "choice":
        return widgets.Dropdown(options=list(parameter.choices), value=value, **common)
    if kind == "flag":
        return widgets.Checkbox(value=bool(value), indent=False, **common)
    if kind == "numbers" or parameter.optional:
        return widgets.Text(value=as_text(value), placeholder="default" if parameter.optional else "", **common)
    if kind == "count":
        low, high = int(parameter.low), int(min(parameter.high, 2**31 - 1))
        if high - low <= INT_SLIDER_MOST:
            return widgets.IntSlider(value=value, min=low, max=high, **common)
        return widgets.BoundedIntText(value=value, min=low, max=high, **common)
    low, high = parameter.low, parameter.high
    if math.isfinite(high) and (
        low < 0 or (low == 0 and parameter.low_included) or (low > 0 and high / low <= 10**SLIDER_DECADES)
    ):
        # A closed range of a few decades (restitution 0 to 1): the whole of it, linear.
        low = min(low + (0.0 if parameter.low_included else (high - low) / SLIDER_STEPS), value)
        slider = widgets.FloatSlider(
            min=low, max=high, step=(high - low) / SLIDER_STEPS, readout_format=".3g", **common
        )
    elif value > 0 and low >= 0:
        # Decades either side of the value, on a logarithmic scale (a mass ratio, a speed).
        low, high = log_span(parameter, value)
        slider = widgets.FloatLogSlider(
            base=10, min=low, max=high, step=(high - low) / SLIDER_STEPS, readout_format=".3g", **common
        )
    else:
        # A value no logarithmic scale reaches (t_c = 0: off): typed.
        return widgets.BoundedFloatText(value=value, min=max(low, -1e300), max=min(high, 1e300), **common)
    slider.value = value  # after the ends: given with them, it is clamped to the default ends first
    return slider


def log_span(parameter, value):
    """A logarithmic slider's ends (as exponents): SLIDER_DECADES either side of `value`, within the range."""
    return (
        math.log10(max(parameter.low, value * 10.0**-SLIDER_DECADES)),
        math.log10(min(parameter.high, value * 10.0**SLIDER_DECADES)),
    )


def as_text(value):
    """A value as a text control shows it: numbers separated by commas, nothing for None."""
    return "" if value is None else ", ".join(f"{v:g}" for v in np.atleast_1d(value))


def value_of(parameter, widget):
    """What a control says, as the parameter takes it (text read as numbers)."""
    if isinstance(widget, widgets.Text):
        text = widget.value.strip()
        if not text:
            return None
        try:
            numbers = numbers_in(text)
        except ValueError as error:
            raise ParameterError(f"{{{parameter.name}}} {error}", parameter.name) from None
        if parameter.kind == "numbers":
            return numbers
        if len(numbers) > 1:
            raise ParameterError(f"{{{parameter.name}}} takes one value, got {text!r}", parameter.name)
        return int(numbers[0]) if parameter.kind == "count" and numbers[0].is_integer() else numbers[0]
    return widget.value
