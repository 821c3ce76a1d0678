"""The blackboard names the scripts of a tree use (where scripts appear:
`btverify.script.sites`)."""

from __future__ import annotations

from btverify.script import ast
from btverify.script.parser import parse_script
from btverify.script.walk import names_read, names_written


def names(program: ast.Program) -> tuple[set[str], set[str]]:
    """(keys read, keys written) by a parsed script, `@key` spelt with its `@`
    (`btverify.script.walk`: a compound assignment both reads and writes)."""
    return ({name.spelling for name in names_read(program)},
            {name.spelling for name in names_written(program)})


def parse(text: str) -> ast.Program:
    """Parse a script; raises `btverify.script.errors.ScriptSyntaxError`."""
    return parse_script(text)
