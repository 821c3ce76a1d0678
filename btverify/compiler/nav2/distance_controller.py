"""DistanceController (Nav2 nav2_behavior_tree/plugins/decorator/distance_controller.cpp,
main d64b6164): the executor's `btverify.executor.nav2.distance_controller`,
symbolically. `first.<uid>` is Nav2's `first_time_`; the pose's availability and the
distance travelled are readings (`readings`), in the executor's order."""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext
from btverify.compiler.nav2.readings import reading
from btverify.executor.nav2.distance_controller import POSE, TRAVELLED
from btverify.instance import Instance
from btverify.ir.expr import Expr


class DistanceControllerCompiler(NodeCompiler):
    source = "nav2_behavior_tree/plugins/decorator/distance_controller.cpp"

    def declare(self, c: TickContext, inst: Instance) -> None:
        c.bool_state(inst, "first", "first tick of an activation")

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        m = c.m
        first = f"first.{inst.uid}"
        child = inst.children[0]
        starting = m.and_(g, c.is_(c.status(inst), "IDLE"))
        no_start_pose = m.and_(starting, m.not_(reading(c, inst, POSE, starting)))
        c.set(first, m.TRUE, m.and_(starting, m.not_(no_start_pose)))
        at = m.and_(g, m.not_(no_start_pose))
        c.set_status(inst, c.S("RUNNING"), at)
        no_pose = m.and_(at, m.not_(reading(c, inst, POSE, at)))
        at = m.and_(at, m.not_(no_pose))
        decided = m.or_(c.get(first), c.is_(c.status(child), "RUNNING"))
        undecided = m.and_(at, m.not_(decided))
        fires = m.and_(at, m.or_(decided, reading(c, inst, TRAVELLED, undecided)))
        c.set(first, m.FALSE, fires)
        result = c.tick(child, fires)
        succeeded = m.and_(fires, c.is_(result, "SUCCESS"))
        lost = m.and_(succeeded, m.not_(reading(c, inst, POSE, succeeded)))
        return m.ite_chain([(no_start_pose, c.S("FAILURE")), (no_pose, c.S("FAILURE")),
                            (lost, c.S("FAILURE")), (fires, result)], c.S("RUNNING"))


DISTANCE_CONTROLLER = DistanceControllerCompiler()
