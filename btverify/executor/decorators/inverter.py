"""Inverter (BT.CPP src/decorators/inverter_node.cpp).

Sets RUNNING, ticks the child: SUCCESS <-> FAILURE (child reset); RUNNING and SKIPPED
pass through. Halt: reset the child (halting it if RUNNING), then itself.
"""

from __future__ import annotations

from btverify.executor.node import DecoratorNode
from btverify.executor.status import Status


class Inverter(DecoratorNode):
    def tick(self) -> Status:
        self.set_status(Status.RUNNING)
        result = self.child.execute_tick()
        if result is Status.SUCCESS:
            self.reset_child()
            return Status.FAILURE
        if result is Status.FAILURE:
            self.reset_child()
            return Status.SUCCESS
        if result in (Status.RUNNING, Status.SKIPPED):
            return result
        raise self.child_returned_idle()
