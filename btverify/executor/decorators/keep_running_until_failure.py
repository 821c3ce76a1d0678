"""KeepRunningUntilFailure (BT.CPP include/behaviortree_cpp/decorators/
keep_running_until_failure_node.h).

Sets RUNNING, ticks the child: SUCCESS -> reset the child, RUNNING; FAILURE -> reset,
FAILURE; RUNNING -> RUNNING; SKIPPED -> RUNNING (its own status, set before the tick).
"""

from __future__ import annotations

from btverify.executor.node import DecoratorNode
from btverify.executor.status import Status


class KeepRunningUntilFailure(DecoratorNode):
    def tick(self) -> Status:
        self.set_status(Status.RUNNING)
        result = self.child.execute_tick()
        if result is Status.FAILURE:
            self.reset_child()
            return Status.FAILURE
        if result is Status.SUCCESS:
            self.reset_child()
        return Status.RUNNING
