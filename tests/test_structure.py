"""The house reads as the data flow (issue 24): no import circle inside ``lfd/``, no import from a lower floor to a
higher one, and no module that reaches into another module's private names.

The oracle is the source text itself, read with :mod:`ast` (nothing is imported): every ``import`` and
``from ... import`` statement of every module under ``lfd/``, at module level or inside a function (a circle that
only a function-level import closes still ties two rooms together), with relative imports resolved against the
importing module's package.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "lfd"

#: The floors, bottom first, as the data flow: a module may import from its own floor and the floors below it.
#: A module belongs to the floor of the longest prefix below that matches its dotted name.
FLOORS: list[tuple[str, tuple[str, ...]]] = [
    # the data model, and the private helpers (compiled kernels shared by sampling, metrics and online streams),
    # and the lock file, which read nothing of lfd above them
    ("demos", ("lfd.demos", "lfd._cache", "lfd._lazy", "lfd._command_signals", "lfd._arguments", "lfd.lock",
               "lfd._progress", "lfd.sampling._kernel")),
    # distances between point sets and synchrony measures: optimal delta (paper Sec. III-A) steps by the Hausdorff
    # distance, so the measures sit below spatial sampling
    ("measures", ("lfd.metrics",)),
    # spatial sampling, delta optimisation, uniform-time resampling, and re-timing a sampled curve
    ("sampling", ("lfd.sampling", "lfd.retime")),
    # run-time streams and phase estimation (they step with the sampling kernels)
    ("online", ("lfd.online",)),
    ("align", ("lfd.align",)),
    # every metric of one alignment (it reads an Alignment and the aligners' common grid)
    ("scores", ("lfd.metrics.summary",)),
    # loaders, and the LeRobot format in both directions (its run-time state reads lfd.online)
    ("datasets", ("lfd.datasets", "lfd.lerobot")),
    # figures, one function per figure (matplotlib only: it reads nothing of lfd), drawn by the runner and the report
    ("figures", ("lfd.figures",)),
    # stages and the runner
    ("pipeline", ("lfd.pipeline",)),
    ("report", ("lfd.report",)),
    # the package face (re-exports for notebooks), the command line and the cache warmer it runs
    ("cli", ("lfd", "lfd.cli", "lfd.warm")),
]

#: Names that are metadata, not code: reading them (``from lfd import __version__``) is no dependency.
METADATA = {"__version__"}


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


MODULES: dict[str, Path] = {_module_name(path): path for path in sorted(PACKAGE.rglob("*.py"))}


def _is_private(module: str) -> bool:
    """A module meant to be read by its neighbours only (``lfd._cache``, ``lfd.align._grid``)."""
    return any(part.startswith("_") for part in module.split("."))


def _floor(module: str) -> int:
    best, floor = -1, None
    for number, (_, prefixes) in enumerate(FLOORS):
        for prefix in prefixes:
            if (module == prefix or module.startswith(prefix + ".")) and len(prefix) > best:
                best, floor = len(prefix), number
    assert floor is not None, f"{module} has no floor in FLOORS: add it"
    return floor


def _imports(module: str) -> list[tuple[str, int, list[str]]]:
    """Every lfd module that ``module`` imports: (target, line, names read from it)."""
    path = MODULES[module]
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    found = []
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            found.extend((alias.name, node.lineno, []) for alias in node.names if alias.name in MODULES)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - (node.level - 1)]
                source = ".".join(base + ([node.module] if node.module else []))
            else:
                source = node.module or ""
            if source not in MODULES:
                continue
            names = []
            for alias in node.names:
                if f"{source}.{alias.name}" in MODULES:  # ``from lfd.align import gmr``: the submodule itself
                    found.append((f"{source}.{alias.name}", node.lineno, []))
                elif alias.name not in METADATA:
                    names.append(alias.name)
            if names:
                found.append((source, node.lineno, names))
    return found


GRAPH: dict[str, list[tuple[str, int, list[str]]]] = {module: _imports(module) for module in MODULES}


def _circles(graph: dict[str, list[tuple[str, int, list[str]]]]) -> list[list[str]]:
    """The strongly connected components of more than one module of ``graph`` (Tarjan), each sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    components = []

    def visit(module: str) -> None:
        index[module] = low[module] = len(index)
        stack.append(module)
        on_stack.add(module)
        for target, _, _ in graph[module]:
            if target == module:
                continue
            if target not in index:
                visit(target)
                low[module] = min(low[module], low[target])
            elif target in on_stack:
                low[module] = min(low[module], index[target])
        if low[module] == index[module]:
            component = []
            while True:
                member = stack.pop()
                on_stack.discard(member)
                component.append(member)
                if member == module:
                    break
            if len(component) > 1:
                components.append(sorted(component))

    for module in graph:
        if module not in index:
            visit(module)
    return sorted(components)


