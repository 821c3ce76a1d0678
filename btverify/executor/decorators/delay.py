"""Delay (BT.CPP src/decorators/delay_node.cpp; port `delay_msec`).

On its first tick it sets RUNNING and starts a timer on the executor's clock, returning
RUNNING without ticking the child. Once the timer has fired (it emits the wake-up
signal) every tick ticks the child; when the child completes the node resets it and is
ready to start a new delay. Halt cancels the timer and resets child and node.
"""

from __future__ import annotations

from btverify.executor.node import DecoratorNode
from btverify.executor.status import Status


class Delay(DecoratorNode):
    def __init__(self, instance, context):
        super().__init__(instance, context)
        self.started = False
        self.complete = False
        self.timer: int | None = None

    def tick(self) -> Status:
        delay_ms = self.required_input("delay_msec", "DelayNode")
        if not self.started:
            self.complete = False
            self.started = True
            self.set_status(Status.RUNNING)
            self.timer = self.runtime.clock.add_timer(delay_ms, self._fire)
        if not self.complete:
            return Status.RUNNING
        result = self.child.execute_tick()
        if result.completed:
            self.started = False
            self.reset_child()
        return result

    def _fire(self) -> None:
        self.complete = True
        self.runtime.emit_wake_up()

    def halt(self) -> None:
        self.started = False
        self.runtime.clock.cancel(self.timer)
        super().halt()
