"""The report formats on a real run (a violation, a proof, an undecided property):
JSON against the repository's report schema, SARIF against the OASIS 2.1.0 schema,
JUnit against Jenkins' junit-10.xsd; no absolute path in SARIF; each renderer
recognises its own output; the CLI's choices are the registry's."""

from __future__ import annotations

import json
from pathlib import Path

import jsonschema
import pytest
from lxml import etree

from btverify.check import Options, verify
from btverify.cli import build_parser, main
from btverify.lint import RULES, lint
from btverify.lint.formats import render_sarif
from btverify.loader import load
from btverify.report import FORMATS, RenderOptions, renderer
from btverify.report.model import RunReport

ROOT = Path(__file__).resolve().parent.parent
SCHEMAS = ROOT / "schemas"
DATA = Path(__file__).resolve().parent / "data" / "robustness"
TREE, SPEC = DATA / "patrol.xml", DATA / "patrol.toml"


@pytest.fixture(scope="module")
def run(tmp_path_factory) -> RunReport:
    """patrol: keeps_moving VIOLATED, stops_when_blocked HOLDS and the built-in checks
    HOLD, and with a state limit of 2 on a second run (built-in checks left out),
    stops_eventually UNKNOWN."""
    traces = tmp_path_factory.mktemp("traces")
    decided = verify(str(TREE), str(SPEC), Options(
        properties=("keeps_moving", "stops_when_blocked"), trace_dir=str(traces)))
    undecided = verify(str(TREE), str(SPEC), Options(properties=("stops_eventually",),
                                                     max_states=2, builtin_checks=False,
                                                     engine="explicit"))
    return RunReport((decided, undecided))


def rendered(run: RunReport, name: str) -> str:
    return renderer(name).render(run, RenderOptions(base_dir=str(ROOT)))


def strings(value):
    if isinstance(value, dict):
        for key, item in value.items():
            yield key
            yield from strings(item)
    elif isinstance(value, list):
        for item in value:
            yield from strings(item)
    elif isinstance(value, str):
        yield value


def test_json_report_validates_against_its_schema(run):
    schema = json.loads((SCHEMAS / "btverify-report-2.schema.json").read_text())
    jsonschema.Draft202012Validator.check_schema(schema)
    data = json.loads(rendered(run, "json"))
    jsonschema.Draft202012Validator(schema).validate(data)
    verdicts = [p["verdict"] for tree in data["trees"] for p in tree["properties"]]
    assert sorted(verdicts) == ["HOLDS", "UNKNOWN", "VIOLATED"] and data["exit_code"] == 1


def test_json_schema_refuses_a_tampered_report(run):
    schema = json.loads((SCHEMAS / "btverify-report-2.schema.json").read_text())
    data = json.loads(rendered(run, "json"))
    data["trees"][0]["properties"][0]["verdict"] = "BANANA"
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.Draft202012Validator(schema).validate(data)


def sarif_validator():
    schema = json.loads((SCHEMAS / "vendor" / "sarif-schema-2.1.0.json").read_text())
    return jsonschema.Draft4Validator(schema)


def test_check_sarif_validates_and_points_at_nodes(run):
    log = json.loads(rendered(run, "sarif"))
    sarif_validator().validate(log)
    [sarif_run] = log["runs"]
    results = {r["ruleId"]: r for r in sarif_run["results"]}
    assert set(results) == {"patrol/keeps_moving", "patrol/stops_eventually"}
    violated = results["patrol/keeps_moving"]
    assert violated["level"] == "error" and results["patrol/stops_eventually"]["level"] == \
        "warning"
    [location] = violated["locations"]
    physical = location["physicalLocation"]
    assert physical["artifactLocation"] == {"uri": "tests/data/robustness/patrol.xml",
                                            "uriBaseId": "SRCROOT"}
    assert physical["region"]["startLine"] == 5
    flow = violated["codeFlows"][0]["threadFlows"][0]["locations"]
    assert flow and all(step["location"]["physicalLocation"]["artifactLocation"]["uri"]
                        == "tests/data/robustness/patrol.xml" for step in flow)
    assert any("tick 1: Move is RUNNING" == step["location"]["message"]["text"]
               for step in flow)
    assert len(violated["partialFingerprints"]["btverify/v1"]) == 32
    assert "SRCROOT" in sarif_run["originalUriBaseIds"]


def test_sarif_holds_no_absolute_path(run, tmp_path):
    findings = list(lint(load(str(TREE))))
    for text in (rendered(run, "sarif"), render_sarif(findings, [str(TREE)], RULES,
                                                      str(ROOT))):
        log = json.loads(text)
        sarif_validator().validate(log)
        assert not [s for s in strings(log) if s.startswith("/") or str(ROOT) in s
                    or str(tmp_path.parent) in s]


def test_sarif_fingerprints_do_not_depend_on_the_base_dir_spelling(run):
    first = json.loads(renderer("sarif").render(run, RenderOptions(base_dir=str(ROOT))))
    again = json.loads(renderer("sarif").render(run, RenderOptions(
        base_dir=str(ROOT / "tests" / ".."))))
    assert [r["partialFingerprints"] for r in first["runs"][0]["results"]] == \
        [r["partialFingerprints"] for r in again["runs"][0]["results"]]


def test_lint_sarif_through_the_command_line_is_relative_to_base_dir(capsys):
    assert main(["lint", "--format", "sarif", "--base-dir", str(DATA), str(TREE)]) in (0, 1)
    log = json.loads(capsys.readouterr().out)
    sarif_validator().validate(log)
    assert log["runs"][0]["artifacts"] == [{"location": {"uri": "patrol.xml",
                                                         "uriBaseId": "SRCROOT"}}]


