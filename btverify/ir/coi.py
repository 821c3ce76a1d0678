"""Cone-of-influence reduction: keep only what can affect a query.

`cone_of_influence(system, targets)` returns the subsystem of the state variables and
inputs that the `targets` (expressions over state variables) depend on, transitively
through next-state functions, input guards, the conjuncts of the input constraint that
mention a kept variable, and, when a state variable is kept, every conjunct that reads
no input at all: such a conjunct (`!error`) is no choice of inputs but makes the states
where it fails dead ends, and a slice without it would go on from them. Dropped
conjuncts only mention dropped inputs; the compiler writes constraints so that some
value of those inputs always satisfies them (`guard -> ...`, and leaf outcomes fall back
to FAILURE), so dropping them neither removes nor adds behaviour of the kept variables.
Before slicing, state variables that never change (next-state function = the variable,
constant initial value) are replaced by their value and the expressions simplified
again.
"""

from __future__ import annotations

from dataclasses import dataclass

from btverify.ir.expr import Expr, ExprManager, Op, substitute_all
from btverify.ir.system import InputVar, TransitionSystem


@dataclass(frozen=True)
class Slice:
    system: TransitionSystem
    removed_state: tuple[str, ...]
    removed_inputs: tuple[str, ...]
    constants: tuple[str, ...]
    targets: tuple[Expr, ...]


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


def _closure(m: ExprManager, reads: dict[str, int], conjuncts: list[Expr], input_mask: int,
             seed: int) -> int:
    """The mask of the variables `seed` depends on: through `reads`, through every
    constraint conjunct reading a kept variable, and, once a state variable is kept,
    through every conjunct that reads no input (a dead-end condition: which states a run
    can go on from decides which values the kept state variables reach). A worklist of
    rounds: the variables found in a round bring what they read and the conjuncts, not
    yet taken, that read one of them (conjuncts read thousands of variables in a large
    tree, so they are matched by mask, never listed variable by variable)."""
    waiting = [c.support for c in conjuncts]
    dead_ends = 0
    for support in waiting:
        if not support & input_mask:
            dead_ends |= support
    keep = 0
    pending = seed
    while pending:
        keep |= pending
        found = pending
        pending = 0
        for var in m.variables_of(found):
            pending |= reads.get(var.value, 0)
        still = []
        for support in waiting:
            if support & found:
                pending |= support
            else:
                still.append(support)
        waiting = still
        if dead_ends and keep & ~input_mask:
            pending |= dead_ends
            dead_ends = 0
        pending &= ~keep
    return keep


def cone_of_influence(system: TransitionSystem, targets: list[Expr]) -> Slice:
    m = system.manager
    names = [v.name for v in system.state_vars]
    inputs = [i.name for i in system.inputs]
    nexts = dict(system.next)
    constraint = system.input_constraint
    guards = [i.guard for i in system.inputs]
    targets = list(targets)
    fixed = _constants(system, nexts)
    while fixed:
        kept = [n for n in names if n in nexts and n not in fixed]
        new = substitute_all([nexts[n] for n in kept] + [constraint] + guards + targets, fixed)
        nexts = dict(zip(kept, new))
        constraint = new[len(kept)]
        guards = new[len(kept) + 1:len(kept) + 1 + len(guards)]
        targets = new[len(kept) + 1 + len(guards):]
        fixed = _constants(system, nexts)
    constants = tuple(n for n in names if n not in nexts)
    conjuncts = _conjuncts(constraint)
    reads = {name: e.support for name, e in nexts.items()}
    for name, guard in zip(inputs, guards):
        reads[name] = guard.support
    input_mask = m.mask(inputs)
    pending = 0
    for t in targets:
        pending |= t.support
    keep = _closure(m, reads, conjuncts, input_mask, pending)
    kept_names = {var.value for var in m.variables_of(keep)}
    kept_inputs = tuple(InputVar(i.name, i.sort, i.label, g)
                        for i, g in zip(system.inputs, guards) if i.name in kept_names)
    kept_state = tuple(v for v in system.state_vars if v.name in kept_names)
    kept_constraint = m.and_(*(c for c in conjuncts if c.support & keep))
    sliced = TransitionSystem(m, kept_state, kept_inputs,
                              {k: e for k, e in system.init.items() if k in kept_names},
                              {v.name: nexts[v.name] for v in kept_state}, kept_constraint)
    return Slice(sliced,
                 tuple(n for n in names if n not in kept_names and n in nexts),
                 tuple(n for n in inputs if n not in kept_names),
                 constants, tuple(targets))
