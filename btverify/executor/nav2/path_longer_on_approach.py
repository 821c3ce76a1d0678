"""PathLongerOnApproach (Nav2 nav2_behavior_tree/plugins/decorator/
path_longer_on_approach.cpp, main d64b6164; Humble 4cefd255 is the same without SKIPPED).

Every tick sets RUNNING and asks whether the new path (port `path`) is an update of the
old one, the robot is within `prox_len` of the goal along the old path, the new path is
more than `length_factor` times longer, and the goal did not change (Nav2's
`!first_time_`): a reading of the robot (`readings`). No: SUCCESS without ticking the
child (a RUNNING child is left running, as the source does). Yes: the child is ticked;
its RUNNING and SKIPPED are returned, its SUCCESS or FAILURE resets it and is returned.
Halt: DecoratorNode::halt (no override); the old path survives it.
"""

from __future__ import annotations

from btverify.executor.nav2.readings import reading
from btverify.executor.node import DecoratorNode
from btverify.executor.status import Status

QUESTION = "the new path is longer near the goal"


class PathLongerOnApproach(DecoratorNode):
    def tick(self) -> Status:
        self.set_status(Status.RUNNING)
        if not reading(self, QUESTION):
            return Status.SUCCESS
        status = self.child.execute_tick()
        if status.completed:
            self.reset_child()
        return status

    def halt(self) -> None:
        """DecoratorNode::halt: the child is halted."""
        super().halt()
