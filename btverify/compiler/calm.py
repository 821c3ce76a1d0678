"""The first guess of the instances that are never RUNNING, for the search of the calm
set in `compile_tree`, which checks every guess against the compiled tick: the
registry's outcome rules (`btverify.nodes.outcomes`) and the leaf models, applied
bottom-up. A wrong guess costs one more compilation, never soundness."""

from __future__ import annotations

from btverify import nodes
from btverify.compiler.actions.models import havoc_model
from btverify.document import NodeKind
from btverify.instance import Instance, InstanceTree
from btverify.nodes.outcomes import ANY, RUNNING
from btverify.spec.model import Environment


def guessed_calm(tree: InstanceTree, env: Environment) -> frozenset[int]:
    """The uids of the instances whose outcomes, as the rules over-approximate them,
    exclude RUNNING."""
    outcomes: dict[int, frozenset] = {}
    for inst in reversed(tree.nodes):  # uids are in pre-order: children come later
        children = [outcomes[child.uid] for child in inst.children]
        outcomes[inst.uid] = _outcomes(tree, env, inst, children)
    return frozenset(uid for uid, statuses in outcomes.items() if RUNNING not in statuses)


def _outcomes(tree: InstanceTree, env: Environment, inst: Instance,
              children: list[frozenset]) -> frozenset:
    if inst.node.conditions:
        return ANY
    if inst.kind is NodeKind.SUBTREE:
        return children[0] if children else ANY
    document = tree.document
    node_type = nodes.resolve(inst.id, document.format_version, document.models)
    if node_type is not None and node_type.compiler is not None:
        if node_type.outcomes is None:
            return ANY
        if node_type.max_children == 1 and len(children) != 1:
            return ANY
        return frozenset(node_type.outcomes(children))
    if inst.children:
        return ANY
    leaf = env.leaves.get(inst.id) or havoc_model(inst)
    statuses = {outcome.status for outcome in leaf.outcomes} or {"SUCCESS", "FAILURE"}
    if leaf.kind == "async_action":
        statuses.add(RUNNING)
    return frozenset(statuses)
