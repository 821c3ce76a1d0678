"""Scripts as nodes run them: parsed once when the tree is built, evaluated on the
node's blackboard scope (`btverify.script`), errors as BT.CPP reports them.

BT.CPP's `ParseScript` (src/scripting/script_parser.cpp) wraps every runtime error of a
script as `Error in script [<code>]\\n<message>`; conversion errors of `BT::Any` reach
the caller bare. `BlackboardEnvironment` is the `ScriptEnvironment` over one scope.
"""

from __future__ import annotations

from btverify.document import Location
from btverify.executor.blackboard import Blackboard
from btverify.executor.errors import TickError
from btverify.script import ast
from btverify.script.errors import ScriptRuntimeError
from btverify.script.evaluator import evaluate
from btverify.script.parser import parse_script
from btverify.script.types import Entry as ScriptEntry
from btverify.script.values import EMPTY, MaybeValue, to_bool


class BlackboardEnvironment:
    """What a script sees of a blackboard scope (`@key` is the root scope's `key`)."""

    def __init__(self, blackboard: Blackboard):
        self.blackboard = blackboard

    @staticmethod
    def _key(key: str, root: bool) -> str:
        return "@" + key if root else key

    def entry(self, key: str, root: bool = False) -> ScriptEntry | None:
        found = self.blackboard.get_entry(self._key(key, root))
        if found is None:
            return None
        return ScriptEntry(found.value, found.cpp_type, found.declared)

    def store(self, key: str, root: bool, entry: ScriptEntry) -> None:
        name = self._key(key, root)
        target = self.blackboard.get_entry(name)
        if target is None:
            target = self.blackboard.create_entry(name, entry.declared)
            if entry.value is EMPTY:
                return
        target.declared = entry.declared
        target.write(entry.value, entry.cpp_type)

    def enum_value(self, name: str) -> int | None:
        return None


class Script:
    """One script attribute or port: `code` parsed at build time (syntax errors are
    `InputError`s at `location`)."""

    def __init__(self, code: str, location: Location | None = None):
        self.code = code
        self.program: ast.Program = parse_script(code, location)

    def run(self, blackboard: Blackboard) -> MaybeValue:
        """Evaluate; a runtime error becomes the `TickError` BT.CPP throws."""
        try:
            return evaluate(self.program, BlackboardEnvironment(blackboard))
        except ScriptRuntimeError as error:
            raise TickError(error.engine_message(self.code)) from None

    def holds(self, blackboard: Blackboard) -> bool:
        """`run`, then BT.CPP's `cast<bool>()`."""
        value = self.run(blackboard)
        try:
            return to_bool(value)
        except ScriptRuntimeError as error:
            raise TickError(error.message) from None
