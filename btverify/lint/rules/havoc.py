"""What `btverify check` will do with the nodes it has no semantics for.

A node whose ID the compiler does not model (`btverify.compiler.has_semantics`) is
havoc: with children, a havoc control (each tick it may tick any of its children in any
order, each at most once, halt any of them, and return any status); without children
and without a leaf model in the spec, a leaf with any outcome that writes any value to
its output ports. A note at each such node says so (for leaves only when a spec is
given: without one, every custom leaf is havoc), so that nobody mistakes the
over-approximation for the node's real behaviour. A node the spec gives semantics
(`[nodes.ID] behaves_as`) is not havoc; one it declares `havoc = true` is, and the note
says the spec chose it.
"""

from __future__ import annotations

from typing import Iterator

from btverify.compiler import has_semantics
from btverify.lint.context import LintContext, is_subtree, registration_id
from btverify.lint.finding import Finding, Rule

HAVOC_NODE = Rule("havoc-node", "node btverify check over-approximates (no semantics)",
                  "note")
RULES = (HAVOC_NODE,)


def check(context: LintContext) -> Iterator[Finding]:
    env = context.environment
    leaf_models = env.leaves if env is not None else {}
    custom = env.custom_nodes if env is not None else {}
    for _, node in context.nodes():
        node_id = registration_id(node)
        if is_subtree(node) or has_semantics(node_id, context.document):
            continue
        if node_id in custom and custom[node_id].behaves_as:
            continue
        if node_id in custom:
            yield Finding(node.location, "note",
                          f"check treats '{node_id}' as havoc, as the spec says "
                          f"([nodes.{node_id}] havoc = true at {custom[node_id].location})",
                          HAVOC_NODE.id)
        elif node.children:
            count = len(node.children)
            yield Finding(node.location, "note",
                          f"check treats '{node_id}' as a havoc control: each tick it may "
                          f"tick any of its {count} child{'ren' if count > 1 else ''} in "
                          "any order (each at most once), halt any of them, and return any "
                          "status", HAVOC_NODE.id,
                          hint="verdicts about what runs below it hold for every such "
                               "node; a node that ticks a child twice in one tick is not "
                               "covered")
        elif context.environment is not None and node_id not in leaf_models:
            yield Finding(node.location, "note",
                          f"check treats '{node_id}' as a havoc leaf: any outcome in each "
                          "tick, any value written to its output ports", HAVOC_NODE.id,
                          hint=f"give it a model under [leaves.{node_id}] in the spec")
