"""GoalUpdatedController (Nav2 nav2_behavior_tree/plugins/decorator/
goal_updated_controller.cpp, main d64b6164) and SpeedController (decorator/
speed_controller.cpp): the executor's `btverify.executor.nav2.goal_updated_controller`
and `speed_controller`, symbolically. Both tick the child when starting from IDLE,
while it runs, or when a reading of the robot (`readings`) says so; no state of their
own. SpeedController's rates must be literals above 0."""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext
from btverify.compiler.nav2.ports import literal_float
from btverify.compiler.nav2.readings import reading
from btverify.errors import InputError
from btverify.executor.nav2 import goal_updated_controller, speed_controller
from btverify.instance import Instance
from btverify.ir.expr import Expr


class ReadingControllerCompiler(NodeCompiler):
    """A decorator that ticks its child at the start, while it runs, and when the
    reading `question` says yes."""

    def __init__(self, source: str, question: str):
        self.source = source
        self.question = question

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        m = c.m
        child = inst.children[0]
        decided = m.or_(c.is_(c.status(inst), "IDLE"), c.is_(c.status(child), "RUNNING"))
        c.set_status(inst, c.S("RUNNING"), g)
        undecided = m.and_(g, m.not_(decided))
        fires = m.and_(g, m.or_(decided, reading(c, inst, self.question, undecided)))
        result = c.tick(child, fires)
        return m.ite(fires, result, c.S("RUNNING"))


class SpeedControllerCompiler(ReadingControllerCompiler):
    def declare(self, c: TickContext, inst: Instance) -> None:
        for port, default in (("min_rate", 0.1), ("max_rate", 1.0)):
            if literal_float(inst, port, default) <= 0.0:
                raise InputError("SpeedController node cannot have rate <= 0.0",
                                 inst.node.location, hint=f"give {port} a rate above 0")


GOAL_UPDATED_CONTROLLER = ReadingControllerCompiler(
    "nav2_behavior_tree/plugins/decorator/goal_updated_controller.cpp",
    goal_updated_controller.QUESTION)
SPEED_CONTROLLER = SpeedControllerCompiler(
    "nav2_behavior_tree/plugins/decorator/speed_controller.cpp", speed_controller.QUESTION)
