"""The package's import structure, read from its source with :mod:`ast` (nothing is imported):
no import cycle among seatopt's modules; the subpackages in layers, each importing only
from those below it (:data:`LAYERS`), the physics from nothing else of seatopt; and the
command line kept in :mod:`seatopt.cli`, the only package that imports argparse and the
one no other module imports.

Every import counts, at module level or inside a function (a function-level import still
ties the two modules together: it only defers the cycle to the first call).
"""

from __future__ import annotations

import ast
import functools
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = "seatopt"
CLI = f"{PACKAGE}.cli"
# The subpackages from the bottom up: a module may import from its own layer and those
# below it, never from one above.  The top-level modules (file formats, bounds, records,
# problem files, plots) sit between them and are held by the cycle test.
LAYERS = ("physics", "naca1332", "sizing", "studies", "cli")


@dataclass(frozen=True)
class Import:
    """One imported name, resolved: the module it reaches and where it is written."""

    importer: str
    target: str
    line: int


def _module_name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


@functools.cache
def _sources() -> dict[str, Path]:
    """Every module of the package by its dotted name (a package by its ``__init__``)."""
    files = sorted((ROOT / PACKAGE).rglob("*.py"))
    return {_module_name(p): p for p in files if "__pycache__" not in p.parts}


def _resolve(name: str, modules: set[str]) -> str:
    """The module a dotted name reaches: itself, or its longest prefix that is one of ours
    (``seatopt.sizing.solve`` is the function ``solve`` of ``seatopt.sizing``); a name
    outside the package is returned as written."""
    probe = name
    while probe:
        if probe in modules:
            return probe
        probe = probe.rpartition(".")[0]
    return name


def _imports(module: str, path: Path, modules: set[str]) -> Iterator[Import]:
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield Import(module, _resolve(alias.name, modules), node.lineno)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package
                for _ in range(node.level - 1):
                    base = base.rpartition(".")[0]
                source = f"{base}.{node.module}" if node.module else base
            else:
                source = node.module or ""
            for alias in node.names:
                # ``from a import b`` reaches the module a.b if there is one, else a itself.
                yield Import(module, _resolve(f"{source}.{alias.name}", modules), node.lineno)


@functools.cache
def _all_imports() -> tuple[Import, ...]:
    sources = _sources()
    modules = set(sources)
    return tuple(imp for name, path in sources.items() for imp in _imports(name, path, modules))


def _graph(imports: tuple[Import, ...]) -> dict[str, set[str]]:
    modules = set(_sources())
    graph: dict[str, set[str]] = {m: set() for m in modules}
    for imp in imports:
        if imp.target in modules and imp.target != imp.importer:
            graph[imp.importer].add(imp.target)
    return graph


def _cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One cycle of the graph as a chain of modules (the first repeated at the end), or
    None if there is none: depth-first search, a cycle being an edge back onto the path."""
    done: set[str] = set()
    for root in sorted(graph):
        if root in done:
            continue
        path: list[str] = [root]
        on_path = {root}
        stack = [iter(sorted(graph[root]))]
        while stack:
            nxt = next(stack[-1], None)
            if nxt is None:
                stack.pop()
                done.add(path[-1])
                on_path.discard(path.pop())
            elif nxt in on_path:
                return path[path.index(nxt) :] + [nxt]
            elif nxt not in done:
                path.append(nxt)
                on_path.add(nxt)
                stack.append(iter(sorted(graph[nxt])))
    return None


def _outside_cli(imp: Import) -> bool:
    return imp.importer != CLI and not imp.importer.startswith(f"{CLI}.")


def _where(imp: Import) -> str:
    return f"{_sources()[imp.importer].relative_to(ROOT)}:{imp.line}"


def test_the_walk_resolves_every_form_of_import():
    """The resolution itself, on the forms the package uses, so that a graph without a
    cycle is not merely a graph without edges."""
    graph = _graph(_all_imports())
    assert "seatopt.naca1332.formulas" in graph["seatopt"]  # from .naca1332 import formulas
    assert "seatopt.physics.pulses" in graph["seatopt.naca1332.formulas"]  # from ..physics…
    assert "seatopt.bounds" in graph["seatopt.sizing.certify"]  # from ..bounds import …
    assert "seatopt.sizing" in graph["seatopt.studies.pareto"]  # from ..sizing import solve
    assert "seatopt.sizing.exact" in graph["seatopt.plots"]  # inside a function
    assert "seatopt" in graph["seatopt.provenance"]  # from . import __version__
    assert "seatopt.cli.options" in graph["seatopt.cli.bound"]
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b"}, "b": set(), "c": {"b"}}) is None


def test_no_import_cycle_among_the_modules():
    graph = _graph(_all_imports())
    cycle = _cycle(graph)
    assert cycle is None, "import cycle: " + " -> ".join(cycle)


def test_only_the_command_line_imports_argparse():
    found = [
        _where(imp)
        for imp in _all_imports()
        if _outside_cli(imp) and (imp.target == "argparse" or imp.target.startswith("argparse."))
    ]
    assert not found, "argparse imported outside seatopt/cli/: " + ", ".join(found)


def test_nothing_below_the_command_line_imports_it():
    found = [
        f"{_where(imp)} ({imp.target})"
        for imp in _all_imports()
        if _outside_cli(imp) and (imp.target == CLI or imp.target.startswith(f"{CLI}."))
    ]
    assert not found, "seatopt.cli imported outside seatopt/cli/: " + ", ".join(found)


def _layer(module: str) -> int | None:
    parts = module.split(".")
    if len(parts) < 2 or parts[1] not in LAYERS:
        return None
    return LAYERS.index(parts[1])


def test_every_subpackage_imports_only_from_the_layers_below_it():
    found = [
        f"{_where(imp)} ({imp.target})"
        for imp in _all_imports()
        if (low := _layer(imp.importer)) is not None
        and (high := _layer(imp.target)) is not None
        and high > low
    ]
    assert not found, "upward imports between subpackages: " + ", ".join(found)


def test_the_physics_imports_nothing_else_of_seatopt():
    physics = f"{PACKAGE}.physics"
    found = [
        f"{_where(imp)} ({imp.target})"
        for imp in _all_imports()
        if imp.importer.startswith(physics)
        and imp.target.startswith(f"{PACKAGE}.")
        and not imp.target.startswith(physics)
    ]
    assert not found, "seatopt.physics imports from above it: " + ", ".join(found)


# A room a reader can hold in mind: a module of one concept, a class of one role.  "About"
# 800 and 200 lines, so the limits sit a little above; a split is by responsibility.
MAX_MODULE_LINES = 850
MAX_CLASS_LINES = 220


def test_no_module_or_class_is_too_large_to_read():
    found = []
    for name, path in _sources().items():
        text = path.read_text(encoding="utf-8")
        if (lines := text.count("\n")) > MAX_MODULE_LINES:
            found.append(f"{name}: {lines} lines")
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, ast.ClassDef):
                length = node.end_lineno - node.lineno + 1
                if length > MAX_CLASS_LINES:
                    found.append(f"{name}.{node.name}: class of {length} lines")
    assert not found, "too large: " + ", ".join(found)
