"""Children that can never be ticked.

A Sequence moves to its next child only after a SUCCESS (or SKIPPED), a Fallback only
after a FAILURE (or SKIPPED): the children after one that can never return that status,
such as an AlwaysSuccess in a Fallback or an AlwaysFailure in a Sequence, never run.
Likewise the THEN branch of an IfThenElse or WhileDoElse whose condition can never
succeed, and the ELSE branch of one whose condition can never fail. What a node can
return comes from `btverify.lint.outcomes` (sound: unknown nodes can return anything).
"""

from __future__ import annotations

from typing import Iterator

from btverify.lint.context import LintContext
from btverify.lint.finding import Finding, Rule
from btverify.lint.outcomes import (FAILURE, FALLBACKS, SEQUENCES, SUCCESS, Outcomes, blocks,
                                    canonical_id)

UNREACHABLE_CHILD = Rule("unreachable-child", "child that can never be ticked", "warning")
RULES = (UNREACHABLE_CHILD,)

_BRANCHING = ("IfThenElse", "WhileDoElse")


def check(context: LintContext) -> Iterator[Finding]:
    outcomes = Outcomes(context)
    for _, node in context.parents():
        node_id = canonical_id(node, context.version)
        if node_id in SEQUENCES or node_id in FALLBACKS:
            advance = SUCCESS if node_id in SEQUENCES else FAILURE
            yield from _after_blocker(node, node_id, advance, outcomes)
        elif node_id in _BRANCHING and len(node.children) >= 2:
            yield from _dead_branch(node, node_id, outcomes)


def _after_blocker(node, node_id, advance, outcomes) -> Iterator[Finding]:
    for index, child in enumerate(node.children[:-1]):
        child_outcomes = outcomes.of(child)
        if blocks(child_outcomes, advance):
            unreachable = node.children[index + 1]
            count = len(node.children) - index - 1
            what = "this child" if count == 1 else f"this child and the {count - 1} after it"
            yield Finding(unreachable.location, "warning",
                          f"{what} can never be ticked: '{child.display_name}' "
                          f"({_where(child.location, unreachable.location)}) "
                          f"{_returns(child_outcomes)}, and "
                          f"{node_id} '{node.display_name}' only moves on after "
                          f"{advance}", UNREACHABLE_CHILD.id)
            return


def _dead_branch(node, node_id, outcomes) -> Iterator[Finding]:
    condition = node.children[0]
    condition_outcomes = outcomes.of(condition)
    branches = ((1, SUCCESS, "THEN"), (2, FAILURE, "ELSE"))
    for index, needed, label in branches:
        if index < len(node.children) and needed not in condition_outcomes:
            yield Finding(node.children[index].location, "warning",
                          f"the {label} branch of {node_id} '{node.display_name}' can never "
                          f"be ticked: its condition '{condition.display_name}' "
                          f"{_returns(condition_outcomes)}", UNREACHABLE_CHILD.id)


def _where(location, relative_to) -> str:
    if location.file == relative_to.file:
        return f"line {location.line}"
    return str(location)


def _returns(statuses: frozenset) -> str:
    if not statuses:
        return "never returns"
    order = ("SUCCESS", "FAILURE", "RUNNING", "SKIPPED")
    return "can only return " + " or ".join(s for s in order if s in statuses)
