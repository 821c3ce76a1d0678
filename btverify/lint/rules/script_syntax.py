"""Scripts that do not parse. BT.CPP 4 parses every script when it builds the tree and
refuses the file if one is malformed."""

from __future__ import annotations

from typing import Iterator

from btverify.lint.context import LintContext
from btverify.lint.finding import Finding, Rule
from btverify.lint.outcomes import canonical_id
from btverify.lint.scripts import parse
from btverify.script.sites import scripts_of
from btverify.script.errors import ScriptSyntaxError

SCRIPT_SYNTAX = Rule("script-syntax", "script that does not parse", "error")
RULES = (SCRIPT_SYNTAX,)


def check(context: LintContext) -> Iterator[Finding]:
    for _, node in context.nodes():
        for attribute, text in scripts_of(node, canonical_id(node, context.version),
                                          context.version):
            try:
                parse(text)
            except ScriptSyntaxError as error:
                yield Finding(node.location, "error",
                              f"{attribute}=\"{text}\" does not parse: {error.message} "
                              f"(at character {error.offset + 1})", SCRIPT_SYNTAX.id,
                              hint=error.hint)
