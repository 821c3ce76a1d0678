"""DistanceController (Nav2 nav2_behavior_tree/plugins/decorator/distance_controller.cpp,
main d64b6164; Humble 4cefd255 is the same without SKIPPED).

Starting from IDLE it takes the robot's pose as its start pose (FAILURE when the pose
is not available) and arms `first_time`. Every tick: FAILURE when the current pose is
not available; else the child is ticked the first time, while it is RUNNING, and when
the robot has travelled `distance` (default 1.0 m) from the start pose; otherwise
RUNNING without ticking it. The child's SUCCESS takes the pose again as the start pose
(FAILURE when it is not available), its other statuses are returned. The pose's
availability and the distance travelled are readings of the robot (`readings`), asked
in that order, the distance only when it decides. Halt: DecoratorNode::halt (no
override); `first_time` is re-armed at the next start.
"""

from __future__ import annotations

from btverify.executor.nav2.readings import reading
from btverify.executor.node import DecoratorNode
from btverify.executor.status import Status

POSE = "the robot's pose is available"
TRAVELLED = "the robot travelled the distance since the start pose"


class DistanceController(DecoratorNode):
    def __init__(self, instance, context):
        super().__init__(instance, context)
        self.first_time = False

    def tick(self) -> Status:
        if self.status is Status.IDLE:
            if not reading(self, POSE):
                return Status.FAILURE
            self.first_time = True
        self.set_status(Status.RUNNING)
        if not reading(self, POSE):
            return Status.FAILURE
        if not (self.first_time or self.child.status is Status.RUNNING
                or reading(self, TRAVELLED)):
            return self.status
        self.first_time = False
        status = self.child.execute_tick()
        if status is Status.SUCCESS and not reading(self, POSE):
            return Status.FAILURE
        return status

    def halt(self) -> None:
        """DecoratorNode::halt: the child is halted."""
        super().halt()
