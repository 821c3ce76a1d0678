"""RateController (Nav2 nav2_behavior_tree/plugins/decorator/rate_controller.cpp, main
d64b6164): the executor's `btverify.executor.nav2.rate_controller`, symbolically.

Time is counted in ticks of the spec's tick period: `since.<uid>` is the number of
boundaries since the node's clock (re)started, saturating at the ticks one period
takes (`btverify.nodes.nav2_time.ticks_per_period`, as Nav2's float comparison decides
it); `first.<uid>` is Nav2's `first_time_`. `hz` must be a literal.
"""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext
from btverify.compiler.nav2.ports import literal_float
from btverify.instance import Instance
from btverify.ir.expr import Expr
from btverify.nodes.nav2_time import ticks_per_period


class RateControllerCompiler(NodeCompiler):
    source = "nav2_behavior_tree/plugins/decorator/rate_controller.cpp"

    def __init__(self, period_ms: int):
        self.period_ms = period_ms

    def period(self, inst: Instance) -> int | None:
        """Ticks one period takes; None when it never passes (hz = 0)."""
        hz = literal_float(inst, "hz", 10.0)
        return None if hz == 0 else ticks_per_period(hz, self.period_ms)

    def declare(self, c: TickContext, inst: Instance) -> None:
        c.bool_state(inst, "first", "first tick of an activation")
        c.int_state(inst, "since", self.period(inst) or 0, "ticks since the clock started")

    def boundary(self, c: TickContext, inst: Instance) -> None:
        m = c.m
        since = f"since.{inst.uid}"
        limit = m.const(self.period(inst) or 0)
        c.set(since, m.add(c.get(since), m.const(1)), m.lt(c.get(since), limit))

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        m = c.m
        since, first = f"since.{inst.uid}", f"first.{inst.uid}"
        starts = m.and_(g, c.is_(c.status(inst), "IDLE"))
        c.set(since, m.const(0), starts)
        c.set(first, m.TRUE, starts)
        c.set_status(inst, c.S("RUNNING"), g)
        child = inst.children[0]
        period = self.period(inst)
        elapsed = m.FALSE if period is None else m.le(m.const(period), c.get(since))
        fires = m.and_(g, m.or_(c.get(first), c.is_(c.status(child), "RUNNING"), elapsed))
        c.set(first, m.FALSE, fires)
        result = c.tick(child, fires)
        c.set(since, m.const(0), m.and_(fires, c.is_(result, "SUCCESS")))
        return m.ite(fires, result, c.S("RUNNING"))


RATE_CONTROLLER = RateControllerCompiler
