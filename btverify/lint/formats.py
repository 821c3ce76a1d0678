"""Findings as text (the compiler convention), JSON, or SARIF 2.1.0.

Text: one `file:line:col: severity: message [rule]` line per finding, a `  hint:` line
under it when there is one, and a summary line. JSON: `{"findings": [...], "summary":
{...}}`. SARIF: one run whose driver lists the rules that fired; each result has
`ruleId`, `level` and a physical location with `startLine` and `startColumn`.
"""

from __future__ import annotations

import json
from typing import Iterable, Mapping

from btverify import __version__
from btverify.lint.finding import SEVERITIES, Finding, Rule

SARIF_SCHEMA = "https://json.schemastore.org/sarif-2.1.0.json"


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


def render_sarif(findings: list[Finding], files: list[str], rules: Mapping[str, Rule]) -> str:
    fired = sorted({finding.rule for finding in findings})
    descriptors = [_rule_descriptor(rule_id, rules.get(rule_id)) for rule_id in fired]
    index = {rule_id: position for position, rule_id in enumerate(fired)}
    results = []
    for finding in findings:
        text = finding.message + (f" (hint: {finding.hint})" if finding.hint else "")
        results.append({
            "ruleId": finding.rule,
            "ruleIndex": index[finding.rule],
            "level": finding.severity,
            "message": {"text": text},
            "locations": [{"physicalLocation": {
                "artifactLocation": {"uri": finding.location.file},
                "region": {"startLine": finding.location.line,
                           "startColumn": finding.location.column},
            }}],
        })
    log = {
        "$schema": SARIF_SCHEMA,
        "version": "2.1.0",
        "runs": [{
            "tool": {"driver": {"name": "btverify", "version": __version__,
                                "rules": descriptors}},
            "artifacts": [{"location": {"uri": path}} for path in files],
            "results": results,
        }],
    }
    return json.dumps(log, indent=2) + "\n"


def _rule_descriptor(rule_id: str, rule: Rule | None) -> dict:
    if rule is None:
        return {"id": rule_id, "shortDescription": {"text": rule_id}}
    return {"id": rule.id, "shortDescription": {"text": rule.summary},
            "defaultConfiguration": {"level": rule.severity}}
