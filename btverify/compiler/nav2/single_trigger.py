"""SingleTrigger (Nav2 nav2_behavior_tree/plugins/decorator/single_trigger_node.cpp, main
d64b6164): the executor's `btverify.executor.nav2.single_trigger`, symbolically.
`armed.<uid>` is Nav2's `first_time_`: set when the node starts from IDLE, cleared when
the child completes; a halt leaves it alone (being IDLE re-arms it)."""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext
from btverify.instance import Instance
from btverify.ir.expr import Expr


class SingleTriggerCompiler(NodeCompiler):
    source = "nav2_behavior_tree/plugins/decorator/single_trigger_node.cpp"

    def declare(self, c: TickContext, inst: Instance) -> None:
        c.bool_state(inst, "armed", "child not yet completed", init=True)

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        m = c.m
        armed = f"armed.{inst.uid}"
        c.set(armed, m.TRUE, m.and_(g, c.is_(c.status(inst), "IDLE")))
        c.set_status(inst, c.S("RUNNING"), g)
        fires = m.and_(g, c.get(armed))
        result = c.tick(inst.children[0], fires)
        c.set(armed, m.FALSE, m.and_(fires, c.is_(result, "SUCCESS", "FAILURE")))
        return m.ite(fires, result, c.S("FAILURE"))


SINGLE_TRIGGER = SingleTriggerCompiler()
