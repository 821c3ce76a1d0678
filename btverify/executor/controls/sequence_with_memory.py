"""SequenceWithMemory (BT.CPP src/controls/sequence_with_memory_node.cpp).

Like Sequence, but it yields (wake-up, RUNNING) after every child that succeeds
synchronously with children left; a child FAILURE resets only the children from the
failed one onwards, keeps the index and returns FAILURE, so the next activation resumes
at the failed child. Halt resets the children but keeps the index. After the last child:
resetChildren, index 0, skipped count 0, SUCCESS (SKIPPED if all were skipped; the node
then stays RUNNING, and a new pass counts its skipped children afresh).
"""

from __future__ import annotations

from btverify.executor.node import ControlNode
from btverify.executor.status import Status


class SequenceWithMemory(ControlNode):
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
            if result is Status.FAILURE:
                for index in range(self.current, count):
                    self.halt_child(index)
                return Status.FAILURE
            if result is Status.SUCCESS:
                self.current += 1
                if previous is Status.IDLE and self.current < count:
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
        return Status.SKIPPED if all_skipped else Status.SUCCESS
