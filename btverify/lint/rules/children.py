"""The number of children each node takes.

Counts come from the node's declaration (catalogue, TreeNodesModel, leaf model). A
`<SubTree>` element takes no child elements at all: its one child is the tree it names.
BT.CPP refuses a decorator without exactly one child and a control without children
when it builds the tree.
"""

from __future__ import annotations

from typing import Iterator

from btverify.lint.context import LintContext, is_subtree
from btverify.lint.finding import Finding, Rule

CHILD_COUNT = Rule("child-count", "wrong number of children for the node type", "error")
RULES = (CHILD_COUNT,)


def check(context: LintContext) -> Iterator[Finding]:
    for _, node in context.nodes():
        count = len(node.children)
        if is_subtree(node):
            if count:
                yield Finding(node.location, "error",
                              f"a <{node.tag}> element takes no child elements, this one "
                              f"has {count}", CHILD_COUNT.id,
                              hint=f"the subtree's content belongs in <BehaviorTree "
                                   f"ID=\"{node.id}\">")
            continue
        declaration = context.declaration(node)
        if declaration is None:
            continue
        low, high = declaration.min_children, declaration.max_children
        if low <= count and (high is None or count <= high):
            continue
        yield Finding(node.location, "error",
                      f"'{declaration.id}' ({declaration.kind.value.lower()}) takes "
                      f"{_expected(low, high)}, this one has {count}", CHILD_COUNT.id)


def _expected(low: int, high: int | None) -> str:
    if high is None:
        return f"at least {low} {_children(low)}"
    if high == 0:
        return "no children"
    if low == high:
        return f"exactly {low} {_children(low)}"
    return f"{low} to {high} children"


def _children(n: int) -> str:
    return "child" if n == 1 else "children"
