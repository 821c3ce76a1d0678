"""WhileDoElse (BT.CPP src/controls/while_do_else_node.cpp; 2 or 3 children).

Ticks the condition every tick: RUNNING -> RUNNING. SUCCESS -> halt the else-branch,
tick the do-branch. FAILURE -> with 3 children halt the do-branch and tick the
else-branch; with 2 the result is FAILURE. A RUNNING result is returned as is;
otherwise resetChildren and return it. A SKIPPED condition leaves the result IDLE, which
BT.CPP then refuses to store (`...not allowed to set manually the status to IDLE`).
"""

from __future__ import annotations

from btverify.executor.errors import TickError
from btverify.executor.node import ControlNode
from btverify.executor.status import Status


class WhileDoElse(ControlNode):
    def tick(self) -> Status:
        count = len(self.children)
        if count not in (2, 3):
            raise TickError("WhileDoElseNode must have either 2 or 3 children",
                            kind="std::logic_error")
        self.set_status(Status.RUNNING)
        condition = self.children[0].execute_tick()
        if condition is Status.RUNNING:
            return Status.RUNNING
        result = Status.IDLE
        if condition is Status.SUCCESS:
            if count == 3:
                self.halt_child(2)
            result = self.children[1].execute_tick()
        elif condition is Status.FAILURE:
            if count == 3:
                self.halt_child(1)
                result = self.children[2].execute_tick()
            else:
                result = Status.FAILURE
        if result is Status.RUNNING:
            return Status.RUNNING
        self.reset_children()
        return result
