"""The machine-readable report: format `btverify-report`, version 2, described by the
JSON Schema `schemas/btverify-report-2.schema.json` of the repository (which the tests
validate real output against). One object per run: the worst exit code, one entry per
tree checked, one per tree that could not be."""

from __future__ import annotations

import json

from btverify import __version__
from btverify.document import Location
from btverify.report.formats import FORMATS, RenderOptions, Renderer
from btverify.report.model import PropertyResult, Report, ReportNote, RunReport, TreeFailure
from btverify.engines import Verdict
from btverify.trace.jsonio import from_json as trace_from_json
from btverify.trace.jsonio import to_json as trace_json
from btverify.trace.model import NodeRef

REPORT_FORMAT = "btverify-report"
REPORT_VERSION = 2


def _place(location: Location | None) -> dict:
    if location is None:
        return {"file": None, "line": None, "column": None}
    return {"file": location.file, "line": location.line, "column": location.column}


def _node(node: NodeRef) -> dict:
    return {"path": node.path, "id": node.id, "xml": node.xml, **_place(node.location)}


def _note(note: ReportNote) -> dict:
    return {"message": note.message, **_place(note.location)}


def _result(result: PropertyResult) -> dict:
    return {
        "name": result.name, "sentence": result.sentence, "formula": result.formula,
        **_place(result.location), "kind": result.kind,
        "verdict": result.verdict.value, "engine": result.engine,
        "states": result.states, "transitions": result.transitions, "depth": result.depth,
        "seconds": round(result.seconds, 4), "reason": result.reason,
        "sliced": result.sliced, "assumptions": list(result.assumptions),
        "nodes": [_node(n) for n in result.nodes],
        "trace": trace_json(result.trace) if result.trace else None,
        "trace_file": result.trace_file,
        "vacuous": list(result.vacuous),
    }


def _tree(report: Report, cached: bool) -> dict:
    return {
        "tree": report.tree, "spec": report.spec, "main_tree": report.main_tree,
        "exit_code": report.exit_code, "seconds": round(report.seconds, 4),
        "cached": cached,
        "state_variables": report.state_variables, "inputs": report.inputs,
        "havoc": [_node(n) for n in report.havoc], "notes": [_note(n) for n in report.notes],
        "properties": [_result(r) for r in report.results],
        "builtin_checks": [_result(r) for r in report.builtin],
        "tick_mode": report.tick_mode, "run_model": report.run_model,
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


def _failure(failure: TreeFailure) -> dict:
    return {"tree": failure.tree, "message": failure.message, "hint": failure.hint,
            "exit_code": failure.exit_code, **_place(failure.location)}


def to_json(run: RunReport) -> dict:
    return {
        "format": REPORT_FORMAT, "version": REPORT_VERSION, "btverify": __version__,
        "exit_code": run.exit_code, "seconds": round(run.seconds, 4),
        "trees": [_tree(r, r.tree in run.cached) for r in run.reports],
        "failures": [_failure(f) for f in run.failures],
    }


def _location(data: dict) -> Location | None:
    return None if data["file"] is None else Location(data["file"], data["line"],
                                                      data["column"])


def tree_report(data: dict) -> Report:
    """The `Report` of a tree entry `_tree` wrote (what the cache stores)."""
    return Report(
        tree=data["tree"], spec=data["spec"], main_tree=data["main_tree"],
        results=tuple(_property_result(p) for p in data["properties"]),
        builtin=tuple(_property_result(p) for p in data.get("builtin_checks", ())),
        tick_mode=data.get("tick_mode", "tickExactlyOnce"),
        run_model=data.get("run_model", "forever"),
        havoc=tuple(NodeRef(n["path"], n["id"], _location(n), n["xml"]) for n in data["havoc"]),
        notes=tuple(ReportNote(n["message"], _location(n)) for n in data["notes"]),
        state_variables=data["state_variables"], inputs=data["inputs"],
        seconds=data["seconds"])


def _property_result(p: dict) -> PropertyResult:
    return PropertyResult(
        name=p["name"], sentence=p["sentence"], formula=p["formula"],
        location=_location(p), kind=p["kind"], verdict=Verdict(p["verdict"]),
        engine=p["engine"], states=p["states"], transitions=p["transitions"],
        depth=p["depth"], seconds=p["seconds"], reason=p["reason"], sliced=p["sliced"],
        assumptions=tuple(p["assumptions"]),
        nodes=tuple(NodeRef(n["path"], n["id"], _location(n), n["xml"]) for n in p["nodes"]),
        trace=None if p["trace"] is None else trace_from_json(p["trace"], ""),
        trace_file=p["trace_file"], vacuous=tuple(p.get("vacuous", ())))


def tree_json(report: Report) -> dict:
    return _tree(report, False)


def render(run: RunReport, options: RenderOptions = RenderOptions()) -> str:
    return json.dumps(to_json(run), indent=1) + "\n"


def recognises(content: str) -> bool:
    try:
        data = json.loads(content)
    except ValueError:
        return False
    return isinstance(data, dict) and data.get("format") == REPORT_FORMAT


RENDERER = Renderer("json", FORMATS["json"].summary, render,
                    recognises)
