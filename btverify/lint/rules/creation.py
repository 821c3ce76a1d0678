"""Trees BehaviorTree.CPP refuses to build (`createTree` throws).

The decision is `btverify.creation.creation_error`, the one `check` and `run` use: the
main tree is built on the reference executor, with the spec's initial blackboard when a
spec is given (an entry created as `int` and used by a `std::string` port fails there).
A document the structural rules already find an error in (an unknown port, a wrong
number of children, a literal that does not convert, a script that does not parse,
...), or whose main tree cannot be expanded, is left to them: BT.CPP's creation error
would say the same thing again.
"""

from __future__ import annotations

from typing import Iterator

from btverify.creation import creation_error
from btverify.errors import InputError
from btverify.expand import expand
from btverify.custom_nodes import with_custom_semantics
from btverify.lint.context import LintContext
from btverify.lint.finding import Finding, Rule
from btverify.lint.rules import children, node_ids, ports, script_syntax, trees

CREATION = Rule("creation", "tree BehaviorTree.CPP cannot build", "error")
RULES = (CREATION,)
STRUCTURAL = (node_ids, children, ports, script_syntax, trees)
"""The rules whose errors leave the tree too broken to build or check."""


def check(context: LintContext) -> Iterator[Finding]:
    if any(finding.severity == "error"
           for rule in STRUCTURAL for finding in rule.check(context)):
        return
    env = context.environment
    try:
        tree = expand(context.document, env.main_tree if env is not None else None)
        if env is not None:
            tree = with_custom_semantics(tree, env)
        error = creation_error(tree, env)
    except InputError:
        return
    if error is None:
        return
    yield Finding(error.location or tree.root.node.location, "error",
                  f"BehaviorTree.CPP cannot build this tree: {error.message}", CREATION.id,
                  hint="createTree() throws here; check refuses the tree until it is fixed")
