"""Cone-of-influence reduction: keep only what can affect a query.

`cone_of_influence(system, targets)` returns the subsystem of the state variables and
inputs that the `targets` (expressions over state variables) depend on, transitively
through next-state functions, input guards and the conjuncts of the input constraint
that mention a kept input. Dropped constraint conjuncts only mention dropped inputs; the
compiler writes constraints so that some value of those inputs always satisfies them
(`guard -> ...`, and leaf outcomes fall back to FAILURE), so dropping them removes no
behaviour of the kept variables. Before slicing, state variables that never change
(next-state function = the variable, constant initial value) are replaced by their value
and the expressions simplified again.
"""

from __future__ import annotations

from dataclasses import dataclass

from btverify.ir.expr import Expr, Op, free_vars, substitute
from btverify.ir.system import TransitionSystem


@dataclass(frozen=True)
class Slice:
    system: TransitionSystem
    removed_state: tuple[str, ...]
    removed_inputs: tuple[str, ...]
    constants: tuple[str, ...]
    targets: tuple[Expr, ...]

    def describe(self) -> str:
        kept = self.system
        return (f"kept {len(kept.state_vars)} state variables and {len(kept.inputs)} inputs; "
                f"removed {len(self.removed_state)} state variables, "
                f"{len(self.removed_inputs)} inputs and {len(self.constants)} constants "
                "that cannot affect the property")


def _conjuncts(e: Expr) -> list[Expr]:
    return list(e.args) if e.op is Op.AND else ([] if e.is_true else [e])


def _constants(system: TransitionSystem, nexts: dict[str, Expr]) -> dict[str, Expr]:
    """State variables (still in `nexts`) that keep their constant initial value."""
    m = system.manager
    fixed = {}
    for v in system.state_vars:
        init = system.init.get(v.name)
        nxt = nexts.get(v.name)
        if nxt is not None and init is not None and (nxt is m.var(v.name, v.sort) or nxt is init):
            fixed[v.name] = init
    return fixed


def cone_of_influence(system: TransitionSystem, targets: list[Expr]) -> Slice:
    m = system.manager
    nexts = dict(system.next)
    constraint = system.input_constraint
    guards = {i.name: i.guard for i in system.inputs}
    fixed = _constants(system, nexts)
    while fixed:
        nexts = {k: substitute(e, fixed) for k, e in nexts.items() if k not in fixed}
        constraint = substitute(constraint, fixed)
        guards = {k: substitute(g, fixed) for k, g in guards.items()}
        targets = [substitute(t, fixed) for t in targets]
        fixed = _constants(system, nexts)
    constants = tuple(sorted(set(system.next) - set(nexts)))
    conjuncts = _conjuncts(constraint)
    conjunct_vars = [{v.value for v in free_vars(c)} for c in conjuncts]
    inputs = {i.name for i in system.inputs}
    keep: set[str] = set()
    work = [v.value for v in free_vars(targets)] if targets else []
    while work:
        name = work.pop()
        if name in keep:
            continue
        keep.add(name)
        if name in nexts:
            work.extend(v.value for v in free_vars(nexts[name]))
        elif name in inputs:
            work.extend(v.value for v in free_vars(guards[name]))
            for c, names in zip(conjuncts, conjunct_vars):
                if name in names:
                    work.extend(names)
    kept_inputs = tuple(i.__class__(i.name, i.sort, i.label, guards[i.name])
                        for i in system.inputs if i.name in keep)
    kept_state = tuple(v for v in system.state_vars if v.name in keep)
    kept_constraint = m.and_(*(c for c, names in zip(conjuncts, conjunct_vars)
                               if names & keep))
    sliced = TransitionSystem(m, kept_state, kept_inputs,
                              {k: e for k, e in system.init.items() if k in keep},
                              {v.name: nexts[v.name] for v in kept_state}, kept_constraint)
    return Slice(sliced,
                 tuple(v.name for v in system.state_vars
                       if v.name not in keep and v.name not in constants),
                 tuple(i.name for i in system.inputs if i.name not in keep),
                 constants, tuple(targets))
