"""Reachable states enumerated one by one, the inputs of each tick left to Z3.

The explicit engine enumerates every input valuation of every state; here one
incremental solver holds one tick (`Symbolic.trans` with the bounds of `cur`, `inp`
and `nxt`) and, breadth first, each state of the frontier is fixed by assumptions
and asked for a successor not found yet (each one found is excluded by a blocking
clause over `nxt`, active under an assumption), so a tree reading K sensors costs a
few queries per state, not 2^K successors.

A state is a valuation of the key (`Symbolic.key`; the other variables, observations
of the last tick, are functions of the key before the tick and its inputs, and no
tick reads them). The variables in `wide` (counters) are not enumerated value by
value: a state is a *box*, the values of the other key variables and an interval of
each wide one. A box grows when a successor with the same other values falls
outside it: to the hull of the two, widened to the end of the variable's range on the
side it grew up to the next *threshold* (widening with thresholds: every integer
constant of the slice, one less and one more, and the ends of the range), and it is
expanded again. Each tracked valuation
has one box, and no successor of any state of any box lies outside every box, so the
boxes found after the first tick, with "not bad", form an inductive invariant
(`Outcome.invariant`; it holds at position 1, where `bad` is first checked). Before a
box is expanded, all its successors (found before or not) are asked for a bad one:

* none ever: HOLDS, with the invariant ("proved");
* found with no wide variable: a real counterexample, a shortest one (breadth first),
  with its run (`Outcome.run`) ("violated");
* found with wide variables: the boxes were too coarse ("coarse").

`max_states` bounds the boxes found ("exhausted"); a Z3 `unknown`, or `timeout_s()`
running out, stops with "unknown".
"""

from __future__ import annotations

from dataclasses import dataclass, field

import z3

from btverify.engines.smt.symbolic import Symbolic
from btverify.ir.expr import IntSort, Op, postorder


@dataclass
class Outcome:
    status: str
    """"proved", "violated", "coarse", "exhausted" or "unknown"."""
    states: int = 0
    depth: int = 0
    invariant: z3.BoolRef | None = None
    run: list[tuple[dict, dict]] = field(default_factory=list)
    """For "violated": (inputs, state after the tick) per tick, the IR values of every
    input and state variable; the first entry is ({}, the start state)."""
    reason: str = ""


class _Stop(Exception):
    def __init__(self, outcome: Outcome):
        self.outcome = outcome


Box = dict  # wide variable -> (low, high)


