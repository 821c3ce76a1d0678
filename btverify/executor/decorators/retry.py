"""RetryUntilSuccessful (BT.CPP src/decorators/retry_node.cpp; port `num_attempts`,
-1 = forever).

Sets RUNNING and loops within one tick while attempts remain: child FAILURE -> attempt
+ 1, `num_attempts` read again, reset the child; if attempts remain and the child failed
synchronously (it was IDLE), yield: wake-up signal and RUNNING; otherwise retry at once.
SUCCESS -> attempts 0, reset, SUCCESS. RUNNING -> RUNNING. SKIPPED -> reset the child,
SKIPPED. No attempts left -> attempts 0, FAILURE. Halt: attempts 0, reset child, itself.
"""

from __future__ import annotations

from btverify.counts import cycles_remain
from btverify.executor.node import DecoratorNode, PortError
from btverify.executor.status import Status


class RetryUntilSuccessful(DecoratorNode):
    def __init__(self, instance, context):
        super().__init__(instance, context)
        self.attempts = 0

    def tick(self) -> Status:
        limit = self.required_input("num_attempts", "RetryNode")
        looping = cycles_remain(self.attempts, limit)
        self.set_status(Status.RUNNING)
        while looping:
            previous = self.child.status
            result = self.child.execute_tick()
            if result is Status.SUCCESS:
                self.attempts = 0
                self.reset_child()
                return Status.SUCCESS
            if result is Status.FAILURE:
                self.attempts += 1
                try:
                    limit = self.get_input("num_attempts")
                except PortError:
                    pass
                looping = cycles_remain(self.attempts, limit)
                self.reset_child()
                if previous is Status.IDLE and looping:
                    self.runtime.emit_wake_up()
                    return Status.RUNNING
            elif result is Status.RUNNING:
                return Status.RUNNING
            elif result is Status.SKIPPED:
                self.reset_child()
                return Status.SKIPPED
            else:
                raise self.child_returned_idle()
        self.attempts = 0
        return Status.FAILURE

    def halt(self) -> None:
        self.attempts = 0
        super().halt()
