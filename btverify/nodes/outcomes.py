"""Outcome rules: what a node can return given what its children can return.

Sets over SUCCESS, FAILURE, RUNNING and SKIPPED; every rule over-approximates (a rule
that is not sure returns more statuses, never fewer). Registry entries name these rules;
lint's analysis (`btverify.lint.outcomes`) applies them bottom-up.
"""

from __future__ import annotations

from typing import Callable

SUCCESS, FAILURE, RUNNING, SKIPPED = "SUCCESS", "FAILURE", "RUNNING", "SKIPPED"
ANY = frozenset({SUCCESS, FAILURE, RUNNING, SKIPPED})
_SWAP = {SUCCESS: FAILURE, FAILURE: SUCCESS}


def fixed(*statuses: str) -> Callable[[list[frozenset]], frozenset]:
    """A node that returns only these statuses, whatever its children do."""
    result = frozenset(statuses)
    return lambda children: result


def mapped(mapping: dict[str, str], *added: str) -> Callable[[list[frozenset]], frozenset]:
    """A decorator returning its child's status through `mapping`, plus `added`."""
    return lambda children: frozenset({mapping.get(s, s) for s in children[0]} | set(added))


INVERTED = mapped(_SWAP)


def blocks(outcomes: frozenset, advance: str) -> bool:
    """A child with these outcomes never lets its Sequence (advance=SUCCESS) or Fallback
    (advance=FAILURE) go on to the next child."""
    return advance not in outcomes and SKIPPED not in outcomes


def chain(advance: str) -> Callable[[list[frozenset]], frozenset]:
    """A Sequence (advance=SUCCESS) or Fallback (advance=FAILURE) over its children."""
    stop = FAILURE if advance == SUCCESS else SUCCESS

    def rule(children: list[frozenset]) -> frozenset:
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

    return rule
