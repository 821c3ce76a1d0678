"""ScriptCondition (BT.CPP include/behaviortree_cpp/actions/script_condition.h; port
`code`): SUCCESS if the expression is true (BT.CPP `cast<bool>`), else FAILURE.
"""

from __future__ import annotations

from btverify.executor.builtin_leaf import BuiltinCondition
from btverify.executor.errors import runtime_error
from btverify.executor.node import PortError
from btverify.executor.scripting import Script
from btverify.executor.status import Status


class ScriptCondition(BuiltinCondition):
    def __init__(self, instance, context):
        super().__init__(instance, context)
        self._script: Script | None = None
        self._load()

    def _load(self) -> Script:
        try:
            code = self.get_input("code", "std::string")
        except PortError:
            raise runtime_error("Missing port [code] in ScriptCondition") from None
        if self._script is None or self._script.code != code:
            self._script = Script(code, self.location)
        return self._script

    def tick(self) -> Status:
        return Status.SUCCESS if self._load().holds(self.blackboard) else Status.FAILURE
