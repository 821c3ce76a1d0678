"""The machine-readable report (format `btverify-report`, version 1)."""

from __future__ import annotations

import json

from btverify.counterexample import NodeRef
from btverify.report.model import PropertyResult, Report

REPORT_FORMAT = "btverify-report"
REPORT_VERSION = 1


def _node(node: NodeRef) -> dict:
    return {"path": node.path, "id": node.id, "file": node.location.file,
            "line": node.location.line, "column": node.location.column}


def _result(result: PropertyResult) -> dict:
    return {
        "name": result.name, "sentence": result.sentence, "formula": result.formula,
        "file": result.location.file, "line": result.location.line,
        "column": result.location.column, "kind": result.kind,
        "verdict": result.verdict.value, "engine": result.engine,
        "states": result.states, "transitions": result.transitions, "depth": result.depth,
        "seconds": round(result.seconds, 4), "reason": result.reason,
        "sliced": result.sliced, "assumptions": list(result.assumptions),
        "nodes": [_node(n) for n in result.nodes],
        "trace": result.trace.to_json() if result.trace else None,
        "trace_file": result.trace_file,
        "vacuous": list(result.vacuous),
    }


def to_json(report: Report) -> dict:
    return {
        "format": REPORT_FORMAT, "version": REPORT_VERSION,
        "tree": report.tree, "spec": report.spec, "main_tree": report.main_tree,
        "exit_code": report.exit_code, "seconds": round(report.seconds, 4),
        "state_variables": report.state_variables, "inputs": report.inputs,
        "havoc": [_node(n) for n in report.havoc], "notes": list(report.notes),
        "properties": [_result(r) for r in report.results],
        "coverage": _coverage(report.coverage),
    }


def _coverage(coverage) -> dict | None:
    if coverage is None:
        return None
    return {"goals": coverage.goals, "undecided": list(coverage.undecided),
            "findings": [{"file": f.location.file, "line": f.location.line,
                          "column": f.location.column, "severity": f.severity,
                          "rule": f.rule, "message": f.message}
                         for f in coverage.findings]}


def render(report: Report) -> str:
    return json.dumps(to_json(report), indent=1) + "\n"
