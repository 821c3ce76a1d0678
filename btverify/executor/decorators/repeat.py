"""Repeat (BT.CPP src/decorators/repeat_node.cpp; port `num_cycles`, -1 = forever).

Sets RUNNING and loops within one tick while cycles remain: child SUCCESS -> count + 1,
reset the child; if cycles remain and the child completed synchronously (it was IDLE),
yield: wake-up signal and RUNNING; if it completed after running, start the next cycle
in the same tick. FAILURE -> count 0, reset, FAILURE. RUNNING -> RUNNING. SKIPPED ->
reset the child, SKIPPED (count kept). All cycles done -> count 0, SUCCESS. Halt: count
0, then reset the child and itself.
"""

from __future__ import annotations

from btverify.counts import cycles_remain
from btverify.executor.node import DecoratorNode
from btverify.executor.status import Status


class Repeat(DecoratorNode):
    def __init__(self, instance, context):
        super().__init__(instance, context)
        self.count = 0

    def tick(self) -> Status:
        cycles = self.required_input("num_cycles", "RepeatNode")
        looping = cycles_remain(self.count, cycles)
        self.set_status(Status.RUNNING)
        while looping:
            previous = self.child.status
            result = self.child.execute_tick()
            if result is Status.SUCCESS:
                self.count += 1
                looping = cycles_remain(self.count, cycles)
                self.reset_child()
                if previous is Status.IDLE and looping:
                    self.runtime.emit_wake_up()
                    return Status.RUNNING
            elif result is Status.FAILURE:
                self.count = 0
                self.reset_child()
                return Status.FAILURE
            elif result is Status.RUNNING:
                return Status.RUNNING
            elif result is Status.SKIPPED:
                self.reset_child()
                return Status.SKIPPED
            else:
                raise self.child_returned_idle()
        self.count = 0
        return Status.SUCCESS

    def halt(self) -> None:
        self.count = 0
        super().halt()
