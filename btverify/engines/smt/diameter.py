"""The completeness threshold of bounded model checking: the longest simple path from
the initial state.

`Diameter.extend()` asks whether a path of the current length + 1 ticks exists from the
initial state whose positions 0..d have pairwise distinct keys (`Symbolic.key`). When
none exists, every reachable key is reached within d - 1 ticks (a longer shortest run
would repeat a key and could be shortened); a position's state is a function of the key
before it and the tick's inputs, so bounded model checking that found no bad position up
to depth d has proved the property. It answers z3.unsat then,
z3.sat while longer simple paths exist, z3.unknown when the solver gave up.
"""

from __future__ import annotations

import z3

from btverify.engines.smt.symbolic import Frames, Symbolic


class Diameter:
    def __init__(self, sym: Symbolic, prefix: str = "diameter "):
        self.frames = Frames(sym, prefix)
        self.solver = z3.SolverFor("QF_FD")
        self.solver.add(self.frames.start())
        self.length = 0

    def extend(self, timeout_s: float | None = None):
        frames, d = self.frames, self.length
        self.solver.add(frames.tick(d))
        self.length = d + 1
        for j in range(self.length):
            self.solver.add(z3.Not(frames.same(j, self.length)))
        if timeout_s is not None:
            self.solver.set("timeout", max(1, int(timeout_s * 1000)))
        return self.solver.check()
