"""JUnit XML (`--format junit`), as GitLab and Jenkins read it (validated in the tests
against Jenkins' `junit-10.xsd`, vendored in `schemas/vendor/`).

One `<testsuite>` per tree (named by its path relative to `--base-dir`), one
`<testcase>` per property (`classname` `<tree stem>.<main tree>`, `name` the property):
HOLDS passes; VIOLATED is a `<failure type="VIOLATED">` whose text is the property, its
formula and the counterexample's timeline; UNKNOWN (a limit reached, nothing proved) is
`<skipped type="UNKNOWN">` with the reason, so that test dashboards do not count it as
proved; the run's exit code (3) is what keeps a gate closed on it. A tree that could not
be checked is a suite with one `<testcase name="load">` in `<error type="InputError">`.
"""

from __future__ import annotations

import re
from pathlib import Path

from lxml import etree

from btverify.engines import Verdict
from btverify.report.formats import FORMATS, RenderOptions, Renderer
from btverify.report.model import PropertyResult, Report, RunReport, TreeFailure
from btverify.report.sarif import artifact_uri
from btverify.trace.timeline import describe

SUITES_NAME = "btverify"
_NOT_XML = re.compile("[^\t\n\r\u0020-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]")


def _text(value: str) -> str:
    """`value` with the characters XML 1.0 cannot hold replaced by U+FFFD."""
    return _NOT_XML.sub("\ufffd", value)


def _seconds(value: float) -> str:
    return f"{max(value, 0.0):.3f}"


def _case(suite, report: Report, result: PropertyResult) -> None:
    case = etree.SubElement(suite, "testcase", name=_text(result.name),
                            classname=f"{Path(report.tree).stem}.{report.main_tree}",
                            time=_seconds(result.seconds))
    said = result.sentence or result.formula
    if result.verdict is Verdict.VIOLATED:
        failure = etree.SubElement(case, "failure", type="VIOLATED",
                                   message=_text(f"{result.name} is violated: {said}"))
        body = [f"{result.location}: {result.formula}"]
        if result.trace is not None:
            body.append(describe(result.trace))
        if result.trace_file:
            body.append(f"trace: {result.trace_file}")
        failure.text = _text("\n".join(body))
    elif result.verdict is Verdict.UNKNOWN:
        etree.SubElement(case, "skipped", type="UNKNOWN",
                         message=_text(f"not decided: {result.reason or 'a limit was reached'}"))


def _suite(root, report: Report, base_dir: str) -> None:
    verdicts = [r.verdict for r in report.verdicts]
    suite = etree.SubElement(
        root, "testsuite", name=artifact_uri(report.tree, base_dir),
        tests=str(len(verdicts)), failures=str(verdicts.count(Verdict.VIOLATED)),
        errors="0", skipped=str(verdicts.count(Verdict.UNKNOWN)),
        time=_seconds(report.seconds), file=artifact_uri(report.tree, base_dir))
    properties = etree.SubElement(suite, "properties")
    for name, value in (("spec", artifact_uri(report.spec, base_dir)),
                        ("main_tree", report.main_tree)):
        etree.SubElement(properties, "property", name=name, value=value)
    for result in report.verdicts:
        _case(suite, report, result)


def _failed_suite(root, failure: TreeFailure, base_dir: str) -> None:
    name = artifact_uri(failure.tree, base_dir)
    suite = etree.SubElement(root, "testsuite", name=name, tests="1", failures="0",
                             errors="1", skipped="0", time=_seconds(0), file=name)
    case = etree.SubElement(suite, "testcase", name="load", classname=Path(name).stem)
    error = etree.SubElement(case, "error", type="InputError",
                             message=_text(failure.message))
    error.text = _text(f"{failure.location}: {failure.message}" if failure.location
                       else failure.message)


def render(run: RunReport, options: RenderOptions = RenderOptions()) -> str:
    verdicts = [result.verdict for _, result in run.results]
    root = etree.Element("testsuites", name=SUITES_NAME, tests=str(len(verdicts)
                                                                   + len(run.failures)),
                         failures=str(verdicts.count(Verdict.VIOLATED)),
                         errors=str(len(run.failures)), time=_seconds(run.seconds))
    for report in run.reports:
        _suite(root, report, options.base_dir)
    for failure in run.failures:
        _failed_suite(root, failure, options.base_dir)
    return etree.tostring(root, xml_declaration=True, encoding="UTF-8",
                          pretty_print=True).decode("utf-8")


def recognises(content: str) -> bool:
    head = content[:512]
    return head.startswith("<?xml") and f'<testsuites name="{SUITES_NAME}"' in head


RENDERER = Renderer("junit", FORMATS["junit"].summary, render,
                    recognises)
