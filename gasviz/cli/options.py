"""Command-line options made from the scenes' parameter declarations
(`gasviz.scenes.parameters`): one option for each parameter, its unit, range
and default in the help, in the group the declaration names. The commands
then pass the scene only the options given, so that a quality preset fills
in the rest as it does for `Scene(quality=...)` in Python."""

import functools
import inspect
import sys
from enum import Enum
from typing import Annotated, Optional

import typer
import typer.core
from rich.markup import escape


# click's UsageError, whose kinds (a bad value, a missing argument, an unknown option) typer raises: read
# off typer's public BadParameter, since typer 0.29 carries a copy of click of its own.
UsageError = next(kind for kind in typer.BadParameter.__mro__ if kind.__name__ == "UsageError")

# A flag takes no value: its help shows no type (typer would show <bool>).
FLAG = {"metavar": ""}


@functools.cache
def choice_type(name, choices):
    """An Enum of `choices`: typer lists an Enum's values as the option's choices."""
    return Enum(name, {c: c for c in choices}, type=str)


def option(parameter, name=None, flag=None, hidden=False):
    """The command-line option of a declared parameter, as a keyword parameter
    of the command's signature (what typer reads); `name` and `flag` in place
    of the parameter's own (an old name's option, `hidden` from --help)."""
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
    flag = flag or parameter.flag
    names = (f"{flag}/--no-{flag[2:]}",) if parameter.kind == "flag" else (flag,)
    # escape(): the [unit; range] of the help is text, not rich's markup.
    info = typer.Option(
        *names,
        help=escape(parameter.described()),
        rich_help_panel=parameter.group,
        show_default=show,
        hidden=hidden,
        **FLAG if parameter.kind == "flag" else {},
    )
    return inspect.Parameter(
        name or parameter.name, inspect.Parameter.KEYWORD_ONLY, default=default, annotation=Annotated[annotation, info]
    )


def options_of(parameters):
    """The options of declared parameters: one each, and a hidden one for each old name (see Parameter.aliases)."""
    return [option(p) for p in parameters] + [
        option(p, alias, "--" + alias.replace("_", "-"), hidden=True) for p in parameters for alias in p.aliases
    ]


def keyword(name, annotation, default, help, panel, *names, **extra):
    """A command option that is no scene's parameter."""
    # escape(): brackets in the help ([[change]] tables) are text, not rich's markup.
    info = typer.Option(*names, help=escape(help), rich_help_panel=panel, **FLAG if annotation is bool else {}, **extra)
    return inspect.Parameter(
        name, inspect.Parameter.KEYWORD_ONLY, default=default, annotation=Annotated[annotation, info]
    )


class PlainHelp:
    """--help shown as the flag it is, with no type (typer shows <bool> for it)."""

    def get_help_option(self, ctx):
        help_option = super().get_help_option(ctx)
        if help_option is not None:
            help_option.metavar = ""
        return help_option


class Command(PlainHelp, typer.core.TyperCommand):
    """A command of gasviz's (see PlainHelp)."""


class Group(PlainHelp, typer.core.TyperGroup):
    """A group of gasviz's commands (see PlainHelp). An option's bad value or type, a missing argument
    or an unknown option ends the command with one line naming it, and exit code 2, as every other bad
    value does (click would print its usage and a box around the message)."""

    def main(self, args=None, prog_name=None, complete_var=None, standalone_mode=True, **extra):
        if not standalone_mode:
            return super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
        try:
            result = super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
        except UsageError as error:
            command = error.ctx.command_path if error.ctx is not None else "gasviz"
            typer.echo(f"Error: {error.format_message()} ({command} --help lists what it takes)", err=True)
            sys.exit(error.exit_code)
        except typer.Abort:  # end of input at a prompt
            typer.echo("Aborted.", err=True)
            sys.exit(1)
        sys.exit(result if isinstance(result, int) else 0)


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
