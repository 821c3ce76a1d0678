"""Mutation testing of a property suite: `btverify mutate TREE... [--spec S]`.

`campaign(trees, spec, ...) -> list[TreeCampaign]` generates the mutants of each tree
(`btverify.mutate.operators`), checks each against every property of the tree's spec
(`btverify.mutate.job`, run by `btverify.mutate.runner` locally or on Dask), and sets
apart the survivors shown equivalent (`btverify.mutate.equivalence`). The mutation
score of a property is the share of the scored mutants (killed or surviving: not
invalid, equivalent or unknown) it kills; the built-in checks, which every `check`
decides, are scored beside the spec's properties (`TreeCampaign.checks`); the suite's
score is the share some property or built-in check kills.
Rendering: `btverify.mutate.report`.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Mapping

from btverify.mutate.names import OPERATORS

if TYPE_CHECKING:
    from btverify.mutate.job import Job, Outcome
    from btverify.mutate.operators import Mutant

SCORED = ("killed", "survived")


def _builtin_check_names() -> tuple[str, ...]:
    from btverify.builtin_checks import CHECKS
    return tuple(check.name for check in CHECKS)


@dataclass(frozen=True)
class TreeCampaign:
    tree: str
    spec: str
    properties: tuple[str, ...]
    mutants: tuple[Mutant, ...]
    outcomes: tuple[Outcome, ...]
    checks: tuple[str, ...] = field(default_factory=_builtin_check_names)

    def scored(self) -> list[Outcome]:
        return [o for o in self.outcomes if o.status in SCORED]

    def score(self, prop: str) -> tuple[int, int]:
        """(killed by `prop`, scored mutants)."""
        scored = self.scored()
        return sum(prop in o.killed_by for o in scored), len(scored)

    def suite_score(self) -> tuple[int, int]:
        scored = self.scored()
        return sum(o.status == "killed" for o in scored), len(scored)

    def with_status(self, status: str) -> list[tuple[Mutant, Outcome]]:
        return [(m, o) for m, o in zip(self.mutants, self.outcomes) if o.status == status]


def campaign(trees: list[str], spec: str | None = None, *, operators=OPERATORS,
             limit: int | None = None, workers: int | None = None,
             scheduler: str | None = None, main_tree: str | None = None,
             max_states: int | None = None, timeout_s: float | None = None,
             equivalence: bool = True,
             sources: tuple[tuple[str, ...], tuple[str, ...]] = ((), ()),
             specs: Mapping[str, str] | None = None) -> list[TreeCampaign]:
    """Mutants of every tree, all checked in one run of jobs. A tree's spec is
    `specs[tree]`, else `spec`, else the one `btverify check` finds for it. `limit`: at
    most that many mutants per tree, evenly spread over the generated ones. `sources`:
    the palettes and search path of the command line (`btverify.project.sources_for`)."""
    from btverify.loader import load
    from btverify.mutate.job import Job
    from btverify.mutate.operators import mutants
    from btverify.mutate.runner import run
    from btverify.project import sources_for
    from btverify.spec.discover import find_spec
    from btverify.spec.load import load as load_spec

    plans = []
    jobs: list[Job] = []
    for tree in trees:
        spec_file = find_spec(tree, (specs or {}).get(tree, spec))
        env = load_spec(spec_file)
        chosen = main_tree or env.main_tree
        tree_sources = sources_for(tree, *sources)
        files = tuple(os.path.abspath(f) for f in load(tree, sources=tree_sources).files)
        found = _spread(mutants(tree, chosen, tuple(operators), tree_sources), limit)
        plans.append((tree, spec_file, tuple(env.properties), found))
        jobs += [Job(os.path.abspath(tree), os.path.abspath(spec_file), files, m, chosen,
                     max_states, timeout_s, equivalence) for m in found]
    outcomes = iter(run(jobs, workers, scheduler))
    return [TreeCampaign(tree, spec_file, props, tuple(found),
                         tuple(next(outcomes) for _ in found))
            for tree, spec_file, props, found in plans]


def _spread(found: list[Mutant], limit: int | None) -> list[Mutant]:
    if limit is None or len(found) <= limit:
        return found
    return [found[k * len(found) // limit] for k in range(limit)]


__all__ = ["OPERATORS", "TreeCampaign", "campaign"]
