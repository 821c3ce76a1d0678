"""Precondition (BT.CPP include/behaviortree_cpp/decorators/script_precondition.h;
ports `if` (a script) and `else`, default FAILURE).

If the child is not running and `if` is false: return `else` without ticking the child.
Otherwise tick the child and remember whether it is RUNNING; while it is, `if` is not
evaluated again. The node does not set itself RUNNING before the child. Quirk kept from
BT.CPP: halting the node does not clear the "child running" memory, so after a halt the
next tick runs the child again without checking `if`.
"""

from __future__ import annotations

from btverify.executor.errors import runtime_error
from btverify.executor.node import DecoratorNode, PortError
from btverify.executor.scripting import Script
from btverify.executor.status import Status


class Precondition(DecoratorNode):
    def __init__(self, instance, context):
        super().__init__(instance, context)
        self.child_running = False
        self._script: Script | None = None

    def _condition(self) -> Script:
        try:
            code = self.get_input("if")
        except PortError:
            raise runtime_error("Missing parameter [if] in Precondition") from None
        if self._script is None or self._script.code != code:
            self._script = Script(code, self.location)
        return self._script

    def tick(self) -> Status:
        script = self._condition()
        try:
            otherwise = self.get_input("else")
        except PortError:
            raise runtime_error("Missing parameter [else] in Precondition") from None
        if self.child_running or script.holds(self.blackboard):
            result = self.child.execute_tick()
            self.child_running = result is Status.RUNNING
            if result.completed:
                self.reset_child()
            return result
        return otherwise
