"""Sleep (BT.CPP src/actions/sleep_node.cpp; port `msec`), a stateful action.

`msec` <= 0 succeeds at once. Otherwise onStart starts a timer (counted in ticks, see
`btverify.compiler.decorators.timer`) and returns RUNNING; onRunning returns RUNNING
until the timer fired, then SUCCESS; a node still holding SUCCESS returns it. Halting
cancels the timer.
"""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext, literal_int
from btverify.compiler.decorators.timer import timer_ticks
from btverify.instance import Instance
from btverify.ir.expr import Expr


class SleepLeaf(NodeCompiler):
    source = "src/actions/sleep_node.cpp"

    def __init__(self, period_ms: int):
        self.period_ms = period_ms

    def ticks(self, inst: Instance) -> int:
        ms = literal_int(inst, "msec", None)
        return 0 if ms <= 0 else timer_ticks(ms, self.period_ms)

    def declare(self, c: TickContext, inst: Instance) -> None:
        if self.ticks(inst):
            c.int_state(inst, "timer", self.ticks(inst), "ticks until the timer fires")

    def boundary(self, c: TickContext, inst: Instance) -> Expr:
        m = c.m
        if not self.ticks(inst):
            return m.FALSE
        name = f"timer.{inst.uid}"
        pending = m.lt(m.const(0), c.get(name))
        c.set(name, m.sub(c.get(name), m.const(1)), pending)
        return m.and_(pending, m.eq(c.get(name), m.const(0)))

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        m = c.m
        k = self.ticks(inst)
        if not k:
            return c.S("SUCCESS")
        status = c.status(inst)
        name = f"timer.{inst.uid}"
        starts = m.and_(g, c.is_(status, "IDLE"))
        waiting = m.lt(m.const(0), c.get(name))
        c.set(name, m.const(k), starts)
        return m.ite_chain([(c.is_(status, "IDLE"), c.S("RUNNING")),
                            (c.is_(status, "RUNNING"),
                             m.ite(waiting, c.S("RUNNING"), c.S("SUCCESS")))], status)

    def halt(self, c: TickContext, inst: Instance, g: Expr) -> None:
        if self.ticks(inst):
            c.set(f"timer.{inst.uid}", c.m.const(0), g)
