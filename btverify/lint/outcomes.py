"""Which statuses a node can possibly return: a small, sound over-approximation.

Used to find children that can never be ticked. The sets are over SUCCESS, FAILURE,
RUNNING and SKIPPED. Anything lint is not sure of can return every status: unknown and
custom nodes without a leaf model, nodes with pre/post-condition attributes (a `_skipIf`
or `_successIf` changes what the node returns), and every kind whose registry entry has
no outcome rule (`NodeType.outcomes`, rules in `btverify.nodes.outcomes`). The analysis
walks each tree once, bottom-up, without recursion; a SubTree returns what its tree's
root returns.
"""

from __future__ import annotations

from btverify import catalogue, nodes
from btverify.document import Node
from btverify.lint.context import LintContext, is_subtree, registration_id
from btverify.nodes.outcomes import ANY, FAILURE, RUNNING, SKIPPED, SUCCESS, blocks

__all__ = ["ANY", "FAILURE", "FALLBACKS", "RUNNING", "SEQUENCES", "SKIPPED", "SUCCESS",
           "Outcomes", "blocks", "canonical_id"]

SEQUENCES = frozenset(t.id for t in nodes.builtins(4).values() if t.advances == SUCCESS)
"""Controls that tick the next child only after a SUCCESS (or SKIPPED) of the previous."""
FALLBACKS = frozenset(t.id for t in nodes.builtins(4).values() if t.advances == FAILURE)
"""Controls that tick the next child only after a FAILURE (or SKIPPED) of the previous."""


def canonical_id(node: Node, version: int) -> str:
    """The registration ID, with a v3 name read as its v4 successor."""
    node_id = registration_id(node)
    if version == 3 and catalogue.builtin(node_id, 3) is not None:
        return catalogue.replacement(node_id) or node_id
    return node_id


class Outcomes:
    """`of(node)`: the statuses `node` can return, for every node of the document."""

    def __init__(self, context: LintContext):
        self.context = context
        self.version = context.version
        self.memo: dict[int, frozenset] = {}

    def of(self, node: Node) -> frozenset:
        if id(node) not in self.memo:
            self._compute(node)
        return self.memo[id(node)]

    def _dependencies(self, node: Node) -> tuple[Node, ...]:
        if is_subtree(node):
            tree = self.context.document.trees.get(node.id)
            return (tree.root,) if tree is not None and tree.root is not None else ()
        return node.children

    def _compute(self, top: Node) -> None:
        in_progress: set[int] = set()
        stack = [(top, False)]
        while stack:
            node, ready = stack.pop()
            key = id(node)
            if ready:
                in_progress.discard(key)
                self.memo[key] = self._combine(node, [self.memo.get(id(d), ANY)
                                                      for d in self._dependencies(node)])
                continue
            if key in self.memo or key in in_progress:
                continue
            in_progress.add(key)
            stack.append((node, True))
            stack.extend((d, False) for d in self._dependencies(node)
                         if id(d) not in self.memo and id(d) not in in_progress)

    def _combine(self, node: Node, children: list[frozenset]) -> frozenset:
        if node.conditions:
            return ANY
        if is_subtree(node):
            return children[0] if children else ANY
        declaration = self.context.declaration(node)
        node_type = declaration.builtin if declaration is not None else None
        if not node.children:
            return self._leaf(node, node_type)
        if node_type is None or node_type.outcomes is None:
            return ANY
        if node_type.max_children == 1 and len(children) != 1:
            return ANY
        return frozenset(node_type.outcomes(children))

    def _leaf(self, node: Node, node_type: nodes.NodeType | None) -> frozenset:
        if node_type is not None and node_type.max_children == 0 \
                and node_type.outcomes is not None:
            return frozenset(node_type.outcomes([]))
        environment = self.context.environment
        leaf = environment.leaves.get(node.id) if environment is not None else None
        if leaf is not None and leaf.outcomes:
            statuses = {outcome.status for outcome in leaf.outcomes}
            if leaf.kind == "async_action":
                statuses.add(RUNNING)
            return frozenset(statuses)
        return ANY
