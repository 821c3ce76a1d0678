"""ReactiveSequence (BT.CPP src/controls/reactive_sequence.cpp), and the reactive
machinery ReactiveFallback shares (`btverify.compiler.controls.reactive_fallback`).

Every tick starts again from child 0. The `moves_on` result (SUCCESS for the sequence)
moves on; SKIPPED resets that child and moves on; RUNNING at child i resets every other
child in index order (halting a later RUNNING one) and returns RUNNING; the `stops_on`
result resets all children and is returned. After the last child: reset, SKIPPED if all
were skipped, else the `moves_on` result.
"""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext
from btverify.instance import Instance
from btverify.ir.expr import Expr


class ReactiveCompiler(NodeCompiler):
    def __init__(self, moves_on: str, stops_on: str, source: str):
        self.moves_on = moves_on
        self.stops_on = stops_on
        self.source = source

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        m = c.m
        c.set_status(inst, c.S("RUNNING"), g)
        at = g
        all_skipped = m.TRUE
        runs: list[Expr] = []
        outcomes: list[tuple[Expr, Expr]] = []
        stops: list[Expr] = []
        for child in inst.children:
            result = c.tick(child, at)
            skipped = m.and_(at, c.is_(result, "SKIPPED"))
            all_skipped = m.and_(all_skipped, c.is_(result, "SKIPPED"))
            c.reset(child, skipped)
            running = m.and_(at, c.is_(result, "RUNNING"))
            stop = m.and_(at, c.is_(result, self.stops_on))
            runs.append(running)
            stops.append(stop)
            outcomes += [(running, c.S("RUNNING")), (stop, c.S(self.stops_on))]
            at = m.or_(m.and_(at, c.is_(result, self.moves_on)), skipped)
        any_running = m.or_(*runs)
        reset_all = m.or_(at, *stops)
        for child, running in zip(inst.children, runs):
            c.reset(child, m.or_(reset_all, m.and_(any_running, m.not_(running))))
        last = m.ite(all_skipped, c.S("SKIPPED"), c.S(self.moves_on))
        return m.ite_chain(outcomes, last)


REACTIVE_SEQUENCE = ReactiveCompiler("SUCCESS", "FAILURE", "src/controls/reactive_sequence.cpp")
