"""Parallel (BT.CPP src/controls/parallel_node.cpp, 4.8).

Ticks, in order, every child not yet completed in this activation, and after each child
checks: enough successes (with a negative `success_count`, successes plus children
skipped in this tick) -> SUCCESS; too few possible successes or `failure_count`
failures -> FAILURE. Deciding clears the memory and resets every child; later children
are not ticked in that tick. Otherwise SKIPPED if every child was skipped in this tick,
else RUNNING. A negative threshold t means `children + t + 1`, at least 0 (`btverify.counts`);
fewer children than a threshold is a run-time error.
"""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext, literal_int
from btverify.counts import parallel_threshold as threshold
from btverify.instance import Instance
from btverify.ir.expr import Expr


class ParallelCompiler(NodeCompiler):
    source = "src/controls/parallel_node.cpp"

    def declare(self, c: TickContext, inst: Instance) -> None:
        n = len(inst.children)
        c.int_state(inst, "successes", n, "successful children")
        c.int_state(inst, "failures", n, "failed children")
        for i in range(n):
            c.bool_state(inst, f"completed{i}", f"child {i} completed")

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        m = c.m
        n = len(inst.children)
        s_param = literal_int(inst, "success_count", -1)
        f_param = literal_int(inst, "failure_count", 1)
        need_s, need_f = threshold(s_param, n), threshold(f_param, n)
        if n < need_s or n < need_f:
            c.error(f"Parallel: {n} children cannot reach success_count={need_s} or "
                    f"failure_count={need_f}", g, inst.node.location)
        uid = inst.uid
        c.set_status(inst, c.S("RUNNING"), g)
        at = g
        skipped_count = m.const(0)
        decided: list[Expr] = []
        outcomes: list[tuple[Expr, Expr]] = []
        for i, child in enumerate(inst.children):
            done = f"completed{i}.{uid}"
            ticks = m.and_(at, m.not_(c.get(done)))
            result = c.tick(child, ticks)
            succeeded = m.and_(ticks, c.is_(result, "SUCCESS"))
            failed = m.and_(ticks, c.is_(result, "FAILURE"))
            c.set(done, m.TRUE, m.or_(succeeded, failed))
            one = m.const(1)
            c.set(f"successes.{uid}", m.add(c.get(f"successes.{uid}"), one), succeeded)
            c.set(f"failures.{uid}", m.add(c.get(f"failures.{uid}"), one), failed)
            skipped_count = m.ite(m.and_(ticks, c.is_(result, "SKIPPED")),
                                  m.add(skipped_count, one), skipped_count)
            successes, failures = c.get(f"successes.{uid}"), c.get(f"failures.{uid}")
            win = m.ge(successes, m.const(need_s))
            if s_param < 0:
                win = m.or_(win, m.ge(m.add(successes, skipped_count), m.const(need_s)))
            win = m.and_(at, win)
            lose = m.and_(at, m.not_(win), m.or_(
                m.lt(m.sub(m.const(n), failures), m.const(need_s)),
                m.eq(failures, m.const(need_f))))
            outcomes += [(win, c.S("SUCCESS")), (lose, c.S("FAILURE"))]
            decided += [win, lose]
            at = m.and_(at, m.not_(win), m.not_(lose))
        ended = m.or_(*decided)
        self.clear(c, inst, ended)
        c.reset_children(inst, ended)
        rest = m.ite(m.eq(skipped_count, m.const(n)), c.S("SKIPPED"), c.S("RUNNING"))
        return m.ite_chain(outcomes, rest)

    def clear(self, c: TickContext, inst: Instance, g: Expr) -> None:
        m = c.m
        c.set(f"successes.{inst.uid}", m.const(0), g)
        c.set(f"failures.{inst.uid}", m.const(0), g)
        for i in range(len(inst.children)):
            c.set(f"completed{i}.{inst.uid}", m.FALSE, g)

    def halt(self, c: TickContext, inst: Instance, g: Expr) -> None:
        self.clear(c, inst, g)
        c.reset_children(inst, g)


PARALLEL = ParallelCompiler()
