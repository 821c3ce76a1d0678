"""Timers counted in ticks, shared by Delay, Timeout (decorators) and Sleep (action).

The tree is ticked every `tick_period_ms`, and a timer of d ms started during a tick
fires at the k-th boundary after it, k = max(1, ceil(d / period)) (ticks take no time;
a timer falls due when the clock reaches its deadline, as in `btverify.executor.clock`).
Timers advance at every boundary, whether or not their node is ticked
(`TimerCompiler.boundary`, run at the start of each root tick). Halting a node cancels
its timer.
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
