"""Sequence and AsyncSequence (BT.CPP src/controls/sequence_node.cpp).

Ticks the children from the current index. RUNNING: return RUNNING, resume at that
child next time (earlier children keep SUCCESS). FAILURE: resetChildren, index 0,
FAILURE. SUCCESS or SKIPPED: next child. After the last: resetChildren, index 0; SKIPPED
if every child was skipped in this activation, else SUCCESS. AsyncSequence also yields:
after a child that completed SUCCESS synchronously (it was IDLE) with children left, it
emits the wake-up signal and returns RUNNING. Halt: index 0, resetChildren.

Fallback (`fallback.py`) is this node with the roles of SUCCESS and FAILURE swapped:
`stops_on` is the child result that ends the activation early, `moves_on` the one that
goes on to the next child (and the result after the last child).
"""

from __future__ import annotations

from btverify.executor.node import ControlNode
from btverify.executor.status import Status


class Sequence(ControlNode):
    asynchronous = False
    stops_on = Status.FAILURE
    moves_on = Status.SUCCESS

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
            if result is self.stops_on:
                self.reset_children()
                self.current = 0
                return self.stops_on
            if result is self.moves_on:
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
        return Status.SKIPPED if all_skipped else self.moves_on

    def halt(self) -> None:
        self.current = 0
        self.skipped = 0
        super().halt()


class AsyncSequence(Sequence):
    asynchronous = True
