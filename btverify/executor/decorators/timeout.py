"""Timeout (BT.CPP src/decorators/timeout_node.cpp; port `msec`).

On its first tick it sets RUNNING and (if msec > 0) starts a timer; every tick it ticks
the child, and when the child completes in time it cancels the timer and resets the
child. If the timer fires while the child is RUNNING, it halts the child there and then,
between ticks (the executor records those events before the next tick), and emits the
wake-up signal; the next tick returns FAILURE without ticking the child. `msec=0` never
times out. Halt cancels the timer and resets child and node.
"""

from __future__ import annotations

from btverify.executor.node import DecoratorNode
from btverify.executor.status import Status


class Timeout(DecoratorNode):
    def __init__(self, instance, context):
        super().__init__(instance, context)
        self.started = False
        self.child_halted = False
        self.timer: int | None = None

    def tick(self) -> Status:
        timeout_ms = self.required_input("msec", "TimeoutNode")
        if not self.started:
            self.started = True
            self.set_status(Status.RUNNING)
            self.child_halted = False
            if timeout_ms > 0:
                self.timer = self.runtime.clock.add_timer(timeout_ms, self._fire)
        if self.child_halted:
            self.started = False
            return Status.FAILURE
        result = self.child.execute_tick()
        if result.completed:
            self.started = False
            self.runtime.clock.cancel(self.timer)
            self.reset_child()
        return result

    def _fire(self) -> None:
        if self.child.status is Status.RUNNING:
            self.child_halted = True
            self.reset_child()
            self.runtime.emit_wake_up()

    def halt(self) -> None:
        self.started = False
        self.runtime.clock.cancel(self.timer)
        super().halt()