def _edges_within(component: list[str]) -> list[str]:
    members = set(component)
    return [f"{source}:{line} -> {target}" for source in component for target, line, _ in GRAPH[source]
            if target in members and target != source]


def test_the_walk_sees_the_modules_and_their_imports():
    """The walk on the real tree: the modules by name, a module-level import and the command line's function-level
    ones (its imports of the pipeline are all inside functions)."""
    assert {"lfd", "lfd.demos", "lfd.sampling", "lfd.cli", "lfd.pipeline.instantiate"} <= set(MODULES)
    assert any(target == "lfd.demos" for target, _, _ in GRAPH["lfd.sampling.spatial"])
    assert any(target.startswith("lfd.pipeline") for target, _, _ in GRAPH["lfd.cli"])  # imported in functions


def test_a_circle_of_three_is_found_and_a_chain_is_not():
    """``_circles`` on hand-made graphs: a -> b -> c -> a is one circle (d hangs off it); a chain has none."""
    def graph(edges):
        nodes = {node for edge in edges for node in edge}
        return {node: [(target, 1, []) for source, target in edges if source == node] for node in sorted(nodes)}

    assert _circles(graph([("a", "b"), ("b", "c"), ("c", "a"), ("c", "d")])) == [["a", "b", "c"]]
    assert _circles(graph([("a", "b"), ("b", "c"), ("a", "c")])) == []


def test_every_module_has_a_floor():
    missing = [module for module in MODULES if not any(
        module == prefix or module.startswith(prefix + ".") for _, prefixes in FLOORS for prefix in prefixes)]
    assert not missing, f"modules with no floor in FLOORS: {missing}"


def test_no_import_circle_between_lfd_modules():
    circles = _circles(GRAPH)
    assert not circles, "import circles:\n" + "\n".join(
        f"  {' <-> '.join(circle)}: {'; '.join(_edges_within(circle))}" for circle in circles)


def test_no_import_from_a_lower_floor_to_a_higher_one():
    upward = [
        f"{source}:{line} ({FLOORS[_floor(source)][0]}) imports {target} ({FLOORS[_floor(target)][0]})"
        for source, edges in GRAPH.items() for target, line, names in edges
        if _floor(target) > _floor(source)
    ]
    assert not upward, "imports from a lower floor to a higher one:\n  " + "\n  ".join(upward)


def test_no_module_imports_another_modules_private_names():
    reaching = [
        f"{source}:{line} imports {', '.join(private)} from {target}"
        for source, edges in GRAPH.items() for target, line, names in edges
        if not _is_private(target) and target != source
        and (private := [name for name in names if name.startswith("_")])
    ]
    assert not reaching, "private names read from another module (move them to a private module meant for " \
        "sharing, or make them public):\n  " + "\n  ".join(reaching)


@pytest.mark.parametrize("source, expected", [
    ("import lfd.demos\n", [("lfd.demos", 1, [])]),
    ("def f():\n    from lfd.sampling.spatial import _check_step\n",
     [("lfd.sampling.spatial", 2, ["_check_step"])]),
    ("from ..demos import Demo\nfrom . import gmr\n", [("lfd.demos", 1, ["Demo"]), ("lfd.align.gmr", 2, [])]),
])
def test_imports_are_resolved_at_any_level_and_relative(tmp_path, monkeypatch, source, expected):
    """``_imports`` on a small module placed at lfd/align/probe.py (function-level and relative forms)."""
    probe = tmp_path / "probe.py"
    probe.write_text(source)
    monkeypatch.setitem(MODULES, "lfd.align.probe", probe)
    assert _imports("lfd.align.probe") == expected
