"""RunOnce (BT.CPP include/behaviortree_cpp/decorators/run_once_node.h; port
`then_skip`, default true).

Until its child has completed once, sets RUNNING and ticks it; the first completed
result is stored and the child reset. From then on the child is never ticked again:
SKIPPED (then_skip) or the stored result. The memory survives halts and root restarts.
"""

from __future__ import annotations

from btverify.executor.node import DecoratorNode, PortError
from btverify.executor.status import Status


class RunOnce(DecoratorNode):
    def __init__(self, instance, context):
        super().__init__(instance, context)
        self.stored: Status | None = None

    def tick(self) -> Status:
        try:
            skip = bool(self.get_input("then_skip"))
        except PortError:
            skip = True
        if self.stored is not None:
            return Status.SKIPPED if skip else self.stored
        self.set_status(Status.RUNNING)
        result = self.child.execute_tick()
        if result.completed:
            self.stored = result
            self.reset_child()
        return result
