"""Command-line options made from the scenes' parameter declarations
(`gasviz.scenes.parameters`): one option for each parameter, its unit, range
and default in the help, in the group the declaration names. The commands
then pass the scene only the options given, so that a quality preset fills
in the rest as it does for `Scene(quality=...)` in Python."""

import functools
import inspect
from enum import Enum
from typing import Annotated, Optional

import typer
from rich.markup import escape


@functools.cache
def choice_type(name, choices):
    """An Enum of `choices`: typer lists an Enum's values as the option's choices."""
    return Enum(name, {c: c for c in choices}, type=str)


def option(parameter):
    """The command-line option of a declared parameter, as a keyword parameter
    of the command's signature (what typer reads)."""
    default, show = parameter.default, parameter.default is not None
    if parameter.kind == "number":
        annotation = float
    elif parameter.kind == "count":
        annotation = int
    elif parameter.kind == "numbers":
        annotation, default = list[float], list(default)
    elif parameter.kind == "choice":
        annotation = choice_type(parameter.name.title(), parameter.choices)
        default = None if default is None else annotation(default)
    else:
        annotation = bool
    if parameter.optional and parameter.kind != "numbers":
        annotation = Optional[annotation]
    flag = parameter.flag
    names = (f"{flag}/--no-{flag[2:]}",) if parameter.kind == "flag" else (flag,)
    # escape(): the [unit; range] of the help is text, not rich's markup.
    info = typer.Option(*names, help=escape(parameter.described()), rich_help_panel=parameter.group, show_default=show)
    return inspect.Parameter(parameter.name, inspect.Parameter.KEYWORD_ONLY, default=default,
                             annotation=Annotated[annotation, info])


def keyword(name, annotation, default, help, panel, *names, **extra):
    """A command option that is no scene's parameter."""
    info = typer.Option(*names, help=help, rich_help_panel=panel, **extra)
    return inspect.Parameter(name, inspect.Parameter.KEYWORD_ONLY, default=default,
                             annotation=Annotated[annotation, info])


CONTEXT = inspect.Parameter("ctx", inspect.Parameter.POSITIONAL_OR_KEYWORD, annotation=typer.Context)


def command(function, options, doc):
    """`function(ctx, **values)` as a typer command taking `options` (inspect.Parameters)."""
    def run(ctx, **values):
        return function(ctx, **values)

    run.__signature__ = inspect.Signature([CONTEXT, *options])
    run.__doc__ = doc
    return run


def plain(value):
    """An option's value as a scene takes it."""
    if isinstance(value, Enum):
        return value.value
    return tuple(value) if isinstance(value, list) else value


def given(ctx, values):
    """The values given on the command line, not left at their defaults."""
    # By name: typer 0.29 carries its own copy of click's ParameterSource.
    return {name: plain(value) for name, value in values.items() if ctx.get_parameter_source(name).name != "DEFAULT"}

