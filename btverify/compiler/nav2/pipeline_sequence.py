"""PipelineSequence (Nav2 nav2_behavior_tree/plugins/control/pipeline_sequence.cpp, main
d64b6164): the executor's `btverify.executor.nav2.pipeline_sequence`, symbolically.

Children are ticked from the first every tick; `last.<uid>` is the furthest RUNNING
child reached. FAILURE: reset all, `last` 0, FAILURE. A RUNNING child at index >= `last`
stops the tick there (`last` := index). Past the last child: reset all, `last` 0,
SKIPPED if all skipped in this tick, else SUCCESS.
"""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext
from btverify.instance import Instance
from btverify.ir.expr import Expr


class PipelineSequenceCompiler(NodeCompiler):
    source = "nav2_behavior_tree/plugins/control/pipeline_sequence.cpp"

    def declare(self, c: TickContext, inst: Instance) -> None:
        c.int_state(inst, "last", len(inst.children) - 1, "furthest running child")

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        m = c.m
        last = f"last.{inst.uid}"
        furthest = c.get(last)
        at, all_skipped = g, m.TRUE
        outcomes: list[tuple[Expr, Expr]] = []
        failed = []
        for index, child in enumerate(inst.children):
            result = c.tick(child, at)
            fails = m.and_(at, c.is_(result, "FAILURE"))
            stops = m.and_(at, c.is_(result, "RUNNING"), m.le(furthest, m.const(index)))
            c.set(last, m.const(index), stops)
            outcomes += [(fails, c.S("FAILURE")), (stops, c.S("RUNNING"))]
            failed.append(fails)
            all_skipped = m.and_(all_skipped, c.is_(result, "SKIPPED"))
            at = m.and_(at, m.not_(fails), m.not_(stops))
        ended = m.or_(at, *failed)
        c.reset_children(inst, ended)
        c.set(last, m.const(0), ended)
        return m.ite_chain(outcomes, m.ite(all_skipped, c.S("SKIPPED"), c.S("SUCCESS")))

    def halt(self, c: TickContext, inst: Instance, g: Expr) -> None:
        c.reset_children(inst, g)
        c.set(f"last.{inst.uid}", c.m.const(0), g)


PIPELINE_SEQUENCE = PipelineSequenceCompiler()
