"""Counterexamples found on a slice, rebuilt as runs of the full system.

Every engine searches the cone of influence of a query (`btverify.ir.coi`) and finds a
run of that slice: its initial state and, per tick, the values of the slice's inputs and
its state after the tick (`SliceMove`). `rebuild` turns it into the `Step`s of the full
system that `EngineResult.trace` holds, whichever engine found it.

Each step takes the slice's input values, holds the inputs outside the slice at their
first value and evaluates the variables outside the slice, the guards of the inputs and
the constraint conjuncts the slice dropped, on the full system; when a dropped conjunct
fails, the step is found by enumerating the full system's successors instead
(`_FullSteps`).

For a lasso (`loop_start` indexes the trace, see `EngineResult`: the moves from
`loop_start` on repeat), the variables outside the slice need not be back at their
values when the slice's loop closes: the loop is followed again until a full state
recurs at the same place in it, and the trace and its loop start are those of the full
lasso. `deadline`, a `time.perf_counter()` value, bounds the work: past it,
`RebuildTimeout` is raised.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Mapping

from btverify.engines import Step
from btverify.errors import InternalError
from btverify.ir.codegen import CompiledSystem, compile_system
from btverify.ir.expr import BOOL, Expr, Op
from btverify.ir.system import StateVar, TransitionSystem, default_value

_CHECK = "rebuild check"
"""The name prefix of the completion's check variables (no system variable has a space)."""


class RebuildTimeout(Exception):
    """The deadline passed while a counterexample was being rebuilt."""


@dataclass(frozen=True)
class SliceMove:
    """One tick of a run of a slice: `chosen`, the value of every input of the slice
    (an input whose guard is false at its first value); `after`, the slice's state after
    the tick."""

    chosen: Mapping[str, object]
    after: Mapping[str, object]


def rebuild(full: TransitionSystem, kept: TransitionSystem, start: Mapping[str, object],
            moves: list[SliceMove], loop_start: int | None, deadline: float | None = None
            ) -> tuple[dict, list[Step], int | None]:
    """The run of the slice `kept` from `start` (its state variables before the first
    tick; a missing one at its initial or first value) along `moves`, as a run of
    `full`: (initial state, steps, loop start)."""
    follow = _Follower(full, kept)
    values = dict(start)
    for v in full.state_vars:
        if v.name not in values:
            init = full.init.get(v.name)
            values[v.name] = init.value if init is not None else default_value(v.sort)
    initial = dict(values)
    order = [v.name for v in full.state_vars]
    period = len(moves) - loop_start if loop_start is not None else 0
    seen: dict[tuple, int] = {}
    steps: list[Step] = []
    while True:
        if deadline is not None and time.perf_counter() > deadline:
            raise RebuildTimeout()
        index = len(steps)
        if loop_start is not None and index >= loop_start:
            place = (index - loop_start) % period
            key = (place, tuple(values[n] for n in order))
            if key in seen:
                loop_start = seen[key]
                break
            seen[key] = index
            move = moves[loop_start + place]
        elif index < len(moves):
            move = moves[index]
        else:
            break
        values, inputs = follow(values, move)
        steps.append(Step(inputs, values))
    return initial, steps, loop_start


class _Follower:
    """One step of the full system along a move of the slice (see the module
    docstring)."""

    def __init__(self, full: TransitionSystem, kept: TransitionSystem):
        self.kept = kept
        self.outside = [v for v in full.state_vars if not kept.is_state_var(v.name)]
        kept_inputs = {i.name for i in kept.inputs}
        self.inputs = [i for i in full.inputs if i.name in kept_inputs] + \
            [i for i in full.inputs if i.name not in kept_inputs]
        self.dropped = [i for i in full.inputs if i.name not in kept_inputs]
        inside = full.manager.mask([v.name for v in kept.state_vars] + list(kept_inputs))
        constraint = full.input_constraint
        conjuncts = constraint.args if constraint.op is Op.AND else (constraint,)
        self.checks = [c for c in conjuncts if c.support & ~inside]
        exprs = [i.guard for i in self.inputs] + self.checks
        self.completion = _completion(full, self.outside, exprs)
        self.held = {i.name: default_value(i.sort) for i in self.dropped}
        self.held.update((f"{_CHECK} {k}", False) for k in range(len(exprs)))
        self.enumeration = _FullSteps(full, kept)

    def _results(self, assignment: dict) -> dict:
        """The completion's values (see `_completion`) on a state and inputs."""
        completion = self.completion
        return completion.decode_state(completion.successors(
            completion.encode_state(assignment), ())[0][0])

    def __call__(self, values: dict, move: SliceMove) -> tuple[dict, dict]:
        chosen = {i.name: move.chosen[i.name] for i in self.kept.inputs}
        results = self._results({**values, **chosen, **self.held})
        guards = len(self.inputs)
        if not all(results[f"{_CHECK} {k}"]
                   for k in range(guards, guards + len(self.checks))):
            return self.enumeration.follow(values, move.after)
        after = {v.name: move.after[v.name] for v in self.kept.state_vars}
        after.update((v.name, results[v.name]) for v in self.outside)
        merged = {**chosen, **{i.name: self.held[i.name] for i in self.dropped}}
        inputs = {i.name: merged[i.name] for k, i in enumerate(self.inputs)
                  if results[f"{_CHECK} {k}"]}
        return {v: after[v] for v in values}, inputs


def _completion(full: TransitionSystem, outside: list[StateVar], checks: list[Expr]
                ) -> CompiledSystem:
    """A generated function from a full state and the inputs of a tick (all as state
    variables) to the values of the variables `outside` after the tick and of the
    boolean `checks` (`rebuild check k`) over the state and inputs before it."""
    m = full.manager
    reads = full.state_vars + tuple(StateVar(i.name, i.sort) for i in full.inputs)
    flags = tuple(StateVar(f"{_CHECK} {k}", BOOL) for k in range(len(checks)))
    nexts = {v.name: m.var(v.name, v.sort) for v in reads}
    nexts.update((v.name, full.next[v.name]) for v in outside)
    nexts.update((v.name, c) for v, c in zip(flags, checks))
    return compile_system(TransitionSystem(m, reads + flags, (), {}, nexts, m.TRUE))


class _FullSteps:
    """Steps of the full system found by enumeration (its successor function is
    generated on first use): a successor agreeing with the wanted values of the slice's
    variables, the inputs outside the slice first held at their first value, then
    enumerated if that does not fit."""

    def __init__(self, full: TransitionSystem, kept: TransitionSystem):
        self.full = full
        self.kept = kept
        self.compiled: CompiledSystem | None = None

    def follow(self, values: dict, wanted: Mapping[str, object]) -> tuple[dict, dict]:
        if self.compiled is None:
            self.compiled = compile_system(self.full, lazy=True)
        compiled = self.compiled
        kept_inputs = {i.name for i in self.kept.inputs}
        frozen = [limit if i.name in kept_inputs else 0
                  for i, limit in zip(self.full.inputs, compiled.limits)]
        state = compiled.encode_state(values)
        for limits in (frozen, compiled.limits):
            for t, _bits, codes, active in compiled.successors(state, limits):
                after = compiled.decode_state(t)
                if all(after[name] == value for name, value in wanted.items()):
                    return after, compiled.decode_inputs(codes, active)
        raise InternalError("counterexample: the full system cannot follow the slice")
