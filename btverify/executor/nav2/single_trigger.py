"""SingleTrigger (Nav2 nav2_behavior_tree/plugins/decorator/single_trigger_node.cpp, main
d64b6164; Humble 4cefd255 is the same without SKIPPED).

Ticks its child until the child completes once, returning what the child returns;
after that every tick returns FAILURE without ticking the child, until the node is
IDLE again (reset or halted by its parent). Starting from IDLE re-arms it.
"""

from __future__ import annotations

from btverify.executor.node import DecoratorNode
from btverify.executor.status import Status


class SingleTrigger(DecoratorNode):
    def __init__(self, instance, context):
        super().__init__(instance, context)
        self.first_time = True

    def tick(self) -> Status:
        if self.status is Status.IDLE:
            self.first_time = True
        self.set_status(Status.RUNNING)
        if not self.first_time:
            return Status.FAILURE
        status = self.child.execute_tick()
        if status.completed:
            self.first_time = False
        return status

    def halt(self) -> None:
        """DecoratorNode::halt (Nav2 has no override): the child is halted; being IDLE
        re-arms the trigger at the next tick."""
        super().halt()
