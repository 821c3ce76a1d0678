"""Script (BT.CPP include/behaviortree_cpp/actions/script_node.h; port `code`).

Runs the script on the node's blackboard scope and returns SUCCESS; a script error
aborts the tick (`Error in script [code]\\n...`). The code is re-parsed only when the
port's value changes.
"""

from __future__ import annotations

from btverify.executor.builtin_leaf import BuiltinSyncAction
from btverify.executor.errors import runtime_error
from btverify.executor.node import PortError
from btverify.executor.scripting import Script as CompiledScript
from btverify.executor.status import Status


class Script(BuiltinSyncAction):
    def __init__(self, instance, context):
        super().__init__(instance, context)
        self._script: CompiledScript | None = None
        self._load()

    def _load(self) -> CompiledScript:
        try:
            code = self.get_input("code", "std::string")
        except PortError:
            raise runtime_error("Missing port [code] in Script") from None
        if self._script is None or self._script.code != code:
            self._script = CompiledScript(code, self.location)
        return self._script

    def tick(self) -> Status:
        self._load().run(self.blackboard)
        return Status.SUCCESS
