"""ReactiveFallback (BT.CPP src/controls/reactive_fallback.cpp).

Every tick starts at child 0. FAILURE: next child. SKIPPED: reset that child, next.
RUNNING at child i: halt every other child in index order and return RUNNING. SUCCESS:
resetChildren (a later RUNNING child is halted), SUCCESS. After the last child:
resetChildren; SKIPPED if all were skipped, else FAILURE.
"""

from __future__ import annotations

from btverify.executor.node import ControlNode
from btverify.executor.status import Status


class ReactiveFallback(ControlNode):
    def tick(self) -> Status:
        all_skipped = True
        self.set_status(Status.RUNNING)
        for index, child in enumerate(self.children):
            result = child.execute_tick()
            all_skipped = all_skipped and result is Status.SKIPPED
            if result is Status.RUNNING:
                for other in range(len(self.children)):
                    if other != index:
                        self.halt_child(other)
                return Status.RUNNING
            if result is Status.SUCCESS:
                self.reset_children()
                return Status.SUCCESS
            if result is Status.SKIPPED:
                self.halt_child(index)
            elif result is not Status.FAILURE:
                raise self.child_returned_idle()
        self.reset_children()
        return Status.SKIPPED if all_skipped else Status.FAILURE
