"""Sleep (BT.CPP src/actions/sleep_node.cpp; port `msec`), a stateful action.

onStart: `msec` 0 -> SUCCESS at once; otherwise start a timer on the executor's clock
and return RUNNING. onRunning: RUNNING until the timer fired (it emits the wake-up
signal), then SUCCESS. onHalted cancels the timer.
"""

from __future__ import annotations

from btverify.executor.errors import runtime_error
from btverify.executor.node import PortError, TreeNode
from btverify.executor.status import Status


class Sleep(TreeNode):
    def __init__(self, instance, context):
        super().__init__(instance, context)
        self.waiting = False
        self.timer: int | None = None

    def tick(self) -> Status:
        if self.status is Status.IDLE:
            return self._on_start()
        if self.status is Status.RUNNING:
            return Status.RUNNING if self.waiting else Status.SUCCESS
        return self.status

    def _on_start(self) -> Status:
        try:
            msec = self.get_input("msec")
        except PortError:
            raise runtime_error("Missing parameter [msec] in SleepNode") from None
        if msec <= 0:
            return Status.SUCCESS
        self.set_status(Status.RUNNING)
        self.waiting = True
        self.timer = self.runtime.clock.add_timer(msec, self._fire)
        return Status.RUNNING

    def _fire(self) -> None:
        self.runtime.emit_wake_up()
        self.waiting = False

    def halt(self) -> None:
        if self.status is Status.RUNNING:
            self.waiting = False
            self.runtime.clock.cancel(self.timer)
        self.reset_status()
