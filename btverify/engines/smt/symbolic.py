"""A query as one symbolic transition system over Z3 terms, built once per query.

`symbolic(query, encoding)` slices the query's system by the cone of influence of what
the query reads (`btverify.ir.coi`), then describes the *extended* state: the slice's
state variables, the monitor variables and, for a Büchi query, the automaton state
(`AUTOMATON`, an Int of `0..len(states)`, the last value being "before the first
tick"). Every formula is a template over the state (`cur`), the inputs of one tick
(`inp`) and the state after it (`nxt`):

* `init` (over `cur`): the state before the first tick;
* `trans` (over all three): one tick of the slice (each next-state function), the
  guarded-input contract of `ir/system.py` (an input whose guard is false is at its
  sort's first value, so a tick has one valuation per choice that matters), the input
  constraint, the monitor updates (over the new system state and the old monitors) and,
  for Büchi, one automaton edge whose guard holds in the new state;
* `bounds` (over `cur` or `inp`): the range of every non-Bool variable;
* `bad` (over `cur`, safety): checked at every position after the first tick;
* `marks` (over `cur`, Büchi): one per accepting set, then one per fairness
  expression; an accepted lasso visits every mark on its loop;
* `key`: the names of the variables that determine the future: the slice's *drivers*
  (read by a next-state function, a guard or the constraint), the monitors and the
  automaton state. The others (outputs: observations of the last tick) are functions of
  the key before the tick and the tick's inputs, so two positions with equal keys have
  the same futures: lassos close and simple paths are distinct on the key alone.

`Frames` instantiates the templates at steps 0, 1, ... of an unrolling.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import z3

from btverify.engines import BuchiQuery, Query, SafetyQuery
from btverify.engines.smt.encoding import IntEncoding, Translator, encoding_named
from btverify.ir.coi import Slice, cone_of_influence
from btverify.ir.expr import IntSort, Sort
from btverify.ir.system import default_value

AUTOMATON = "automaton state"
"""The name of the automaton-state variable (no system variable has a space)."""


@dataclass
class Symbolic:
    cut: Slice
    encoding: IntEncoding
    state: list[tuple[str, Sort]]
    inputs: list[tuple[str, Sort]]
    cur: dict[str, z3.ExprRef]
    nxt: dict[str, z3.ExprRef]
    inp: dict[str, z3.ExprRef]
    init: z3.BoolRef
    trans: z3.BoolRef
    bad: z3.BoolRef | None = None
    marks: list[z3.BoolRef] = field(default_factory=list)
    automaton_states: list = field(default_factory=list)
    key: list[str] = field(default_factory=list)
    reduction: str = "safety"
    """"safety" for a safety query's system, "liveness-to-safety" for `engines.smt.l2s`'s."""

    def state_bounds(self, terms: dict[str, z3.ExprRef]) -> list[z3.BoolRef]:
        return _bounds(self.encoding, self.state, terms)

    def input_bounds(self, terms: dict[str, z3.ExprRef]) -> list[z3.BoolRef]:
        return _bounds(self.encoding, self.inputs, terms)


def _bounds(encoding: IntEncoding, variables, terms) -> list[z3.BoolRef]:
    found = []
    for name, sort in variables:
        bound = encoding.bounds(terms[name], sort)
        if bound is not None:
            found.append(bound)
    return found


def symbolic(query: Query, encoding_name: str = "int") -> Symbolic:
    """The symbolic system of `query` (see the module docstring)."""
    if isinstance(query, SafetyQuery):
        labels = [query.bad]
    elif isinstance(query, BuchiQuery):
        labels = [g for _, g, _ in query.automaton.edges] + list(query.fairness)
    else:
        raise TypeError(f"not a query: {query!r}")
    updates = [query.monitor_next[v.name] for v in query.monitor]
    cut = cone_of_influence(query.system, labels + updates)
    kept = cut.system
    state = [(v.name, v.sort) for v in kept.state_vars] + \
        [(v.name, v.sort) for v in query.monitor]
    if isinstance(query, BuchiQuery):
        state.append((AUTOMATON, IntSort(0, len(query.automaton.states))))
    inputs = [(i.name, i.sort) for i in kept.inputs]
    exprs = list(cut.targets) + list(kept.next.values()) + [kept.input_constraint] + \
        [i.guard for i in kept.inputs]
    encoding = encoding_named(encoding_name, exprs, [s for _, s in state + inputs])
    cur = {n: encoding.declare(n, s) for n, s in state}
    nxt = {n: encoding.declare(n + "'", s) for n, s in state}
    inp = {n: encoding.declare(n, s) for n, s in inputs}
    system_names = [v.name for v in kept.state_vars]
    now = Translator(encoding, {**cur, **inp})
    parts = [nxt[v.name] == now(kept.next[v.name]) for v in kept.state_vars]
    for i in kept.inputs:
        parts.append(z3.Or(now(i.guard),
                           inp[i.name] == encoding.constant(default_value(i.sort), i.sort)))
    parts.append(now(kept.input_constraint))
    after_tick = Translator(encoding, {**cur, **{n: nxt[n] for n in system_names}})
    for v, update in zip(query.monitor, cut.targets[len(labels):]):
        parts.append(nxt[v.name] == after_tick(update))
    init = [cur[n] == encoding.constant(e.value, e.sort) for n, e in kept.init.items()]
    init += [cur[v.name] == encoding.constant(query.monitor_init[v.name].value, v.sort)
             for v in query.monitor]
    result = Symbolic(cut, encoding, state, inputs, cur, nxt, inp, z3.BoolVal(True),
                      z3.BoolVal(True))
    position = Translator(encoding, cur)
    if isinstance(query, SafetyQuery):
        result.bad = position(cut.targets[0])
    else:
        automaton = query.automaton
        pre = len(automaton.states)
        init.append(cur[AUTOMATON] == encoding.number(pre))
        parts.append(_edges(query, encoding, cur, nxt, cut.targets[:len(automaton.edges)]))
        result.marks = _marks(query, encoding, cur,
                              cut.targets[len(automaton.edges):len(labels)], position)
        result.automaton_states = list(automaton.states)
    result.init = z3.And(*init)
    result.trans = z3.And(*parts)
    result.key = _drivers(kept) + [n for n, _ in state[len(kept.state_vars):]]
    return result


def _drivers(kept) -> list[str]:
    read = kept.input_constraint.support
    for e in kept.next.values():
        read |= e.support
    for i in kept.inputs:
        read |= i.guard.support
    return [v.name for v in kept.state_vars if kept.var(v.name).support & read]


def _edges(query: BuchiQuery, encoding: IntEncoding, cur, nxt, guards) -> z3.BoolRef:
    """One automaton edge per tick, its guard read on the new state."""
    automaton = query.automaton
    index = {q: k for k, q in enumerate(automaton.states)}
    pre = len(automaton.states)
    on_new = Translator(encoding, nxt)
    q, q_next = cur[AUTOMATON], nxt[AUTOMATON]
    choices = []
    for (src, _guard, dst), guard in zip(automaton.edges, guards):
        sources = [index[src]] + ([pre] if src in automaton.initial else [])
        choices.append(z3.And(z3.Or(*(q == encoding.number(s) for s in sources)),
                              on_new(guard), q_next == encoding.number(index[dst])))
    return z3.Or(*choices)


def _marks(query: BuchiQuery, encoding: IntEncoding, cur, fairness, position) -> list:
    automaton = query.automaton
    index = {q: k for k, q in enumerate(automaton.states)}
    q = cur[AUTOMATON]
    marks = [z3.Or(*(q == encoding.number(index[s]) for s in members))
             for members in automaton.accepting]
    return marks + [position(f) for f in fairness]


class Frames:
    """The templates of a `Symbolic` instantiated at steps of an unrolling: `state(k)`
    the state at step k (position k: after k ticks), `inputs(k)` the inputs of tick k+1
    (from step k to k+1). Names carry `prefix` so unrollings do not share constants."""

    def __init__(self, sym: Symbolic, prefix: str):
        self.sym = sym
        self.prefix = prefix
        self._states: list[dict[str, z3.ExprRef]] = []
        self._inputs: list[dict[str, z3.ExprRef]] = []

    def state(self, k: int) -> dict[str, z3.ExprRef]:
        enc = self.sym.encoding
        while len(self._states) <= k:
            j = len(self._states)
            self._states.append({n: enc.declare(f"{self.prefix}{n}@{j}", s)
                                 for n, s in self.sym.state})
        return self._states[k]

    def inputs(self, k: int) -> dict[str, z3.ExprRef]:
        enc = self.sym.encoding
        while len(self._inputs) <= k:
            j = len(self._inputs)
            self._inputs.append({n: enc.declare(f"{self.prefix}{n}@{j}", s)
                                 for n, s in self.sym.inputs})
        return self._inputs[k]

    def at(self, term: z3.ExprRef, k: int) -> z3.ExprRef:
        """A template over `cur` at step k."""
        here = self.state(k)
        return z3.substitute(term, *((self.sym.cur[n], here[n]) for n in here))

    def tick(self, k: int) -> z3.BoolRef:
        """The transition from step k to k+1, with the bounds of its inputs and of the
        new state."""
        sym = self.sym
        here, there, inputs = self.state(k), self.state(k + 1), self.inputs(k)
        pairs = [(sym.cur[n], here[n]) for n in here] + \
            [(sym.nxt[n], there[n]) for n in there] + [(sym.inp[n], inputs[n]) for n in inputs]
        return z3.And(z3.substitute(sym.trans, *pairs), *sym.input_bounds(inputs),
                      *sym.state_bounds(there))

    def start(self) -> z3.BoolRef:
        """The initial state at step 0, with its bounds."""
        return z3.And(self.at(self.sym.init, 0), *self.sym.state_bounds(self.state(0)))

    def same(self, j: int, k: int) -> z3.BoolRef:
        """The keys (see the module docstring) at steps j and k are equal."""
        a, b = self.state(j), self.state(k)
        return z3.And(*(a[n] == b[n] for n in self.sym.key))
