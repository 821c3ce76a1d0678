"""RoundRobin (Nav2 nav2_behavior_tree/plugins/control/round_robin_node.cpp): main
d64b6164 (`RoundRobin`) and Humble 4cefd255 (`RoundRobinHumble`), which differ.

main: from the remembered child, tick children until one succeeds (SUCCESS, all
children halted, failure count 0) or runs (RUNNING, the index stays on it); a FAILURE
counts one more consecutive failure (the count survives across ticks) and a SKIPPED one
more skip (counted within this tick) and moves the index on. Passing the last child
wraps to the first when `wrap_around` (read once, when the node is built; default
false), else the loop ends there, whatever that child returned (even SUCCESS). When the
failures and skips reach the number of children, or at that end: halt (children
halted, index and failure count 0), SKIPPED if every child skipped in this tick, else
FAILURE.

Humble: always wraps; a SUCCESS moves the index on (the next activation starts at the
next child) and succeeds; a FAILURE moves it on and counts; when every child failed in
a row: halt and FAILURE. No SKIPPED (BT.CPP 3.8 has none).
"""

from __future__ import annotations

from btverify.executor.errors import logic_error
from btverify.executor.node import ControlNode, PortError
from btverify.executor.status import Status


class RoundRobin(ControlNode):
    def __init__(self, instance, context):
        super().__init__(instance, context)
        self.current = 0
        self.failed = 0
        try:
            self.wrap_around = bool(self.get_input("wrap_around"))
        except PortError:
            self.wrap_around = False

    def tick(self) -> Status:
        count = len(self.children)
        self.set_status(Status.RUNNING)
        skipped = 0
        while self.failed + skipped < count:
            status = self.children[self.current].execute_tick()
            if status is not Status.RUNNING:
                self.current += 1
                if self.current == count:
                    if not self.wrap_around:
                        skipped += status is Status.SKIPPED
                        self.failed += status is Status.FAILURE
                        break
                    self.current = 0
            if status is Status.SUCCESS:
                self.failed = 0
                self.reset_children()
                return Status.SUCCESS
            if status is Status.RUNNING:
                return Status.RUNNING
            if status is Status.FAILURE:
                self.failed += 1
            elif status is Status.SKIPPED:
                skipped += 1
            else:
                raise logic_error("Invalid status return from BT node")
        all_skipped = skipped == count
        self.halt()
        return Status.SKIPPED if all_skipped else Status.FAILURE

    def halt(self) -> None:
        super().halt()
        self.current = 0
        self.failed = 0


class RoundRobinHumble(ControlNode):
    def __init__(self, instance, context):
        super().__init__(instance, context)
        self.current = 0
        self.failed = 0

    def tick(self) -> Status:
        count = len(self.children)
        self.set_status(Status.RUNNING)
        while self.failed < count:
            status = self.children[self.current].execute_tick()
            if status is Status.RUNNING:
                return Status.RUNNING
            if status not in (Status.SUCCESS, Status.FAILURE):
                raise logic_error("Invalid status return from BT node")
            self.current = (self.current + 1) % count
            if status is Status.SUCCESS:
                self.failed = 0
                self.reset_children()
                return Status.SUCCESS
            self.failed += 1
        self.halt()
        return Status.FAILURE

    def halt(self) -> None:
        super().halt()
        self.current = 0
        self.failed = 0
