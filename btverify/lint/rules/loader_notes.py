"""What the loader repaired or assumed (tinyxml2-style repairs, an inferred format
version, a tree defined twice), reported as findings under the loader's own rule ids."""

from __future__ import annotations

from typing import Iterator

from btverify.lint.context import LintContext
from btverify.lint.finding import Finding, Rule

RULES = (
    Rule("xml-repaired", "text that is not well-formed XML but that BT.CPP accepts", "note"),
    Rule("format-inferred", "the BTCPP_format was not given and was inferred", "note"),
    Rule("tree-redefined", "two trees with the same ID; the later one is used", "warning"),
)


def check(context: LintContext) -> Iterator[Finding]:
    for note in context.document.notes:
        yield Finding(note.location, note.severity, note.message, note.rule)
