"""Which statuses a node can possibly return: a small, sound over-approximation.

Used to find children that can never be ticked. The sets are over SUCCESS, FAILURE,
RUNNING and SKIPPED. Anything lint is not sure of can return every status: unknown and
custom nodes without a leaf model, nodes with pre/post-condition attributes (a `_skipIf`
or `_successIf` changes what the node returns), and every node type not listed below.
The analysis walks each tree once, bottom-up, without recursion; a SubTree returns what
its tree's root returns.
"""

from __future__ import annotations

from typing import Callable, Mapping

from btverify import catalogue
from btverify.document import Node
from btverify.lint.context import LintContext, is_subtree, registration_id

SUCCESS, FAILURE, RUNNING, SKIPPED = "SUCCESS", "FAILURE", "RUNNING", "SKIPPED"
ANY = frozenset({SUCCESS, FAILURE, RUNNING, SKIPPED})

SEQUENCES = frozenset({"Sequence", "ReactiveSequence", "AsyncSequence", "SequenceWithMemory"})
"""Controls that tick the next child only after a SUCCESS (or SKIPPED) of the previous."""
FALLBACKS = frozenset({"Fallback", "ReactiveFallback", "AsyncFallback"})
"""Controls that tick the next child only after a FAILURE (or SKIPPED) of the previous."""

_LEAVES = {
    "AlwaysSuccess": {SUCCESS}, "AlwaysFailure": {FAILURE}, "Script": {SUCCESS},
    "SetBlackboard": {SUCCESS}, "UnsetBlackboard": {SUCCESS}, "Sleep": {SUCCESS, RUNNING},
    "ScriptCondition": {SUCCESS, FAILURE}, "WasEntryUpdated": {SUCCESS, FAILURE},
}

_SWAP = {SUCCESS: FAILURE, FAILURE: SUCCESS}
_DECORATORS: Mapping[str, Callable[[frozenset], set]] = {
    "Inverter": lambda child: {_SWAP.get(s, s) for s in child},
    "ForceSuccess": lambda child: {SUCCESS if s == FAILURE else s for s in child},
    "ForceFailure": lambda child: {FAILURE if s == SUCCESS else s for s in child},
    "KeepRunningUntilFailure": lambda child: {RUNNING if s == SUCCESS else s for s in child},
    "Delay": lambda child: set(child) | {RUNNING},
    "Timeout": lambda child: set(child) | {FAILURE},
}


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
        node_id = canonical_id(node, self.version)
        if not node.children:
            return self._leaf(node, node_id)
        if node_id in SEQUENCES:
            return _chain(children, advance=SUCCESS)
        if node_id in FALLBACKS:
            return _chain(children, advance=FAILURE)
        rule = _DECORATORS.get(node_id)
        if rule is not None and len(children) == 1:
            return frozenset(rule(children[0]))
        return ANY

    def _leaf(self, node: Node, node_id: str) -> frozenset:
        declaration = self.context.declaration(node)
        if node_id in _LEAVES and declaration is not None and declaration.origin == "builtin":
            return frozenset(_LEAVES[node_id])
        environment = self.context.environment
        leaf = environment.leaves.get(node_id) if environment is not None else None
        if leaf is not None and leaf.outcomes:
            statuses = {outcome.status for outcome in leaf.outcomes}
            if leaf.kind == "async_action":
                statuses.add(RUNNING)
            return frozenset(statuses)
        return ANY


def blocks(outcomes: frozenset, advance: str) -> bool:
    """A child with these outcomes never lets its Sequence (advance=SUCCESS) or Fallback
    (advance=FAILURE) go on to the next child."""
    return advance not in outcomes and SKIPPED not in outcomes


def _chain(children: list[frozenset], advance: str) -> frozenset:
    """A Sequence (advance=SUCCESS) or Fallback (advance=FAILURE) over these children."""
    stop = FAILURE if advance == SUCCESS else SUCCESS
    result: set[str] = set()
    for child in children:
        result |= child & {stop, RUNNING}
        if blocks(child, advance):
            return frozenset(result)
    if all(advance in child or SKIPPED in child for child in children):
        if any(advance in child for child in children):
            result.add(advance)
        if all(SKIPPED in child for child in children):
            result.add(SKIPPED)
    return frozenset(result)
