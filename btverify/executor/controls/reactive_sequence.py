"""ReactiveSequence (BT.CPP src/controls/reactive_sequence.cpp).

Every tick starts at child 0. SUCCESS: next child. SKIPPED: reset that child, next.
RUNNING at child i: halt every other child in index order (earlier ones that succeeded
go back to IDLE, a later RUNNING one gets onHalted) and return RUNNING. FAILURE:
resetChildren, FAILURE. After the last child: resetChildren; SKIPPED if all were
skipped, else SUCCESS. Several RUNNING children are allowed (BT.CPP's exception for
that is off by default).

ReactiveFallback (`reactive_fallback.py`) is this node with SUCCESS and FAILURE swapped:
`stops_on` ends the activation, `moves_on` goes on to the next child.
"""

from __future__ import annotations

from btverify.executor.node import ControlNode
from btverify.executor.status import Status


class ReactiveSequence(ControlNode):
    stops_on = Status.FAILURE
    moves_on = Status.SUCCESS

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
            if result is self.stops_on:
                self.reset_children()
                return self.stops_on
            if result is Status.SKIPPED:
                self.halt_child(index)
            elif result is not self.moves_on:
                raise self.child_returned_idle()
        self.reset_children()
        return Status.SKIPPED if all_skipped else self.moves_on
