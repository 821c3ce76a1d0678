"""RateController (Nav2 nav2_behavior_tree/plugins/decorator/rate_controller.cpp, main
d64b6164; Humble 4cefd255 is the same without SKIPPED).

Starting from IDLE it reads `hz` (default 10), restarts its clock and ticks the child.
Afterwards it ticks the child while the child is RUNNING, or when 1/hz seconds have
passed since the start or since the child's last SUCCESS (measured as BT.CPP does:
the elapsed time as a `float` number of seconds, compared with the period as a double);
otherwise it returns RUNNING without ticking it. The child's SUCCESS restarts the clock.
Halt: the child is halted; the clock restarts at the next start from IDLE.
"""

from __future__ import annotations

from btverify.executor.node import DecoratorNode, PortError
from btverify.executor.status import Status
from btverify.nodes.nav2_time import period_elapsed


class RateController(DecoratorNode):
    def __init__(self, instance, context):
        super().__init__(instance, context)
        self.first_time = False
        self.hz = 10.0
        self.start_ms = 0.0

    def tick(self) -> Status:
        if self.status is Status.IDLE:
            self._read_hz()
            self.start_ms = self.runtime.clock.now_ms
            self.first_time = True
        self.set_status(Status.RUNNING)
        elapsed = self.runtime.clock.now_ms - self.start_ms
        if not (self.first_time or self.child.status is Status.RUNNING
                or period_elapsed(elapsed, self.hz)):
            return self.status
        self.first_time = False
        status = self.child.execute_tick()
        if status is Status.SUCCESS:
            self.start_ms = self.runtime.clock.now_ms
        return status

    def _read_hz(self) -> None:
        """`initialize()`: `double hz = 1.0; getInput("hz", hz)`."""
        try:
            self.hz = float(self.get_input("hz"))
        except PortError:
            self.hz = 1.0

    def halt(self) -> None:
        """DecoratorNode::halt (Nav2 has no override): the child is halted."""
        super().halt()
