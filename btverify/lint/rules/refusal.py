"""What `btverify check` refuses, as far as lint can tell without compiling the tree:
a spec's node semantics that do not fit the tree (`btverify.custom_nodes`: the tree
declares another kind, the target takes another number of children, a port the target
does not have), and a decorator or control node btverify has no model for and that has
no child to make it a havoc control. Each is a warning at the place the check would
name (the tree is valid BehaviorTree.CPP; only its verification is refused). Limits of
the compiler itself (a port that must be a literal, ...) are found by check only.
"""

from __future__ import annotations

from typing import Iterator

from btverify.compiler import has_semantics
from btverify.document import NodeKind
from btverify.errors import InputError
from btverify.expand import expand
from btverify.lint.context import LintContext, is_subtree, registration_id
from btverify.lint.finding import Finding, Rule
from btverify.lint.rules import creation
from btverify.custom_nodes import with_custom_semantics

CHECK_REFUSES = Rule("check-refuses", "tree btverify check refuses", "warning")
RULES = (CHECK_REFUSES,)


def check(context: LintContext) -> Iterator[Finding]:
    yield from _unmodelled(context)
    env = context.environment
    if env is None or not env.custom_nodes:
        return
    if any(f.severity == "error" for rule in creation.STRUCTURAL for f in rule.check(context)):
        return
    try:
        with_custom_semantics(expand(context.document, env.main_tree), env)
    except InputError as error:
        yield Finding(error.location, "warning",
                      f"btverify check refuses this tree: {error.message}",
                      CHECK_REFUSES.id, hint=error.hint)


def _unmodelled(context: LintContext) -> Iterator[Finding]:
    custom = context.environment.custom_nodes if context.environment else {}
    for _, node in context.nodes():
        node_id = registration_id(node)
        declaration = context.declaration(node)
        kind = node.kind or (declaration.kind if declaration is not None else None)
        if (is_subtree(node) or node.children or node_id in custom
                or kind not in (NodeKind.CONTROL, NodeKind.DECORATOR)
                or has_semantics(node_id, context.document)):
            continue
        yield Finding(node.location, "warning",
                      f"btverify check refuses '{node_id}': a {kind.value.lower()} without "
                      "children that btverify has no model for", CHECK_REFUSES.id,
                      hint=f"give it semantics in the spec: [nodes.{node_id}] behaves_as "
                           "= \"...\"")