class Reachability:
    def __init__(self, sym: Symbolic, wide: frozenset[str] = frozenset()):
        self.sym = sym
        self.sorts = dict(sym.state + sym.inputs)
        if any(not isinstance(self.sorts[n], IntSort) for n in wide):
            raise ValueError("only integer variables can be boxed")
        self.tracked = [n for n in sym.key if n not in wide]
        self.wide = [n for n in sym.key if n in wide]
        self.thresholds = thresholds(sym) if wide else []
        import os
        L = os.environ.get("LOGIC", "QF_FD")
        self.solver = z3.SimpleSolver() if L == "simple" else z3.Solver() if L == "none" else z3.SolverFor(L)
        self.solver.add(sym.trans, *sym.input_bounds(sym.inp), *sym.state_bounds(sym.nxt),
                        *sym.state_bounds(sym.cur))
        self.bad_next = z3.Bool("reach bad'")
        self.enumerating = z3.Bool("reach enumerating")
        self.solver.add(self.bad_next == z3.substitute(
            sym.bad, *((sym.cur[n], sym.nxt[n]) for n, _ in sym.state)))
        self.timeout_s = lambda: None

    def run(self, max_states: int, timeout_s) -> Outcome:
        """The search of the module docstring; `timeout_s()` gives the seconds left (or
        None)."""
        self.timeout_s = timeout_s
        try:
            return self._search(max_states)
        except _Stop as stop:
            return stop.outcome

    def _search(self, max_states: int) -> Outcome:
        starts = self._initial(max_states)
        nodes: list[tuple] = [(state, None, {}, values) for state, _, values in starts]
        """Exact search only: (state, parent node or None, inputs, full state values)."""
        frontier: dict[tuple, tuple] = {}
        for k, (state, box, _) in enumerate(starts):
            joined = box if state not in frontier else \
                self._joined(frontier[state][0], {n: v for n, (v, _) in box.items()})
            frontier[state] = (joined, k)
        boxes: dict[tuple, Box] = {}
        depth = 0
        while frontier:
            following: dict[tuple, tuple] = {}
            for state, (box, node) in frontier.items():
                fixed = self._within(self.sym.cur, state, box)
                if self._ask(fixed + [self.bad_next]):
                    if self.wide:
                        raise _Stop(Outcome("coarse", len(boxes), depth + 1))
                    return self._violation(nodes, node, depth + 1, len(boxes))
                for successor, point, inputs, values in self._successors(fixed, boxes):
                    grown = self._joined(boxes.get(successor), point)
                    boxes[successor] = grown
                    nodes.append((successor, node, inputs, values))
                    following[successor] = (grown, len(nodes) - 1)
                    if len(boxes) >= max_states:
                        raise _Stop(Outcome("exhausted", len(boxes), depth + 1))
            frontier, depth = following, depth + 1
        return Outcome("proved", len(boxes), depth, self._invariant(boxes))

    def _initial(self, max_states: int) -> list[tuple[tuple, Box, dict]]:
        """The initial states as (state, box, full values), their boxes points."""
        solver = z3.SolverFor("QF_FD")
        sym = self.sym
        solver.add(sym.init, *sym.state_bounds(sym.cur))
        starts = []
        while self._check(solver, []):
            model = solver.model()
            state = self._values(model, sym.cur, self.tracked)
            point = dict(zip(self.wide, self._values(model, sym.cur, self.wide)))
            starts.append((state, {n: (v, v) for n, v in point.items()},
                           self._full(model, sym.cur)))
            solver.add(z3.Not(z3.And(*self._within(sym.cur, state, starts[-1][1]))))
            if len(starts) > max_states:
                raise _Stop(Outcome("exhausted", 0, 0))
        return starts

    def _successors(self, fixed: list, boxes: dict):
        """The successors of the box `fixed` outside every box found so far, each as
        (state, the wide variables' values, inputs, full values); each one is blocked
        (with its box grown) before the next is asked."""
        sym = self.sym
        while self._ask(fixed + [self.enumerating]):
            model = self.solver.model()
            successor = self._values(model, sym.nxt, self.tracked)
            point = dict(zip(self.wide, self._values(model, sym.nxt, self.wide)))
            grown = self._joined(boxes.get(successor), point)
            self.solver.add(z3.Implies(self.enumerating,
                                       z3.Not(z3.And(*self._within(sym.nxt, successor, grown)))))
            if self.wide:  # no run is rebuilt from boxes
                yield successor, point, {}, {}
            else:
                yield successor, point, self._full(model, sym.inp), self._full(model, sym.nxt)

    def _ask(self, assumptions: list) -> bool:
        return self._check(self.solver, assumptions)

    def _check(self, solver, assumptions: list) -> bool:
        left = self.timeout_s()
        if left is not None:
            solver.set("timeout", max(1, int(left * 1000)))
        answer = solver.check(*assumptions)
        if answer == z3.unknown:
            raise _Stop(Outcome("unknown", reason=solver.reason_unknown()))
        return answer == z3.sat

    def _within(self, terms: dict, state: tuple, box: Box) -> list[z3.BoolRef]:
        """`terms` (cur or nxt) in the box of `state`."""
        enc = self.sym.encoding
        facts = [terms[n] == enc.constant(v, self.sorts[n]) for n, v in zip(self.tracked, state)]
        for n, (low, high) in box.items():
            sort = self.sorts[n]
            if low > sort.low:
                facts.append(enc.number(low) <= terms[n])
            if high < sort.high:
                facts.append(terms[n] <= enc.number(high))
        return facts or [z3.BoolVal(True, enc.ctx)]

    def _value(self, model: z3.ModelRef, term: z3.ExprRef, name: str):
        return self.sym.encoding.value(model.eval(term, model_completion=True),
                                       self.sorts[name])

    def _values(self, model: z3.ModelRef, terms: dict, names) -> tuple:
        return tuple(self._value(model, terms[n], n) for n in names)

    def _full(self, model: z3.ModelRef, terms: dict) -> dict:
        """The IR values of `terms` in `model`."""
        return {n: self._value(model, t, n) for n, t in terms.items()}

    def _joined(self, box: Box | None, point: dict) -> Box:
        """`box` grown to hold `point`, on each side it grew to the next threshold (or
        the end of the range); with no box, the point itself."""
        if box is None:
            return {n: (v, v) for n, v in point.items()}
        grown = {}
        for n, (low, high) in box.items():
            v, sort = point[n], self.sorts[n]
            if v < low:
                low = max([t for t in self.thresholds if sort.low <= t <= v], default=sort.low)
            if v > high:
                high = min([t for t in self.thresholds if v <= t <= sort.high],
                           default=sort.high)
            grown[n] = (low, high)
        return grown

    def _invariant(self, boxes: dict) -> z3.BoolRef:
        cur = self.sym.cur
        return z3.And(z3.Not(self.sym.bad), z3.Or(
            z3.BoolVal(False, self.sym.encoding.ctx),
            *(z3.And(*self._within(cur, state, box)) for state, box in boxes.items())))

    def _violation(self, nodes: list, node: int, depth: int, states: int) -> Outcome:
        """The run to `node` and one tick more into a bad state (the model of the last
        query)."""
        model = self.solver.model()
        run = [(self._full(model, self.sym.inp), self._full(model, self.sym.nxt))]
        while node is not None:
            _, parent, inputs, values = nodes[node]
            run.append((inputs, values))
            node = parent
        run.reverse()
        return Outcome("violated", states, depth, run=run)


def thresholds(sym: Symbolic) -> list[int]:
    """The widening thresholds of `sym`'s slice: each integer constant c of its
    expressions, c - 1 and c + 1, sorted."""
    kept = sym.cut.system
    exprs = list(sym.cut.targets) + list(kept.next.values()) + [kept.input_constraint] + \
        [i.guard for i in kept.inputs]
    found = set()
    for node in postorder(exprs):
        if node.op is Op.CONST and isinstance(node.sort, IntSort):
            found.update((node.value - 1, node.value, node.value + 1))
    return sorted(found)
