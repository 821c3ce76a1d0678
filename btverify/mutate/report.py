"""Rendering a mutation campaign: text, JSON (format `btverify-mutate`), SARIF.

Every surviving mutant is also a lint-style `Finding` (rule `mutant-survives`, at the
changed element's file:line), so that SARIF viewers and code review show it where the
mistake would be; the text and JSON outputs add its XML diff. Equivalent, unknown and
invalid mutants are listed apart and not scored.
"""

from __future__ import annotations

import json

from btverify.lint.finding import Finding, Rule
from btverify.lint.formats import render_sarif
from btverify.report.sarif import repository_root
from btverify.mutate import TreeCampaign

MARKER = "btverify mutate report"
FORMAT = "btverify-mutate"
RULE = Rule("mutant-survives", "a mutant of the tree that no property of the spec catches",
            "warning")


def findings(campaigns: list[TreeCampaign]) -> list[Finding]:
    return [Finding(m.location, RULE.severity,
                    f"mutant {m.id} ({m.operator}) survives: {m.description}; no property "
                    "of the spec notices", RULE.id,
                    hint="add a property that this change violates, or accept it")
            for c in campaigns for m, _ in c.with_status("survived")]


def exit_code(campaigns: list[TreeCampaign]) -> int:
    """1 if a mutant survives, else 3 if one is unknown, else 0."""
    statuses = {o.status for c in campaigns for o in c.outcomes}
    return 1 if "survived" in statuses else 3 if "unknown" in statuses else 0


def _percent(killed: int, total: int) -> str:
    return f"{100 * killed / total:.0f}%" if total else "-"


def render_text(campaigns: list[TreeCampaign]) -> str:
    lines = []
    for c in campaigns:
        counts = {s: len(c.with_status(s)) for s in
                  ("killed", "survived", "equivalent", "unknown", "invalid", "error")}
        lines.append(f"{MARKER}: {c.tree} (spec {c.spec})")
        lines.append(f"  {len(c.mutants)} mutants: " +
                     ", ".join(f"{n} {s}" for s, n in counts.items()))
        _, scored = c.suite_score()
        lines.append("")
        lines.append(f"mutation score (killed of {scored} scored mutants)")
        rows = list(c.properties) + [f"{name} (built-in)" for name in c.checks]
        width = max([len(row) for row in rows] + [5])
        for row, name in zip(rows, c.properties + c.checks):
            killed, total = c.score(name)
            lines.append(f"  {row:<{width}}  {killed:>4}  {_percent(killed, total):>4}")
        killed, total = c.suite_score()
        lines.append(f"  {'suite':<{width}}  {killed:>4}  {_percent(killed, total):>4}")
        survivors = c.with_status("survived")
        if survivors:
            lines.append("")
            lines.append("surviving mutants")
            for m, _ in survivors:
                lines.append(f"{m.location}: warning: mutant {m.id} ({m.operator}) survives: "
                             f"{m.description} [{RULE.id}]")
                lines.extend("    " + line for line in m.diff.splitlines())
        for status, title in (("equivalent", "equivalent mutants (no observable difference)"),
                              ("unknown", "mutants a limit left undecided"),
                              ("invalid", "invalid mutants (not scored)"),
                              ("error", "mutants btverify failed on (a btverify bug; not "
                                        "scored)")):
            listed = c.with_status(status)
            if listed:
                lines.append("")
                lines.append(title)
                for m, o in listed:
                    why = f": {o.message}" if o.message else \
                        f" (unknown: {', '.join(o.unknown)})" if o.unknown else ""
                    lines.append(f"  {m.location}: {m.id} ({m.operator}) {m.description}{why}")
        lines.append("")
    return "\n".join(lines)


def to_json(campaigns: list[TreeCampaign]) -> dict:
    trees = []
    for c in campaigns:
        killed, total = c.suite_score()
        trees.append({
            "tree": c.tree, "spec": c.spec,
            "score": {p: dict(zip(("killed", "scored"), c.score(p))) for p in c.properties},
            "builtin_score": {p: dict(zip(("killed", "scored"), c.score(p)))
                              for p in c.checks},
            "suite": {"killed": killed, "scored": total},
            "mutants": [{"id": m.id, "operator": m.operator, "description": m.description,
                         "file": m.location.file, "line": m.location.line,
                         "column": m.location.column, "status": o.status,
                         "killed_by": list(o.killed_by), "unknown": list(o.unknown),
                         "message": o.message, "seconds": round(o.seconds, 3),
                         "diff": m.diff}
                        for m, o in zip(c.mutants, c.outcomes)]})
    return {"format": FORMAT, "version": 1, "trees": trees,
            "exit_code": exit_code(campaigns)}


def render_json(campaigns: list[TreeCampaign]) -> str:
    return json.dumps(to_json(campaigns), indent=1) + "\n"


def render_sarif_report(campaigns: list[TreeCampaign]) -> str:
    """SARIF 2.1.0 with URIs relative to the repository root (as `check` and `lint`)."""
    files = sorted({f for c in campaigns for f in [c.tree]})
    return render_sarif(findings(campaigns), files, {RULE.id: RULE}, repository_root())


RENDERERS = {"text": render_text, "json": render_json, "sarif": render_sarif_report}
