"""RoundRobin (Nav2 nav2_behavior_tree/plugins/control/round_robin_node.cpp): main
d64b6164 (`ROUND_ROBIN`) and Humble 4cefd255 (`ROUND_ROBIN_HUMBLE`); the executor's
`btverify.executor.nav2.round_robin`, symbolically.

State: `index.<uid>` (the child to tick next) and `failed.<uid>` (consecutive failures,
kept across ticks). One tick visits at most one child per index, so the loop unrolls
into as many rounds as there are children; the child of a round is the one at the
index, chosen symbolically. `wrap_around` must be a literal (Nav2 reads it once, when
the node is built).
"""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext
from btverify.compiler.nav2.ports import literal_bool
from btverify.instance import Instance
from btverify.ir.expr import Expr


class RoundRobinCompiler(NodeCompiler):
    source = "nav2_behavior_tree/plugins/control/round_robin_node.cpp"

    def __init__(self, humble: bool):
        self.humble = humble

    def declare(self, c: TickContext, inst: Instance) -> None:
        n = len(inst.children)
        c.int_state(inst, "index", n - 1, "child to tick next")
        c.int_state(inst, "failed", n, "consecutive failures")

    def _visit(self, c: TickContext, inst: Instance, at: Expr) -> tuple[Expr, Expr]:
        """Tick the child at the index under `at`: (its result, the index before)."""
        m = c.m
        index = c.get(f"index.{inst.uid}")
        results = [c.tick(child, m.and_(at, m.eq(index, m.const(i))))
                   for i, child in enumerate(inst.children)]
        cases = [(m.eq(index, m.const(i)), r) for i, r in enumerate(results[:-1])]
        return m.ite_chain(cases, results[-1]), index

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        return (self._tick_humble if self.humble else self._tick_main)(c, inst, g)

    def _tick_main(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        m = c.m
        n = len(inst.children)
        wrap = literal_bool(inst, "wrap_around", False)
        index, failed = f"index.{inst.uid}", f"failed.{inst.uid}"
        c.set_status(inst, c.S("RUNNING"), g)
        skipped = m.const(0)
        at, ended = g, m.FALSE
        outcomes: list[tuple[Expr, Expr]] = []
        for _ in range(n):
            looping = m.lt(m.add(c.get(failed), skipped), m.const(n))
            ended = m.or_(ended, m.and_(at, m.not_(looping)))
            at = m.and_(at, looping)
            result, before = self._visit(c, inst, at)
            moves = m.and_(at, m.not_(c.is_(result, "RUNNING")))
            at_end = m.and_(moves, m.eq(before, m.const(n - 1)))
            breaks = m.FALSE if wrap else at_end
            c.set(index, m.ite(at_end, m.const(0), m.add(before, m.const(1))), moves)
            goes_on = m.and_(at, m.not_(breaks))
            counts_failure = m.and_(at, c.is_(result, "FAILURE"))
            counts_skip = m.and_(at, c.is_(result, "SKIPPED"))
            succeeds = m.and_(goes_on, c.is_(result, "SUCCESS"))
            c.set(failed, m.add(c.get(failed), m.const(1)), counts_failure)
            skipped = m.ite(counts_skip, m.add(skipped, m.const(1)), skipped)
            c.set(failed, m.const(0), succeeds)
            c.reset_children(inst, succeeds)
            outcomes += [(succeeds, c.S("SUCCESS")),
                         (m.and_(goes_on, c.is_(result, "RUNNING")), c.S("RUNNING"))]
            ended = m.or_(ended, breaks)
            at = m.and_(goes_on, c.is_(result, "FAILURE", "SKIPPED"))
        ended = m.or_(ended, at)
        all_skipped = m.eq(skipped, m.const(n))
        self._reset(c, inst, ended)
        return m.ite_chain(outcomes, m.ite(all_skipped, c.S("SKIPPED"), c.S("FAILURE")))

    def _tick_humble(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        m = c.m
        n = len(inst.children)
        index, failed = f"index.{inst.uid}", f"failed.{inst.uid}"
        c.set_status(inst, c.S("RUNNING"), g)
        at, ended = g, m.FALSE
        outcomes: list[tuple[Expr, Expr]] = []
        for _ in range(n):
            looping = m.lt(c.get(failed), m.const(n))
            ended = m.or_(ended, m.and_(at, m.not_(looping)))
            at = m.and_(at, looping)
            result, before = self._visit(c, inst, at)
            c.error("Invalid status return from BT node",
                    m.and_(at, c.is_(result, "SKIPPED")), inst.node.location)
            running = m.and_(at, c.is_(result, "RUNNING"))
            completes = m.and_(at, c.is_(result, "SUCCESS", "FAILURE"))
            after = m.ite(m.eq(before, m.const(n - 1)), m.const(0), m.add(before, m.const(1)))
            c.set(index, after, completes)
            succeeds = m.and_(completes, c.is_(result, "SUCCESS"))
            c.set(failed, m.const(0), succeeds)
            c.reset_children(inst, succeeds)
            outcomes += [(succeeds, c.S("SUCCESS")), (running, c.S("RUNNING"))]
            at = m.and_(completes, c.is_(result, "FAILURE"))
            c.set(failed, m.add(c.get(failed), m.const(1)), at)
        self._reset(c, inst, m.or_(ended, at))
        return m.ite_chain(outcomes, c.S("FAILURE"))

    @staticmethod
    def _reset(c: TickContext, inst: Instance, g: Expr) -> None:
        """RoundRobinNode::halt() called from its own tick: children halted, status
        IDLE, index and failure count 0."""
        c.reset_children(inst, g)
        c.set_status(inst, c.S("IDLE"), g)
        c.set(f"index.{inst.uid}", c.m.const(0), g)
        c.set(f"failed.{inst.uid}", c.m.const(0), g)

    def halt(self, c: TickContext, inst: Instance, g: Expr) -> None:
        self._reset(c, inst, g)


ROUND_ROBIN = RoundRobinCompiler(humble=False)
ROUND_ROBIN_HUMBLE = RoundRobinCompiler(humble=True)