def test_junit_validates_against_the_xsd_and_maps_verdicts(run):
    schema = etree.XMLSchema(etree.parse(str(SCHEMAS / "vendor" / "junit-10.xsd")))
    document = etree.fromstring(rendered(run, "junit").encode("utf-8"))
    schema.assertValid(document)
    cases = {case.get("name"): case for case in document.iter("testcase")}
    assert len(cases["stops_when_blocked"]) == 0
    [failure] = cases["keeps_moving"]
    assert failure.tag == "failure" and failure.get("type") == "VIOLATED"
    assert "counterexample to keeps_moving" in failure.text
    [skipped] = cases["stops_eventually"]
    assert skipped.tag == "skipped" and skipped.get("type") == "UNKNOWN"
    assert len(cases["never_throws"]) == 0 and len(cases["stays_in_range"]) == 0
    assert document.get("failures") == "1" and document.get("tests") == "5"


def test_each_format_recognises_only_its_own_output(run):
    outputs = {name: rendered(run, name) for name in FORMATS}
    for name, content in outputs.items():
        assert [other for other in FORMATS
                if renderer(other).recognises(content)] == [name]


def test_the_command_line_offers_the_registered_formats():
    check = build_parser()._subparsers._group_actions[0].choices["check"]
    [action] = [a for a in check._actions if a.dest == "format"]
    assert tuple(action.choices) == tuple(FORMATS) == ("text", "json", "sarif", "junit")


@pytest.mark.parametrize("name", ["sarif", "junit"])
def test_check_writes_sarif_and_junit_through_the_command_line(tmp_path, capsys, name):
    output = tmp_path / f"report.{name}"
    argv = ["check", str(TREE), "--spec", str(SPEC), "--property", "keeps_moving",
            "--format", name, "--output", str(output), "--base-dir", str(ROOT)]
    assert main(argv) == 1
    assert main(argv) == 1
    assert "tests/data/robustness/patrol.xml" in output.read_text(encoding="utf-8")


def test_a_tree_that_could_not_be_checked_validates_in_json_and_junit(run):
    from btverify.document import Location
    from btverify.report.model import TreeFailure
    failed = RunReport(run.reports, (TreeFailure("trees/bad.xml", "unclosed tag",
                                                 Location("trees/bad.xml", 3, 7),
                                                 hint="close it"),))
    schema = json.loads((SCHEMAS / "btverify-report-2.schema.json").read_text())
    data = json.loads(rendered(failed, "json"))
    jsonschema.Draft202012Validator(schema).validate(data)
    assert data["exit_code"] == 2 and data["failures"][0]["line"] == 3
    xsd = etree.XMLSchema(etree.parse(str(SCHEMAS / "vendor" / "junit-10.xsd")))
    document = etree.fromstring(rendered(failed, "junit").encode("utf-8"))
    xsd.assertValid(document)
    [error] = document.iter("error")
    assert error.get("type") == "InputError" and "bad.xml:3:7" in error.text
    assert "hint: close it" in rendered(failed, "text")


def test_a_tree_that_could_not_be_checked_is_a_sarif_result_at_its_place(run):
    from btverify.document import Location
    from btverify.report.model import TreeFailure
    bad = ROOT / "trees" / "bad.xml"
    failed = RunReport(run.reports, (TreeFailure(str(bad), f"unclosed tag in {bad}",
                                                 Location(str(bad), 3, 7)),))
    log = json.loads(rendered(failed, "sarif"))
    sarif_validator().validate(log)
    [result] = [r for r in log["runs"][0]["results"] if r["ruleId"] == "btverify/input-error"]
    assert result["level"] == "error"
    place = result["locations"][0]["physicalLocation"]
    assert place["artifactLocation"]["uri"] == "trees/bad.xml"
    assert place["region"] == {"startLine": 3, "startColumn": 7}
    assert result["message"]["text"] == "unclosed tag in trees/bad.xml"


def test_sarif_messages_quote_command_line_paths_relative_to_the_base_dir(capsys):
    """A path given absolute on the command line, quoted in a finding's message, is
    written relative to --base-dir in the SARIF, as the URIs are."""
    assert main(["lint", "--format", "sarif", "--base-dir", str(ROOT), str(DATA)]) == 2
    log = json.loads(capsys.readouterr().out)
    sarif_validator().validate(log)
    texts = [r["message"]["text"] for r in log["runs"][0]["results"]]
    assert texts and all("tests/data/robustness" in t for t in texts), texts
    assert not [s for s in strings(log) if str(ROOT) in s]


@pytest.mark.parametrize("command", ["check", "lint"])
def test_outside_any_repository_sarif_uris_are_relative_to_the_trees_repository(
        command, tmp_path, monkeypatch, capsys):
    """Run from a folder in no git repository, the default --base-dir is the repository
    holding the tree named, so URIs stay inside it (no `../` out of SRCROOT)."""
    from btverify.report.sarif import repository_root
    monkeypatch.chdir(tmp_path)
    assert not (Path(repository_root()) / ".git").exists()
    argv = [command, str(TREE), "--format", "sarif"]
    if command == "check":
        argv += ["--spec", str(SPEC), "--property", "keeps_moving"]
    main(argv)
    log = json.loads(capsys.readouterr().out)
    sarif_validator().validate(log)
    uris = {a["location"]["uri"] for a in log["runs"][0]["artifacts"]}
    assert "tests/data/robustness/patrol.xml" in uris and not [u for u in uris if ".." in u]
