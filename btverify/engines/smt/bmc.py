"""Bounded model checking on one incremental solver.

`SafetyBmc.extend()` unrolls one tick more and asks whether `bad` holds at the new
depth; `LassoBmc.extend()` asks whether a lasso closes at the new depth: the state at
depth d equals the state at some earlier depth l, and every mark (accepting set,
fairness expression) holds at some position l+1..d. Depths grow one at a time, so the
first counterexample found is a shortest one (fewest ticks; for a lasso, the fewest
ticks until the loop closes). Each depth's question is asked under an assumption
literal, so the solver and everything it learnt is reused at the next depth.

`extend` returns z3.sat (a counterexample: `model`), z3.unsat (none at that depth)
or z3.unknown (the solver gave up or ran out of time: `reason_unknown`).
"""

from __future__ import annotations

import z3

from btverify.engines.smt.symbolic import Frames, Symbolic


class _Bmc:
    def __init__(self, sym: Symbolic, prefix: str):
        self.sym = sym
        self.frames = Frames(sym, prefix)
        self.solver = z3.SolverFor("QF_FD")
        self.solver.add(self.frames.start())
        self.depth = 0
        self.model: z3.ModelRef | None = None

    def _ask(self, literal: z3.BoolRef, timeout_s: float | None):
        if timeout_s is not None:
            self.solver.set("timeout", max(1, int(timeout_s * 1000)))
        answer = self.solver.check(literal)
        if answer == z3.sat:
            self.model = self.solver.model()
        return answer

    def _tick(self) -> None:
        self.solver.add(self.frames.tick(self.depth))
        self.depth += 1

    def reason_unknown(self) -> str:
        return self.solver.reason_unknown()


class SafetyBmc(_Bmc):
    def __init__(self, sym: Symbolic):
        super().__init__(sym, "bmc ")

    def extend(self, timeout_s: float | None = None):
        self._tick()
        literal = z3.Bool(f"bmc bad@{self.depth}")
        bad = self.frames.at(self.sym.bad, self.depth)
        self.solver.add(z3.Implies(literal, bad))
        answer = self._ask(literal, timeout_s)
        if answer == z3.unsat:  # a lemma for the deeper questions
            self.solver.add(z3.Not(bad))
        return answer


class LassoBmc(_Bmc):
    """`loop_start` after a sat answer: the l of the lasso found."""

    def __init__(self, sym: Symbolic):
        super().__init__(sym, "lasso ")
        self.seen: list[list[z3.BoolRef]] = []  # seen[l][j]: mark j at some l+1..depth
        self.loop_start: int | None = None

    def extend(self, timeout_s: float | None = None):
        self._tick()
        d = self.depth
        marks = [self.frames.at(mark, d) for mark in self.sym.marks]
        for l, seen in enumerate(self.seen):
            self.seen[l] = [self._flag(f"seen {l} {j}@{d}", z3.Or(old, mark))
                            for j, (old, mark) in enumerate(zip(seen, marks))]
        self.seen.append(marks)
        closes = []
        for l in range(d):
            closes.append(self._flag(f"closes {l}@{d}",
                                     z3.And(self.frames.same(l, d), *self.seen[l])))
        literal = z3.Bool(f"lasso@{d}")
        self.solver.add(z3.Implies(literal, z3.Or(*closes)))
        answer = self._ask(literal, timeout_s)
        if answer == z3.sat:
            self.loop_start = next(l for l, c in enumerate(closes)
                                   if z3.is_true(self.model.eval(c, model_completion=True)))
        return answer

    def _flag(self, name: str, definition: z3.BoolRef) -> z3.BoolRef:
        flag = z3.Bool(f"lasso {name}")
        self.solver.add(flag == definition)
        return flag
