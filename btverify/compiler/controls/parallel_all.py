"""ParallelAll (BT.CPP src/controls/parallel_all_node.cpp, 4.8).

Ticks every child not yet completed (no early exit). When every child has completed or
been skipped: reset, FAILURE if failures >= `max_failures` else SUCCESS; all skipped in
this tick: SKIPPED; otherwise RUNNING.
"""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext, literal_int
from btverify.counts import parallel_threshold as threshold
from btverify.instance import Instance
from btverify.ir.expr import Expr


class ParallelAllCompiler(NodeCompiler):
    source = "src/controls/parallel_all_node.cpp"

    def declare(self, c: TickContext, inst: Instance) -> None:
        n = len(inst.children)
        c.int_state(inst, "failures", n, "failed children")
        for i in range(n):
            c.bool_state(inst, f"completed{i}", f"child {i} completed")

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        m = c.m
        n = len(inst.children)
        max_failures = threshold(literal_int(inst, "max_failures", 1), n)
        if n < max_failures:
            c.error(f"ParallelAll: {n} children can never reach max_failures={max_failures}",
                    g, inst.node.location)
        uid = inst.uid
        one = m.const(1)
        c.set_status(inst, c.S("RUNNING"), g)
        skipped = m.const(0)
        for i, child in enumerate(inst.children):
            done = f"completed{i}.{uid}"
            ticks = m.and_(g, m.not_(c.get(done)))
            result = c.tick(child, ticks)
            c.set(done, m.TRUE, m.and_(ticks, c.is_(result, "SUCCESS", "FAILURE")))
            c.set(f"failures.{uid}", m.add(c.get(f"failures.{uid}"), one),
                  m.and_(ticks, c.is_(result, "FAILURE")))
            skipped = m.ite(m.and_(ticks, c.is_(result, "SKIPPED")), m.add(skipped, one), skipped)
        all_skipped = m.eq(skipped, m.const(n))
        finished = skipped
        for i in range(n):
            finished = m.ite(c.get(f"completed{i}.{uid}"), m.add(finished, one), finished)
        over = m.and_(g, m.not_(all_skipped), m.ge(finished, m.const(n)))
        verdict = m.ite(m.ge(c.get(f"failures.{uid}"), m.const(max_failures)),
                        c.S("FAILURE"), c.S("SUCCESS"))
        c.reset_children(inst, over)
        self.clear(c, inst, over)
        return m.ite(all_skipped, c.S("SKIPPED"), m.ite(over, verdict, c.S("RUNNING")))

    def clear(self, c: TickContext, inst: Instance, g: Expr) -> None:
        c.set(f"failures.{inst.uid}", c.m.const(0), g)
        for i in range(len(inst.children)):
            c.set(f"completed{i}.{inst.uid}", c.m.FALSE, g)

    def halt(self, c: TickContext, inst: Instance, g: Expr) -> None:
        self.clear(c, inst, g)
        c.reset_children(inst, g)


PARALLEL_ALL = ParallelAllCompiler()
