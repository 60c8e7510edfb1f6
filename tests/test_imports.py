"""The library's modules import only downward: no module imports a module
that imports it back, directly or through others, and library imports sit
at the top of a module (an import inside a function hides a circle, or is
one that breaks none and belongs at the top). The repository's other
packages (benchmarks, the load test, the site build) have no circles
either."""

from __future__ import annotations

import ast
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "splinekit"
#: the other Python packages of the repository: the same rule holds there
TOOLS = [ROOT / "benchmarks", ROOT / "deploy" / "loadtest", ROOT / "docs"]


def module_names(package: pathlib.Path,
                 root: pathlib.Path | None = None) -> dict[str, pathlib.Path]:
    """Dotted name (from ``root``, default the package's folder) -> file of
    every module below ``package``."""
    names = {}
    for path in package.rglob("*.py"):
        parts = path.relative_to(root or package.parent).with_suffix("").parts
        names[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    return names


def imports_of(name: str, path: pathlib.Path, modules: dict) -> dict[str, set[str]]:
    """The library modules that module ``name`` imports, at the top
    (``"top"``) and inside functions (``"inner"``)."""
    package = path.name == "__init__.py"
    found: dict[str, set[str]] = {"top": set(), "inner": set()}

    def absolute(level: int, target: str | None) -> str:
        base = name.split(".")[: None if package else -1]
        base = base[: len(base) - (level - 1)]
        return ".".join(base + ([target] if target else []))

    def visit(node: ast.AST, inner: bool) -> None:
        for child in ast.iter_child_nodes(node):
            names: list[str] = []
            if isinstance(child, ast.ImportFrom):
                source = absolute(child.level, child.module) if child.level else child.module
                names = [source] + [f"{source}.{alias.name}" for alias in child.names]
            elif isinstance(child, ast.Import):
                names = [alias.name for alias in child.names]
            found["inner" if inner else "top"].update(n for n in names if n in modules)
            visit(child, inner or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)))

    visit(ast.parse(path.read_text(encoding="utf-8")), False)
    return found


def circles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Every loop of the import graph found by a depth-first walk."""
    loops, state = [], {}

    def walk(node: str, trail: list[str]) -> None:
        state[node] = "open"
        for target in sorted(graph.get(node, ())):
            if state.get(target) == "open":
                loops.append(trail[trail.index(target):] + [target])
            elif target not in state:
                walk(target, trail + [target])
        state[node] = "done"

    for node in sorted(graph):
        if node not in state:
            walk(node, [node])
    return loops


def library_graph(package: pathlib.Path, root: pathlib.Path | None = None) -> tuple[dict, dict]:
    modules = module_names(package, root)
    found = {name: imports_of(name, path, modules) for name, path in modules.items()}
    # an __init__ only hands names on: a package importing its own modules,
    # and a module importing its package's face, are no circle of modules
    faces = {name for name, path in modules.items() if path.name == "__init__.py"}
    graph = {
        name: {target for target in imports["top"] | imports["inner"] if target not in faces}
        for name, imports in found.items() if name not in faces
    }
    return graph, found


GRAPH, FOUND = library_graph(PACKAGE)


def test_the_graph_is_read():
    assert "splinekit.segments" in GRAPH["splinekit.bezier"]
    assert "splinekit.curve" in GRAPH["splinekit.segments"]
    assert "splinekit.keyframes" in GRAPH["splinekit.keyfile"]
    assert len(GRAPH) > 20


def test_a_circle_is_found(tmp_path):
    package = tmp_path / "splinekit"
    package.mkdir()
    (package / "__init__.py").write_text("from .a import f\n")
    (package / "a.py").write_text("from .b import g\n\ndef f():\n    return g\n")
    (package / "b.py").write_text("def g():\n    from .a import f\n    return f\n")
    (package / "c.py").write_text("from . import b\n")
    graph, found = library_graph(package)
    assert found["splinekit.b"]["inner"] == {"splinekit.a"}
    assert graph["splinekit.c"] == {"splinekit.b"}
    assert circles(graph) == [["splinekit.a", "splinekit.b", "splinekit.a"]]


def test_no_module_imports_a_module_that_imports_it_back():
    loops = circles(GRAPH)
    assert not loops, "import circles: " + "; ".join(" -> ".join(loop) for loop in loops)


@pytest.mark.parametrize("package", TOOLS, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_the_tools_have_no_import_circles_either(package):
    graph, _ = library_graph(package, ROOT)
    # read, under their dotted names from the repository's root, imports and all
    assert len(graph) > 2 and any(graph.values())
    loops = circles(graph)
    assert not loops, "import circles: " + "; ".join(" -> ".join(loop) for loop in loops)


@pytest.mark.parametrize("name", sorted(FOUND))
def test_library_imports_sit_at_the_top(name):
    inner = FOUND[name]["inner"]
    assert not inner, f"{name} imports {sorted(inner)} inside a function"
