"""SARIF 2.1.0, the one module `check` and `lint` share (`--format sarif`).

`sarif_log(driver_rules, results, artifacts, base_dir)` builds the log: every artifact
URI is relative to `base_dir` (`uriBaseId` SRCROOT, declared in `originalUriBaseIds`
without its machine path), never absolute; each result has its rule's index, its
locations (the XML nodes), optionally a code flow (the steps of a counterexample, each
pointing at a node) and `partialFingerprints` that do not change when unrelated lines
move. The output validates against the OASIS SARIF 2.1.0 JSON schema
(`schemas/vendor/sarif-schema-2.1.0.json`, tested) and is what GitHub code scanning
reads.

The `check` renderer: one rule per property (`ruleId` `<spec stem>/<property>`), a
result for each violated (level error) or undecided (level warning) property, located at
the property's nodes (else at the property in the spec), with the counterexample as a
code flow: per tick, each node whose status is not IDLE or changed, at its XML element;
a tree that could not be checked is a result of rule `btverify/input-error` at the
input error's place. Message texts and fingerprints write the absolute spellings of
`base_dir` relative to it (a message may quote a path given on the command line).
"""

from __future__ import annotations

import hashlib
import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Sequence

from btverify import __version__
from btverify.document import Location
from btverify.engines import Verdict
from btverify.report.formats import FORMATS, RenderOptions, Renderer
from btverify.report.model import PropertyResult, Report, RunReport, TreeFailure
from btverify.trace.model import Trace
from btverify.compiler.variables import NodeStatus

SARIF_SCHEMA = "https://json.schemastore.org/sarif-2.1.0.json"
BASE_ID = "SRCROOT"


@dataclass(frozen=True)
class SarifRule:
    id: str
    summary: str
    level: str
    description: str = ""


@dataclass(frozen=True)
class FlowStep:
    location: Location
    message: str


@dataclass(frozen=True)
class SarifResult:
    """`fingerprint`: the parts identifying the result across runs (not line numbers)."""

    rule: str
    level: str
    message: str
    locations: tuple[Location, ...]
    fingerprint: tuple[str, ...]
    related: tuple[FlowStep, ...] = ()
    flow: tuple[FlowStep, ...] = ()


def repository_root(start: str = ".") -> str:
    """The nearest directory at or above `start` holding `.git`, else `start`."""
    here = Path(start).resolve()
    for folder in (here, *here.parents):
        if (folder / ".git").exists():
            return str(folder)
    return str(here)


def default_base_dir(paths: Sequence[str] = ()) -> str:
    """The default `--base-dir`: the repository holding the working directory; outside
    any, the one holding the first of `paths` (the trees named), else the working
    directory."""
    here = repository_root()
    if (Path(here) / ".git").exists() or not paths:
        return here
    return repository_root(os.path.dirname(os.path.abspath(paths[0])))


def artifact_uri(path: str, base_dir: str) -> str:
    """`path` relative to `base_dir`, with forward slashes."""
    relative = os.path.relpath(os.path.abspath(path), os.path.abspath(base_dir))
    return Path(relative).as_posix()


def _physical(location: Location, base_dir: str) -> dict:
    return {"physicalLocation": {
        "artifactLocation": {"uri": artifact_uri(location.file, base_dir),
                             "uriBaseId": BASE_ID},
        "region": {"startLine": max(location.line, 1),
                   "startColumn": max(location.column, 1)}}}


def relative_text(text: str, base_dir: str) -> str:
    """`text` (a message, which may quote a path given on the command line) with the
    absolute spellings of `base_dir` written relative to it."""
    for spelling in dict.fromkeys((os.path.abspath(base_dir), os.path.realpath(base_dir))):
        text = text.replace(spelling + os.sep, "")
    return text


def _step(step: FlowStep, base_dir: str) -> dict:
    return {**_physical(step.location, base_dir),
            "message": {"text": relative_text(step.message, base_dir)}}


def _fingerprint(parts: Sequence[str]) -> str:
    return hashlib.sha256("\0".join(parts).encode("utf-8")).hexdigest()[:32]


def _result(result: SarifResult, index: int, base_dir: str) -> dict:
    entry = {
        "ruleId": result.rule, "ruleIndex": index, "level": result.level,
        "message": {"text": relative_text(result.message, base_dir)},
        "locations": [_physical(loc, base_dir) for loc in result.locations],
        "partialFingerprints": {"btverify/v1": _fingerprint(
            [relative_text(part, base_dir) for part in result.fingerprint])},
    }
    if result.related:
        entry["relatedLocations"] = [{"id": k, **_step(s, base_dir)}
                                     for k, s in enumerate(result.related)]
    if result.flow:
        entry["codeFlows"] = [{"threadFlows": [{"locations": [
            {"location": _step(step, base_dir), "executionOrder": k}
            for k, step in enumerate(result.flow)]}]}]
    return entry


def _descriptor(rule: SarifRule) -> dict:
    entry = {"id": rule.id, "name": rule.id.replace("/", "_"),
             "shortDescription": {"text": rule.summary},
             "defaultConfiguration": {"level": rule.level}}
    if rule.description:
        entry["fullDescription"] = {"text": rule.description}
    return entry


