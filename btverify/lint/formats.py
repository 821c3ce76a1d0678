"""Findings as text (the compiler convention), JSON, or SARIF 2.1.0.

Text: one `file:line:col: severity: message [rule]` line per finding, a `  hint:` line
under it when there is one, and a summary line. JSON: `{"findings": [...], "summary":
{...}}`. SARIF: the log of `btverify.report.sarif` (shared with `check`): one run whose
driver lists the rules that fired; each result has `ruleId`, `level`, a location with
a URI relative to the base directory, and a fingerprint.
"""

from __future__ import annotations

import json
from typing import Iterable, Mapping

from btverify.lint.finding import SEVERITIES, Finding, Rule
from btverify.report.sarif import SarifResult, SarifRule, artifact_uri, dumps, sarif_log


def summary(findings: Iterable[Finding]) -> dict[str, int]:
    counts = {severity: 0 for severity in SEVERITIES}
    for finding in findings:
        counts[finding.severity] += 1
    return {"errors": counts["error"], "warnings": counts["warning"], "notes": counts["note"]}


def render_text(findings: list[Finding], files: list[str]) -> str:
    lines = []
    for finding in findings:
        lines.append(f"{finding.location}: {finding.severity}: {finding.message} "
                     f"[{finding.rule}]")
        if finding.hint:
            lines.append(f"  hint: {finding.hint}")
    counts = summary(findings)
    checked = f"{len(files)} file" + ("" if len(files) == 1 else "s")
    lines.append(f"{checked} checked: {counts['errors']} error(s), {counts['warnings']} "
                 f"warning(s), {counts['notes']} note(s)")
    return "\n".join(lines) + "\n"


def _finding_json(finding: Finding) -> dict:
    return {"file": finding.location.file, "line": finding.location.line,
            "column": finding.location.column, "severity": finding.severity,
            "rule": finding.rule, "message": finding.message, "hint": finding.hint}


def render_json(findings: list[Finding], files: list[str]) -> str:
    document = {"files": files, "findings": [_finding_json(f) for f in findings],
                "summary": summary(findings)}
    return json.dumps(document, indent=2) + "\n"


def render_sarif(findings: list[Finding], files: list[str], rules: Mapping[str, Rule],
                 base_dir: str) -> str:
    """SARIF 2.1.0 through `btverify.report.sarif`: URIs relative to `base_dir`."""
    fired = sorted({finding.rule for finding in findings})
    descriptors = [_rule(rule_id, rules.get(rule_id)) for rule_id in fired]
    results = [SarifResult(
        rule=finding.rule, level=finding.severity,
        message=finding.message + (f" (hint: {finding.hint})" if finding.hint else ""),
        locations=(finding.location,),
        fingerprint=(finding.rule, artifact_uri(finding.location.file, base_dir),
                     finding.message)) for finding in findings]
    return dumps(sarif_log(descriptors, results, files, base_dir))


def _rule(rule_id: str, rule: Rule | None) -> SarifRule:
    if rule is None:
        return SarifRule(rule_id, rule_id, "error")
    return SarifRule(rule.id, rule.summary, rule.severity)
