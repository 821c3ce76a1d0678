"""PathLongerOnApproach (Nav2 nav2_behavior_tree/plugins/decorator/
path_longer_on_approach.cpp, main d64b6164): the executor's
`btverify.executor.nav2.path_longer_on_approach`, symbolically. Whether the new path is
longer near the goal is a reading (`readings`) in every tick; no state of its own."""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext
from btverify.compiler.nav2.readings import reading
from btverify.executor.nav2.path_longer_on_approach import QUESTION
from btverify.instance import Instance
from btverify.ir.expr import Expr


class PathLongerOnApproachCompiler(NodeCompiler):
    source = "nav2_behavior_tree/plugins/decorator/path_longer_on_approach.cpp"

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        m = c.m
        c.set_status(inst, c.S("RUNNING"), g)
        fires = m.and_(g, reading(c, inst, QUESTION, g))
        child = inst.children[0]
        result = c.tick(child, fires)
        c.reset(child, m.and_(fires, c.is_(result, "SUCCESS", "FAILURE")))
        return m.ite(fires, result, c.S("SUCCESS"))


PATH_LONGER_ON_APPROACH = PathLongerOnApproachCompiler()
