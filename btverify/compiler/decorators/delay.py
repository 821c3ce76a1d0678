"""Delay (BT.CPP src/decorators/delay_node.cpp; port `delay_msec`).

The first tick starts the timer (`btverify.compiler.decorators.timer`) and returns
RUNNING without ticking the child; once the timer fired the child is ticked every tick
until it completes, then the node is ready to start a new delay. Halt cancels the timer.
"""

from __future__ import annotations

from btverify.compiler.context import TickContext
from btverify.compiler.decorators.timer import TimerCompiler
from btverify.instance import Instance
from btverify.ir.expr import Expr


class DelayCompiler(TimerCompiler):
    source = "src/decorators/delay_node.cpp"
    port = "delay_msec"

    def declare(self, c: TickContext, inst: Instance) -> None:
        super().declare(c, inst)
        c.bool_state(inst, "delay_complete", "delay elapsed")

    def boundary(self, c: TickContext, inst: Instance) -> Expr:
        fires = super().boundary(c, inst)
        c.set(f"delay_complete.{inst.uid}", c.m.TRUE, fires)
        return fires

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        m = c.m
        uid = inst.uid
        starts = m.and_(g, m.not_(c.get(f"timer_started.{uid}")))
        c.set(f"delay_complete.{uid}", m.FALSE, starts)
        c.set(f"timer_started.{uid}", m.TRUE, starts)
        c.set_status(inst, c.S("RUNNING"), starts)
        c.set(f"timer.{uid}", m.const(self.ticks(inst)), starts)
        ticks = m.and_(g, c.get(f"delay_complete.{uid}"))
        result = c.tick(inst.children[0], ticks)
        completed = m.and_(ticks, c.is_(result, "SUCCESS", "FAILURE"))
        c.set(f"timer_started.{uid}", m.FALSE, completed)
        c.reset(inst.children[0], completed)
        return m.ite(ticks, result, c.S("RUNNING"))
