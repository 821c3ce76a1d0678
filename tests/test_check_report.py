"""Counterexample traces and reports without a model checker: hand-made results."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from btverify.cli import main
from btverify.trace.files import write_trace
from btverify.trace.jsonio import read_trace
from btverify.trace.model import NodeRef, SourceFile, Trace, TraceStep, Variable, sha256
from btverify.trace.timeline import timeline
from btverify.document import Location
from btverify.engines import Verdict
from btverify.errors import InputError
from btverify.report import FORMATS, is_previous_report, renderer, write
from btverify.report.model import PropertyResult, Report, RunReport


def lasso_trace(folder: str = "") -> Trace:
    """A hand-made lasso on `folder`/t.xml (as `read_trace` gives it back: paths
    resolved against the trace file)."""
    tree, spec = f"{folder}t.xml", f"{folder}s.toml"
    steps = tuple(TraceStep(i + 1, {"in.go": outcome}, state) for i, (outcome, state) in
                  enumerate([("RUNNING", {"status.2": "RUNNING", "world.moving": True,
                                          "ticked.2": True}),
                             ("RUNNING", {"status.2": "RUNNING", "world.moving": True,
                                          "ticked.2": True}),
                             ("FAILURE", {"status.2": "IDLE", "world.moving": False,
                                          "ticked.2": False})]))
    return Trace(
        property="docks", formula="G F world.docked", tree=tree, spec=spec,
        main_tree="Main", kind="liveness",
        initial={"status.2": "IDLE", "world.moving": False, "ticked.2": False},
        steps=steps,
        variables=(Variable("world.moving", "moving", "world"),
                   Variable("status.2", "status of Main/Go", "status"),
                   Variable("ticked.2", "ticked Main/Go", "event"),
                   Variable("in.go", "outcome of Main/Go", "input")),
        nodes=(NodeRef("Main/Go", "GoTo", Location(tree, 4, 7), '<GoTo name="Go"/>'),),
        loop_start=1,
        replay={"choices": [{"sensors": {}, "outcomes": {"2": [o]}, "writes": {}}
                            for o in ("RUNNING", "RUNNING", "FAILURE")], "havoc": []},
        sources=(SourceFile("tree", tree, b"<root/>", sha256(b"<root/>")),
                 SourceFile("spec", spec, b"\xff", sha256(b"\xff"))))


def test_timeline_prints_changes_marks_events_and_the_loop():
    lines = timeline(lasso_trace()).splitlines()
    assert lines[0].split() == ["tick", "1", "↻2", "3"]

    def row(label: str) -> list[str]:
        [line] = [line for line in lines if line.startswith(label + " ")]
        return line[len(label):].split()

    assert lines[1].startswith("input: outcome of Main/Go")
    assert row("input: outcome of Main/Go") == ["RUNNING", "RUNNING", "FAILURE"]
    assert row("status: status of Main/Go") == ["RUNNING", ".", "IDLE"]
    assert row("world: moving") == ["true", ".", "false"]
    assert row("event: ticked Main/Go") == ["*", "*"]
    assert "repeat forever" in lines[-1] and "after tick 3 comes tick 2" in lines[-1]


def test_trace_json_round_trip_with_paths_relative_to_the_trace(tmp_path):
    folder = str(tmp_path / "trees") + "/"
    path = tmp_path / "traces" / "docks.json"
    path.parent.mkdir()
    write_trace(lasso_trace(folder), str(path))
    data = json.loads(path.read_text())
    assert data["tree"] == "../trees/t.xml" and data["nodes"][0]["file"] == "../trees/t.xml"
    assert [s.get("text", s.get("base64")) for s in data["sources"]] == ["<root/>", "/w=="]
    assert read_trace(str(path)) == lasso_trace(folder)


def test_a_file_that_is_not_a_trace_is_bad_input(tmp_path):
    path = tmp_path / "other.json"
    path.write_text('{"format": "something-else"}')
    with pytest.raises(InputError, match="not a btverify trace"):
        read_trace(str(path))
    path.write_text('{"format": "btverify-trace", "version": 2}')
    with pytest.raises(InputError, match="malformed trace"):
        read_trace(str(path))
    assert main(["show", str(path)]) == 2


def test_show_prints_the_timeline(tmp_path, capsys):
    data = Path(__file__).resolve().parent / "data" / "robustness"
    assert main(["check", str(data / "patrol.xml"), "--spec", str(data / "patrol.toml"),
                 "--property", "keeps_moving", "--trace-dir", str(tmp_path)]) == 1
    capsys.readouterr()
    assert main(["show", str(tmp_path / "keeps_moving.json")]) == 0
    out = capsys.readouterr().out
    assert "property keeps_moving: G (started(Move) -> G[<=2] world.moving)" in out
    assert re.search(rf"{re.escape(str(data))}/patrol.xml:\d+:\d+: <\w+ name=\"Move\"", out), out


def test_show_refuses_a_trace_whose_recorded_tree_does_not_load(tmp_path, capsys):
    path = tmp_path / "docks.json"
    write_trace(lasso_trace(str(tmp_path) + "/"), str(path))
    assert main(["show", str(path)]) == 2


def result(name: str, verdict: Verdict, trace: Trace | None = None) -> PropertyResult:
    return PropertyResult(name=name, sentence="", formula="G p",
                          location=Location("s.toml", 3, 11), kind="safety",
                          verdict=verdict, engine="explicit", trace=trace)


@pytest.mark.parametrize("verdicts,code", [
    ((Verdict.HOLDS, Verdict.HOLDS), 0),
    ((Verdict.HOLDS, Verdict.UNKNOWN), 3),
    ((Verdict.UNKNOWN, Verdict.VIOLATED), 1),
    ((), 0),
])
def test_exit_codes(verdicts, code):
    report = Report("t.xml", "s.toml", "Main",
                    tuple(result(f"p{i}", v) for i, v in enumerate(verdicts)))
    assert report.exit_code == code


def test_renderings_carry_verdicts_and_traces():
    report = Report("t.xml", "s.toml", "Main",
                    (result("ok", Verdict.HOLDS),
                     result("docks", Verdict.VIOLATED, lasso_trace())))
    text = renderer("text").render(RunReport((report,)))
    assert "HOLDS     ok" in text and "VIOLATED  docks" in text
    assert "counterexample to docks (a lasso" in text
    data = json.loads(renderer("json").render(RunReport((report,))))
    assert data["exit_code"] == 1
    [tree] = data["trees"]
    assert [p["verdict"] for p in tree["properties"]] == ["HOLDS", "VIOLATED"]
    assert tree["properties"][1]["trace"]["loop_start"] == 1


def test_output_never_overwrites_a_users_file(tmp_path):
    report = Report("t.xml", "s.toml", "Main", (result("ok", Verdict.HOLDS),))
    target = tmp_path / "out.txt"
    target.write_text("my notes\n")
    run = RunReport((report,))
    with pytest.raises(InputError, match="not overwriting"):
        write(renderer("text").render(run), str(target))
    assert target.read_text() == "my notes\n"
    for fmt in FORMATS:
        previous = tmp_path / f"previous.{fmt}"
        write(renderer(fmt).render(run), str(previous))
        assert is_previous_report(str(previous))
        write(renderer(fmt).render(run), str(previous))
