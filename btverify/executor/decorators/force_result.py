"""ForceSuccess and ForceFailure (BT.CPP include/behaviortree_cpp/decorators/
force_success_node.h, force_failure_node.h).

Set RUNNING, tick the child: a completed child is reset and the result is SUCCESS
(ForceSuccess) or FAILURE (ForceFailure); RUNNING and SKIPPED pass through.
"""

from __future__ import annotations

from btverify.executor.node import DecoratorNode
from btverify.executor.status import Status


class ForceSuccess(DecoratorNode):
    forced = Status.SUCCESS

    def tick(self) -> Status:
        self.set_status(Status.RUNNING)
        result = self.child.execute_tick()
        if result.completed:
            self.reset_child()
            return self.forced
        return result


class ForceFailure(ForceSuccess):
    forced = Status.FAILURE
