"""Which instances can return SKIPPED: a static over-approximation.

Nodes track "all children skipped" only when some child may skip, which keeps that
memory out of the state of most trees. A node may skip when it has a `_skipIf` or
`_while` attribute, when its kind returns SKIPPED by itself or is configured to (the
registry's `Skipping` of the kind: RunOnce, SkipUnlessUpdated, a Loop or Precondition
set to SKIPPED), when it passes on a child's SKIPPED (every kind with children that
does not absorb it, and a SubTree), and when the registry does not know it and it has
children (a havoc control returns any status, SKIPPED included, whatever its children
return).
"""

from __future__ import annotations

from btverify import nodes
from btverify.document import NodeKind
from btverify.instance import Instance, InstanceTree
from btverify.nodes.types import Skipping

def skippable(tree: InstanceTree) -> frozenset[int]:
    """The uids of the instances that may return SKIPPED, bottom-up (uids are in
    pre-order: children come later)."""
    may: set[int] = set()
    for inst in reversed(tree.nodes):
        if _may_skip(inst, any(child.uid in may for child in inst.children)):
            may.add(inst.uid)
    return frozenset(may)


def _may_skip(inst: Instance, a_child_may: bool) -> bool:
    node = inst.node
    if node.condition("_skipIf") is not None or node.condition("_while") is not None:
        return True
    if inst.kind is NodeKind.SUBTREE:
        return a_child_may
    skipping = _skipping(inst)
    if skipping is None:
        return bool(inst.children)
    if skipping.always:
        return True
    if skipping.port is not None and (node.port(skipping.port) or "").strip() == "SKIPPED":
        return True
    if skipping.absorbs or not inst.children:
        return False
    return a_child_may


def _skipping(inst: Instance) -> Skipping | None:
    """The kind's skipping, from the entry the compiler resolves for this node (any
    format: the BT.CPP 4 entries and their v3 aliases skip alike); None for a node the
    registry does not know."""
    node_type = nodes.resolve(inst.id, 4) or nodes.resolve(inst.id, 3)
    if node_type is None or node_type.kind is not inst.kind:
        return None
    return node_type.skipping
