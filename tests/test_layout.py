"""The house's layout: the engine knows nothing of the application, and no two
modules import each other, however indirectly (an import inside a function
counts: it is a dependency all the same)."""

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("sim", "gasviz")


def module_name(path):
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imports_of(path):
    """The project's modules `path` imports, anywhere in it (absolute names; a package stands for its __init__)."""
    name = module_name(path)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = package
            for _ in range(node.level - 1):
                base = base.rpartition(".")[0]
            target = f"{base}.{node.module}" if node.level and node.module else (node.module or base)
            found.add(target)
            found.update(f"{target}.{alias.name}" for alias in node.names)  # `from . import picture`
    return found


def graph():
    modules = {module_name(p): p for package in PACKAGES for p in (ROOT / package).rglob("*.py")}
    edges = {}
    for name, path in modules.items():
        edges[name] = {
            target
            for target in imports_of(path)
            if target in modules and target != name and not name.startswith(target + ".")
        }
    return edges


def test_the_engine_imports_nothing_of_the_application_nor_rerun():
    for name, path in ((module_name(p), p) for p in (ROOT / "sim").rglob("*.py")):
        outside = {m for m in imports_of(path) if m.split(".")[0] in ("gasviz", "rerun", "typer", "matplotlib")}
        assert not outside, f"{name} imports {sorted(outside)}"


def test_no_module_imports_itself_through_others():
    edges = graph()
    cycles = []

    def visit(node, path, seen):
        for target in edges[node]:
            if target == path[0]:
                cycles.append(path + [target])
            elif target not in seen and target > path[0]:  # each cycle found once, from its least module
                seen.add(target)
                visit(target, path + [target], seen)

    for start in sorted(edges):
        visit(start, [start], {start})
    assert not cycles, "import circles: " + "; ".join(" -> ".join(cycle) for cycle in cycles[:5])
