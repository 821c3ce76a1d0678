"""Golden outputs of lint for `tests/data/lint/mixed.xml`, and the SARIF 2.1.0 shape."""

import json
from pathlib import Path

import pytest

from btverify.lint import RULES, lint
from btverify.lint.formats import render_json, render_sarif, render_text
from btverify.loader import load

DATA = Path(__file__).parent / "data" / "lint"


@pytest.fixture
def findings(monkeypatch):
    monkeypatch.chdir(DATA)
    return list(lint(load("mixed.xml")))


def test_text_golden(findings):
    assert render_text(findings, ["mixed.xml"]) == (DATA / "mixed.txt").read_text()


def test_json_golden(findings):
    assert json.loads(render_json(findings, ["mixed.xml"])) == \
        json.loads((DATA / "mixed.json").read_text())


def test_sarif_golden(findings):
    def without_version(text):
        log = json.loads(text)
        log["runs"][0]["tool"]["driver"].pop("version")
        return log
    assert without_version(render_sarif(findings, ["mixed.xml"], RULES, str(DATA))) == \
        without_version((DATA / "mixed.sarif").read_text())


def test_text_lines_follow_the_compiler_convention(findings):
    first = render_text(findings, ["mixed.xml"]).splitlines()[0]
    place, severity, rest = first.split(": ", 2)
    assert place == "mixed.xml:6:9" and severity == "warning"
    assert rest.endswith("[unknown-node]")


def test_sarif_results_point_at_rules_and_places(findings):
    log = json.loads(render_sarif(findings, ["mixed.xml"], RULES, str(DATA)))
    assert log["version"] == "2.1.0"
    run = log["runs"][0]
    rule_ids = [rule["id"] for rule in run["tool"]["driver"]["rules"]]
    assert len(run["results"]) == len(findings)
    for result, finding in zip(run["results"], findings):
        assert result["ruleId"] == finding.rule
        assert rule_ids[result["ruleIndex"]] == finding.rule
        assert result["level"] == finding.severity
        region = result["locations"][0]["physicalLocation"]["region"]
        assert (region["startLine"], region["startColumn"]) == \
            (finding.location.line, finding.location.column)


def test_json_summary_counts(findings):
    summary = json.loads(render_json(findings, ["mixed.xml"]))["summary"]
    assert summary == {"errors": 2, "warnings": 3, "notes": 1}
