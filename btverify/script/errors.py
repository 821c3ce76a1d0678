"""The two ways a script goes wrong: it does not parse, or it fails while running.

`ScriptSyntaxError` is bad input (an `InputError`: the tree cannot be built, as BT.CPP
refuses it at creation). `ScriptRuntimeError` is not: it is what the running tree does
when BT.CPP's script evaluation throws, and the executor reports it as the tick's error.
"""

from __future__ import annotations

from btverify.document import Location
from btverify.errors import InputError


def location_at(text: str, offset: int, location: Location | None) -> Location:
    """Where character `offset` of `text` is, given that `text` starts at `location`.

    Lines after the first start at column 1 (a multi-line attribute value continues at
    the start of the next source line). Without a `location` the text is `<script>`.
    """
    base = location or Location("<script>", 1, 1)
    before = text[:offset]
    newlines = before.count("\n")
    if newlines == 0:
        return Location(base.file, base.line, base.column + offset)
    return Location(base.file, base.line + newlines, offset - before.rfind("\n"))


class ScriptSyntaxError(InputError):
    """A script or expression that does not parse; `offset` is the character at fault."""

    def __init__(self, message: str, text: str, offset: int,
                 location: Location | None = None, hint: str | None = None):
        super().__init__(message, location_at(text, offset, location), hint)
        self.text = text
        self.offset = offset


class ScriptRuntimeError(Exception):
    """BT.CPP's script evaluation threw: `message` is BT.CPP's own text.

    `in_script` tells how BT.CPP reports it. True for the errors the script AST raises
    itself (`BT::RuntimeError`: the Script node rethrows them as
    `Error in script [<code>]\\n<message>`); False for conversion errors raised inside
    `BT::Any` (`std::runtime_error`, e.g. `Any failed string to number conversion`),
    which reach the caller bare.
    """

    def __init__(self, message: str, in_script: bool = True):
        super().__init__(message)
        self.message = message
        self.in_script = in_script

    def engine_message(self, code: str) -> str:
        """The text BT.CPP's tick exception carries when running script `code`."""
        if self.in_script:
            return f"Error in script [{code}]\n{self.message}"
        return self.message
