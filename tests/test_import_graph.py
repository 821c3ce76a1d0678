"""The layers of btverify import each other in one direction only.

The graph has one node per subpackage or top-level module of `btverify` (`compiler`,
`properties`, `convert`, ...) and an edge a -> b when some module of a imports
something of b, at module level or inside a function (a deferred import is still a
dependency). It must be acyclic, so that each rule lives in the layer that owns it.
"""

from __future__ import annotations

import ast
from pathlib import Path

import networkx as nx

PACKAGE = Path(__file__).resolve().parent.parent / "btverify"


def _component(path: Path) -> str:
    """The subpackage or top-level module a source file belongs to."""
    first = path.relative_to(PACKAGE).parts[0]
    return first[:-len(".py")] if first.endswith(".py") else first


def _module_parts(path: Path) -> list[str]:
    """The dotted package a file's relative imports start from."""
    parts = ["btverify", *path.relative_to(PACKAGE).with_suffix("").parts]
    return parts[:-1]


def imported_modules(path: Path) -> set[str]:
    """Every dotted name `path` imports (for `from a import b`, both `a` and `a.b`)."""
    names = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            names |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = _module_parts(path)[:len(_module_parts(path)) - node.level + 1]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            names.add(module)
            names |= {f"{module}.{alias.name}" for alias in node.names}
    return names


def import_graph() -> nx.DiGraph:
    components = {_component(p) for p in PACKAGE.rglob("*.py")} - {"__init__", "__main__"}
    graph = nx.DiGraph()
    graph.add_nodes_from(components)
    for path in PACKAGE.rglob("*.py"):
        source = _component(path)
        for name in imported_modules(path):
            parts = name.split(".")
            if parts[0] == "btverify" and len(parts) > 1 and parts[1] in components \
                    and parts[1] != source:
                graph.add_edge(source, parts[1], file=str(path.relative_to(PACKAGE)))
    return graph


def test_the_graph_sees_deferred_and_relative_imports(tmp_path):
    module = PACKAGE / "check.py"
    assert "btverify.compiler.compile_tree" in imported_modules(module)
    graph = import_graph()
    assert graph.has_edge("check", "compiler") and graph.has_edge("compiler", "ir")
    assert len(graph) > 20


def test_subpackages_import_each_other_without_cycles():
    graph = import_graph()
    cycles = list(nx.simple_cycles(graph))
    shown = ["  " + " -> ".join(cycle + cycle[:1]) + "  (" + ", ".join(
        graph.edges[a, b]["file"] for a, b in zip(cycle, cycle[1:] + cycle[:1])) + ")"
        for cycle in cycles[:10]]
    assert not cycles, "import cycles between btverify's layers:\n" + "\n".join(shown)


def test_the_property_language_depends_on_no_engine_and_no_compiler():
    graph = import_graph()
    assert not nx.has_path(graph, "properties", "engines")
    assert not nx.has_path(graph, "properties", "compiler")
    assert not nx.has_path(graph, "ir", "compiler")


EXECUTOR_INTERNALS_SHARED_WITH = ("compiler/nav2/",)
"""The Nav2 compiler models read the constants of the Nav2 executor nodes they mirror."""


def test_the_executor_is_used_through_its_public_package():
    users = {}
    for path in PACKAGE.rglob("*.py"):
        where = str(path.relative_to(PACKAGE))
        if _component(path) == "executor" or where.startswith(EXECUTOR_INTERNALS_SHARED_WITH):
            continue
        internal = sorted(name for name in imported_modules(path)
                          if name.startswith("btverify.executor.")
                          and name.split(".")[2] not in _public_names("btverify.executor"))
        if internal:
            users[where] = internal
    assert not users, f"import these from btverify.executor instead: {users}"


def _public_names(package: str) -> set[str]:
    import importlib
    return set(importlib.import_module(package).__all__)