def sarif_log(rules: Iterable[SarifRule], results: Sequence[SarifResult],
              artifacts: Sequence[str], base_dir: str) -> dict:
    """The SARIF log of one run of btverify."""
    descriptors = list({rule.id: rule for rule in rules}.values())
    index = {rule.id: k for k, rule in enumerate(descriptors)}
    return {
        "$schema": SARIF_SCHEMA,
        "version": "2.1.0",
        "runs": [{
            "tool": {"driver": {"name": "btverify", "version": __version__,
                                "rules": [_descriptor(rule) for rule in descriptors]}},
            "originalUriBaseIds": {BASE_ID: {"description": {
                "text": "the directory given as --base-dir (default: the repository root)"}}},
            "artifacts": [{"location": {"uri": artifact_uri(path, base_dir),
                                        "uriBaseId": BASE_ID}}
                          for path in dict.fromkeys(artifacts)],
            "results": [_result(r, index[r.rule], base_dir) for r in results],
        }],
    }


def dumps(log: dict) -> str:
    return json.dumps(log, indent=2) + "\n"


# -- check -----------------------------------------------------------------------------


def rule_id(report: Report, result: PropertyResult) -> str:
    return f"{Path(report.spec).stem}/{result.name}"


def _rule(report: Report, result: PropertyResult) -> SarifRule:
    return SarifRule(rule_id(report, result), result.sentence or result.name, "error",
                     f"{result.kind} property `{result.formula}`")


def _message(result: PropertyResult) -> str:
    said = f"{result.name}: {result.sentence or result.formula}"
    if result.verdict is Verdict.UNKNOWN:
        return f"{said} — not decided: {result.reason or 'a limit was reached'}"
    trace = result.trace
    shape = ("" if trace is None else
             f"; counterexample of {len(trace.steps)} ticks"
             + (", then a loop repeated forever" if trace.is_lasso else ""))
    return f"{said} — VIOLATED{shape}"


def code_flow(trace: Trace) -> tuple[FlowStep, ...]:
    """Per tick, each node whose status is not IDLE or changed, at its XML element."""
    steps = []
    instances = {NodeStatus(instance.uid).name: instance for instance in trace.instances}
    before = dict(trace.initial)
    for step in trace.steps:
        for name, status in step.state.items():
            instance = instances.get(name)
            if instance is None or (status == "IDLE" and before.get(name) == "IDLE"):
                continue
            steps.append(FlowStep(instance.location,
                                  f"tick {step.tick}: {instance.path} is {status}"))
        before = dict(step.state)
    return tuple(steps)


def check_results(report: Report, base_dir: str) -> list[SarifResult]:
    results = []
    for result in report.verdicts:
        if result.verdict is Verdict.HOLDS:
            continue
        nodes = tuple(node.location for node in result.nodes) or (result.location,)
        results.append(SarifResult(
            rule=rule_id(report, result),
            level="error" if result.verdict is Verdict.VIOLATED else "warning",
            message=_message(result), locations=nodes,
            fingerprint=(rule_id(report, result), artifact_uri(report.tree, base_dir),
                         report.main_tree, result.verdict.value),
            related=(FlowStep(result.location, f"the property {result.name}"),),
            flow=code_flow(result.trace) if result.trace else ()))
    return results


INPUT_RULE = SarifRule("btverify/input-error", "a tree btverify could not check", "error",
                       "the tree, its spec or a file they use is bad input (exit 2)")


def failure_result(failure: TreeFailure) -> SarifResult:
    """A tree of the run that could not be checked: an error at the input error's place
    (else at the tree)."""
    message = failure.message + (f" (hint: {failure.hint})" if failure.hint else "")
    return SarifResult(rule=INPUT_RULE.id, level="error", message=message,
                       locations=(failure.location or Location(failure.tree, 1, 1),),
                       fingerprint=(INPUT_RULE.id, failure.tree, failure.message))


def render(run: RunReport, options: RenderOptions = RenderOptions()) -> str:
    rules = [_rule(report, result) for report, result in run.results]
    results = [r for report in run.reports for r in check_results(report, options.base_dir)]
    if run.failures:
        rules.append(INPUT_RULE)
        results += [failure_result(failure) for failure in run.failures]
    artifacts = [path for report in run.reports for path in (report.tree, report.spec)]
    artifacts += [failure.tree for failure in run.failures]
    return dumps(sarif_log(rules, results, artifacts, options.base_dir))


def recognises(content: str) -> bool:
    try:
        data = json.loads(content)
    except ValueError:
        return False
    if not isinstance(data, dict) or data.get("version") != "2.1.0":
        return False
    runs = data.get("runs")
    return (isinstance(runs, list) and len(runs) == 1 and isinstance(runs[0], dict)
            and runs[0].get("tool", {}).get("driver", {}).get("name") == "btverify")


RENDERER = Renderer("sarif", FORMATS["sarif"].summary, render, recognises)
