"""Walking script syntax trees (`walk`), and the names a script uses.

`names_read` and `names_written` serve lint ("keys read that nothing writes") and the
compiler (which blackboard entries a node touches).
"""

from __future__ import annotations

from collections.abc import Iterator

from btverify.script import ast


def walk(node: ast.Node) -> Iterator[ast.Node]:
    """Every node under `node` (itself first), in source order, without recursion."""
    stack = [node]
    while stack:
        current = stack.pop()
        yield current
        stack.extend(reversed(ast.children(current)))


def _assigned_names(node: ast.Node) -> Iterator[tuple[ast.Assign, ast.Name]]:
    for current in walk(node):
        if isinstance(current, ast.Assign) and isinstance(current.target, ast.Name):
            yield current, current.target


def names_written(node: ast.Node) -> frozenset[ast.Name]:
    """The names that an assignment in `node` writes (offsets aside, as `Name`s)."""
    return frozenset(ast.Name(name.key, name.root) for _, name in _assigned_names(node))


def names_read(node: ast.Node) -> frozenset[ast.Name]:
    """The names whose value `node` reads.

    The target of `:=` or `=` is written, not read; the target of a compound assignment
    (`+=` ...) is both. Enum values cannot be told from keys here: they are included.
    """
    pure_targets = {id(name) for assign, name in _assigned_names(node)
                    if assign.op in (":=", "=")}
    return frozenset(ast.Name(current.key, current.root) for current in walk(node)
                     if isinstance(current, ast.Name) and id(current) not in pure_targets)
