"""`btverify lint`: structural checks of a BehaviorTree.CPP document, no spec needed.

`lint(document, environment=None)` runs every rule of `btverify.lint.rules` and returns
its findings sorted by place. A spec's `Environment`, when given, adds its leaf models
(IDs that are then known) and its initial blackboard (entries that are then written).
`btverify.lint.formats` renders findings as compiler-style text, JSON or SARIF 2.1.0.
"""

from __future__ import annotations

from btverify.document import Document
from btverify.lint.context import LintContext
from btverify.lint.finding import SEVERITIES, Finding, Rule
from btverify.lint.rules import MODULES
from btverify.lint.suppress import LINT_IGNORE
from btverify.spec.model import Environment

RULES: dict[str, Rule] = {rule.id: rule for module in MODULES for rule in module.RULES}
RULES[LINT_IGNORE.id] = LINT_IGNORE
"""Every rule lint knows, by id (`lint-ignore`: of `btverify.lint.suppress`)."""

__all__ = ["Finding", "Rule", "RULES", "SEVERITIES", "lint", "has_errors"]


def lint(document: Document, environment: Environment | None = None) -> tuple[Finding, ...]:
    """Every finding of every rule on `document`, sorted by file, line, column, rule."""
    context = LintContext(document, environment)
    findings = {finding for module in MODULES for finding in module.check(context)}
    return tuple(sorted(findings, key=lambda f: (f.location, f.rule, f.message)))


def has_errors(findings) -> bool:
    return any(finding.severity == "error" for finding in findings)
