"""Fallback and AsyncFallback (BT.CPP src/controls/fallback_node.cpp).

The mirror image of Sequence: FAILURE or SKIPPED moves to the next child, RUNNING is
resumed next time, the first SUCCESS resets every child and returns SUCCESS; after the
last child: resetChildren, FAILURE (SKIPPED if all were skipped). AsyncFallback yields
(wake-up, RUNNING) after a child that failed synchronously with children left.
Halt: index 0, resetChildren.
"""

from __future__ import annotations

from btverify.executor.node import ControlNode
from btverify.executor.status import Status


class Fallback(ControlNode):
    asynchronous = False

    def __init__(self, instance, context):
        super().__init__(instance, context)
        self.current = 0
        self.skipped = 0

    def tick(self) -> Status:
        count = len(self.children)
        if self.status is Status.IDLE:
            self.skipped = 0
        self.set_status(Status.RUNNING)
        while self.current < count:
            child = self.children[self.current]
            previous = child.status
            result = child.execute_tick()
            if result is Status.RUNNING:
                return Status.RUNNING
            if result is Status.SUCCESS:
                self.reset_children()
                self.current = 0
                return Status.SUCCESS
            if result is Status.FAILURE:
                self.current += 1
                if (self.asynchronous and previous is Status.IDLE
                        and self.current < count):
                    self.runtime.emit_wake_up()
                    return Status.RUNNING
            elif result is Status.SKIPPED:
                self.current += 1
                self.skipped += 1
            else:
                raise self.child_returned_idle()
        all_skipped = self.skipped == count
        if self.current == count:
            self.reset_children()
            self.current = 0
            self.skipped = 0
        return Status.SKIPPED if all_skipped else Status.FAILURE

    def halt(self) -> None:
        self.current = 0
        self.skipped = 0
        super().halt()


class AsyncFallback(Fallback):
    asynchronous = True
