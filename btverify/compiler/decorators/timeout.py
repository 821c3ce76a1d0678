"""Timeout (BT.CPP src/decorators/timeout_node.cpp; port `msec`).

Ticks the child from the first tick, starting the timer
(`btverify.compiler.decorators.timer`). When the timer fires while the child is
RUNNING, the child is reset (halted) between ticks and the next tick returns FAILURE
without ticking it. A child completing in time cancels the timer. `msec` <= 0 means no
timer (pass-through). Halt cancels the timer.
"""

from __future__ import annotations

from btverify.compiler.context import TickContext, literal_int
from btverify.compiler.decorators.timer import TimerCompiler
from btverify.instance import Instance
from btverify.ir.expr import Expr


class TimeoutCompiler(TimerCompiler):
    source = "src/decorators/timeout_node.cpp"
    port = "msec"

    def declare(self, c: TickContext, inst: Instance) -> None:
        if literal_int(inst, self.port, None) > 0:
            super().declare(c, inst)
            c.bool_state(inst, "child_halted", "child halted by the timer")

    def boundary(self, c: TickContext, inst: Instance) -> Expr:
        if literal_int(inst, self.port, None) <= 0:
            return c.m.FALSE
        fires = super().boundary(c, inst)
        halting = c.m.and_(fires, c.is_(c.status(inst.children[0]), "RUNNING"))
        c.set(f"child_halted.{inst.uid}", c.m.TRUE, halting)
        c.reset(inst.children[0], halting)
        return fires

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        m = c.m
        uid = inst.uid
        child = inst.children[0]
        if literal_int(inst, self.port, None) <= 0:
            c.set_status(inst, c.S("RUNNING"), g)
            return c.tick(child, g)
        starts = m.and_(g, m.not_(c.get(f"timer_started.{uid}")))
        c.set(f"timer_started.{uid}", m.TRUE, starts)
        c.set_status(inst, c.S("RUNNING"), starts)
        c.set(f"child_halted.{uid}", m.FALSE, starts)
        c.set(f"timer.{uid}", m.const(self.ticks(inst)), starts)
        halted = m.and_(g, c.get(f"child_halted.{uid}"))
        c.set(f"timer_started.{uid}", m.FALSE, halted)
        ticks = m.and_(g, m.not_(halted))
        result = c.tick(child, ticks)
        completed = m.and_(ticks, c.is_(result, "SUCCESS", "FAILURE"))
        c.set(f"timer_started.{uid}", m.FALSE, completed)
        c.set(f"timer.{uid}", m.const(0), completed)
        c.reset(child, completed)
        return m.ite(halted, c.S("FAILURE"), result)

    def halt(self, c: TickContext, inst: Instance, g: Expr) -> None:
        if literal_int(inst, self.port, None) > 0:
            super().halt(c, inst, g)
        else:
            c.reset_children(inst, g)
