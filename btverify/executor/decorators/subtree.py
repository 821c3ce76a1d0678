"""SubTree (BT.CPP src/decorators/subtree_node.cpp).

Sets RUNNING (when IDLE), ticks the root of the subtree, resets it when it completes,
and returns its result. Its blackboard scope (and the remapping to the parent scope) is
set up by the builder; halting it halts the subtree depth-first, then resets itself.
"""

from __future__ import annotations

from btverify.executor.node import DecoratorNode
from btverify.executor.status import Status


class SubTree(DecoratorNode):
    def tick(self) -> Status:
        if self.status is Status.IDLE:
            self.set_status(Status.RUNNING)
        result = self.child.execute_tick()
        if result.completed:
            self.reset_child()
        return result
