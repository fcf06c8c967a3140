"""Every example in the docs works as written: each Python block runs, each
`gasviz` command line parses (its command and options exist, its values are
of their types), and each TOML block reads as the file it shows (a scene, a
part of one, a file of changes, a session)."""

import re
import shlex
from pathlib import Path

import pytest
import typer

from gasviz.cli.commands import app

ROOT = Path(__file__).resolve().parent.parent
PAGES = [ROOT / "README.md", ROOT / "CONTRIBUTING.md", *sorted((ROOT / "docs").glob("*.md"))]


def blocks(language):
    """(page, number, text) of every fenced block in `language`."""
    found = []
    for page in PAGES:
        for k, (lang, text) in enumerate(re.findall(r"```(\w*)\n(.*?)```", page.read_text(), re.S)):
            if lang == language:
                found.append(pytest.param(page, text, id=f"{page.name}-{k}"))
    return found


def command_lines():
    """Each `gasviz ...` command of the shell blocks (after && too), as its arguments."""
    found = []
    for param in blocks("bash"):
        page, text = param.values
        for line in text.splitlines():
            for part in line.split("#")[0].split("&&"):
                words = shlex.split(part)
                if words[:1] == ["gasviz"]:
                    found.append(pytest.param(words[1:], id=f"{page.name}: {' '.join(words)}"[:100]))
    return found


@pytest.mark.parametrize("page, text", blocks("python"))
def test_each_python_example_runs_as_written(page, text, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # what an example writes (recordings/...) lands here
    (tmp_path / "recordings").mkdir()
    (tmp_path / "examples").symlink_to(ROOT / "examples")
    exec(compile(text, f"{page.name} example", "exec"), {"__name__": "__example__"})


def parsed(command, name, arguments, parent=None):
    """Parse `arguments` as `command` would, down through its groups, without running anything: an
    unknown command or option, or a value not of its type, raises as on the command line."""
    context = command.make_context(name, list(arguments), parent=parent)
    if hasattr(command, "resolve_command"):  # a group: the rest is a command of it and that one's arguments
        name, chosen, rest = command.resolve_command(context, context._protected_args + context.args)
        parsed(chosen, name, rest, context)


@pytest.mark.parametrize("arguments", command_lines())
def test_each_command_line_names_a_command_and_options_it_takes(arguments):
    parsed(typer.main.get_command(app), "gasviz", arguments)


def toml_blocks():
    return blocks("toml")


@pytest.mark.parametrize("page, text", toml_blocks())
def test_each_toml_example_reads_as_the_file_it_shows(page, text, tmp_path):
    import tomllib

    from gasviz.scenes import CraterScene
    from gasviz.scenes.changes import check, read_changes
    from gasviz.scenes.from_file import read, session_of

    raw = tomllib.loads(text)
    path = tmp_path / "example.toml"
    if "scene" in raw:
        path.write_text(text)
        session_of(path, raw)
    elif set(raw) == {"change"}:
        path.write_text(text)
        check(read_changes(path), CraterScene())  # the crater has every group the examples name
    elif set(raw) == {"stop"} and "frame" in raw["stop"]:
        path.write_text('scene = "crater"\n\n' + text)
        session_of(path, tomllib.loads(path.read_text()))
    else:
        # A scene file, or some of its tables: the rest given (a group of discs and a stop) where they are not.
        rest = "" if "[[group]]" in text else '[[group]]\nname = "gas"\nn = 20\nradius = 0.01\ntemperature = 1.0\n'
        rest += "" if "[stop]" in text else "[stop]\nuntil_time = 1.0\n"
        path.write_text(rest + text)
        read(path)
