"""The tree's script texts, each parsed once per compilation.

A text is parsed in the SPEC dialect (BT.CPP's script grammar, with the spec's dotted
names: `sensor.x`, `world.y`, `port.z`), as a program (statements) or an expression.
A text that does not parse raises `ScriptSyntaxError` at `where`, each time it is asked.
"""

from __future__ import annotations

from btverify.document import Location
from btverify.script.lexer import Dialect
from btverify.script.parser import parse_expression, parse_script


class ParsedScripts:
    """Parse trees of script texts by (text, program or expression)."""

    def __init__(self):
        self._trees: dict[tuple[str, bool], object] = {}

    def parse(self, text: str, where: Location | None, statements: bool):
        key = (text, statements)
        tree = self._trees.get(key)
        if tree is None:
            tree = (parse_script(text, where, Dialect.SPEC) if statements
                    else parse_expression(text, where, Dialect.SPEC))
            self._trees[key] = tree
        return tree
