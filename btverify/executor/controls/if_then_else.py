"""IfThenElse (BT.CPP src/controls/if_then_else_node.cpp; 2 or 3 children).

While no branch is active it ticks the condition (child 0): RUNNING -> RUNNING;
SUCCESS -> branch 1; FAILURE -> branch 2, or with 2 children FAILURE *without resetting
anything* (the condition keeps its FAILURE status). The chosen branch is ticked: RUNNING
-> RUNNING, remembered, so the condition is not re-ticked while it runs; otherwise
resetChildren, forget the branch, return its result. A SKIPPED condition falls through
to BT.CPP's `Something unexpected happened in IfThenElseNode`. Halt forgets the branch.
"""

from __future__ import annotations

from btverify.executor.errors import TickError
from btverify.executor.node import ControlNode
from btverify.executor.status import Status


class IfThenElse(ControlNode):
    def __init__(self, instance, context):
        super().__init__(instance, context)
        self.branch = 0

    def tick(self) -> Status:
        count = len(self.children)
        if count not in (2, 3):
            raise TickError("IfThenElseNode must have either 2 or 3 children",
                            kind="std::logic_error")
        self.set_status(Status.RUNNING)
        if self.branch == 0:
            condition = self.children[0].execute_tick()
            if condition is Status.RUNNING:
                return Status.RUNNING
            if condition is Status.SUCCESS:
                self.branch = 1
            elif condition is Status.FAILURE:
                if count == 3:
                    self.branch = 2
                else:
                    return Status.FAILURE
        if self.branch > 0:
            result = self.children[self.branch].execute_tick()
            if result is Status.RUNNING:
                return Status.RUNNING
            self.reset_children()
            self.branch = 0
            return result
        raise TickError("Something unexpected happened in IfThenElseNode",
                        kind="std::logic_error")

    def halt(self) -> None:
        self.branch = 0
        super().halt()
