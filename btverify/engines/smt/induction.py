"""k-induction with simple-path constraints: the step case, on one incremental solver.

Positions after the first tick are the ones `bad` is checked at. With the base case
(bounded model checking finds no bad position among 1..k), the step case proves the
property: no path of k+1 pairwise distinct states (each within its sorts' bounds, the
first one arbitrary) whose first k states are good ends in a bad state. Were some
position bad, the shortest run to one would visit distinct states at positions 1..n,
and its last k+1 states would be such a path. The distinctness (simple-path)
constraints make the method complete on finite systems: k beyond the longest simple
path always succeeds.

`step()` moves to k + 1 and asks; `grow()` moves to k + 1 without asking (the step case
is costly when it fails, so the engine asks at some k only). `step` returns z3.unsat when
the step case holds at k (with the base case up to k: proved), z3.sat when it does not
(yet), z3.unknown when the solver gave up.
"""

from __future__ import annotations

import z3

from btverify.engines.smt.symbolic import Frames, Symbolic


class KInduction:
    def __init__(self, sym: Symbolic, prefix: str = "kind "):
        self.sym = sym
        self.frames = Frames(sym, prefix)
        self.solver = z3.SolverFor("QF_FD")
        self.solver.add(*sym.state_bounds(self.frames.state(0)))
        self.k = 0

    def grow(self) -> None:
        frames, k = self.frames, self.k
        self.solver.add(z3.Not(frames.at(self.sym.bad, k)))
        self.solver.add(frames.tick(k))
        self.k = k + 1
        for j in range(self.k):
            self.solver.add(z3.Not(frames.same(j, self.k)))

    def step(self, timeout_s: float | None = None):
        """The step case at k = (the previous k) + 1."""
        self.grow()
        frames = self.frames
        literal = z3.Bool(f"{frames.prefix}bad@{self.k}")
        self.solver.add(z3.Implies(literal, frames.at(self.sym.bad, self.k)))
        if timeout_s is not None:
            self.solver.set("timeout", max(1, int(timeout_s * 1000)))
        return self.solver.check(literal)
