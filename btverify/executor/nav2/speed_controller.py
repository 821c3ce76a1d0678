"""SpeedController (Nav2 nav2_behavior_tree/plugins/decorator/speed_controller.cpp, main
d64b6164; Humble 4cefd255 is the same).

Ticks its child when the node starts from IDLE, while the child is RUNNING, and when
its period has passed (the period, between 1/max_rate and 1/min_rate, follows the
robot's speed; a new `goal` or `goals` restarts it as at the start); otherwise RUNNING
without ticking it. "The period passed or the goal changed" is a reading of the robot
(`readings`), asked only when it decides. `min_rate` and `max_rate` must be above 0 (a
creation error, as Nav2's constructor throws). The child's status is returned. Halt:
DecoratorNode::halt (no override).
"""

from __future__ import annotations

from btverify.executor.errors import runtime_error
from btverify.executor.nav2.readings import ReadingGate
from btverify.executor.node import PortError

QUESTION = "the speed-dependent period passed or the goal changed"


class SpeedController(ReadingGate):
    question = QUESTION

    def __init__(self, instance, context):
        super().__init__(instance, context)
        for port, default in (("min_rate", 0.1), ("max_rate", 1.0)):
            try:
                rate = float(self.get_input(port))
            except PortError:
                rate = default
            if rate <= 0.0:
                raise runtime_error("SpeedController node cannot have rate <= 0.0")
