"""Delay and Timeout (BT.CPP src/decorators/delay_node.cpp, src/decorators/timeout_node.cpp).

Time is counted in ticks: the tree is ticked every `tick_period_ms`, and a timer of d ms
started during a tick fires at the k-th boundary after it, k = max(1, ceil(d / period))
(ticks take no time; a timer falls due when the clock reaches its deadline, as in
`btverify.executor.clock`). Timers advance at every boundary, whether or not their node
is ticked (`TimerCompiler.boundary`, run at the start of each root tick).

Delay: the first tick starts the timer and returns RUNNING without ticking the child;
once the timer fired the child is ticked every tick until it completes. Timeout: ticks
the child from the first tick; when the timer fires while the child is RUNNING, the
child is halted between ticks and the next tick returns FAILURE without ticking it.
`msec=0` means no timer (pass-through). Halting either node cancels its timer.
"""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext, literal_int
from btverify.instance import Instance
from btverify.ir.expr import Expr


def timer_ticks(ms: int, period_ms: int) -> int:
    return max(1, -(-ms // period_ms))


class TimerCompiler(NodeCompiler):
    port = ""

    def __init__(self, period_ms: int):
        self.period_ms = period_ms

    def ticks(self, inst: Instance) -> int:
        return timer_ticks(literal_int(inst, self.port, None), self.period_ms)

    def declare(self, c: TickContext, inst: Instance) -> None:
        c.bool_state(inst, "timer_started", "timer started")
        c.int_state(inst, "timer", self.ticks(inst), "ticks until the timer fires")

    def boundary(self, c: TickContext, inst: Instance) -> Expr:
        """Advance the timer by one boundary; returns "it fires now"."""
        m = c.m
        name = f"timer.{inst.uid}"
        pending = m.lt(m.const(0), c.get(name))
        c.set(name, m.sub(c.get(name), m.const(1)), pending)
        return m.and_(pending, m.eq(c.get(name), m.const(0)))

    def halt(self, c: TickContext, inst: Instance, g: Expr) -> None:
        c.set(f"timer_started.{inst.uid}", c.m.FALSE, g)
        c.set(f"timer.{inst.uid}", c.m.const(0), g)
        c.reset_children(inst, g)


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
        c.halt(inst.children[0], halting)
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
