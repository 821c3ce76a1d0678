"""`btverify check` end to end on small hand-made trees with known verdicts.

tests/data/check/patrol.xml: a ReactiveSequence guarding MoveTo (async, unbounded) with
IsPathClear (a sensor). Its spec, patrol.toml, has a property of each kind: safety that
holds, safety that fails (with its shortest trace), liveness that holds only under the
fairness assumption `move_ends`, and liveness that fails without it (a lasso).
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from btverify.check import Options, verify
from btverify.cli import main
from btverify.trace.jsonio import read_trace
from btverify.engines import Verdict
from btverify.errors import InputError

DATA = Path(__file__).resolve().parent / "data" / "check"
TREE = str(DATA / "patrol.xml")
SPEC = str(DATA / "patrol.toml")


def check(*names: str, **options):
    return verify(TREE, SPEC, Options(properties=names, **options))


def only(report):
    (result,) = report.results
    return result


def test_safety_properties_that_hold():
    report = check("stops_when_blocked", "moves_only_when_clear")
    assert [r.verdict for r in report.results] == [Verdict.HOLDS, Verdict.HOLDS]
    assert {r.kind for r in report.results} == {"safety"}
    assert report.exit_code == 0
    assert all(r.states > 0 for r in report.results)


def test_safety_violation_has_the_shortest_trace():
    result = only(check("keeps_moving"))
    assert result.verdict is Verdict.VIOLATED and result.kind == "safety"
    trace = result.trace
    assert trace.loop_start is None
    # Move starts at tick 1; the earliest it can stop is tick 2 (the path is blocked).
    assert len(trace.steps) == 2
    assert trace.steps[0].state["obs.started.3"] is True
    assert trace.steps[1].state["world.moving"] is False


def test_liveness_holds_only_under_fairness():
    fair = only(check("stops_eventually"))
    assert fair.verdict is Verdict.HOLDS and fair.kind == "liveness"
    assert fair.assumptions == ("move_ends",)
    unfair = only(check("stops_eventually_unfair"))
    assert unfair.verdict is Verdict.VIOLATED and unfair.assumptions == ()
    trace = unfair.trace
    assert trace.loop_start is not None
    loop = trace.steps[trace.loop_start:]
    assert all(step.state["world.moving"] for step in loop)
    assert all(step.state["status.3"] == "RUNNING" for step in loop)


def test_state_limit_gives_unknown_never_holds():
    result = only(check("stops_eventually", max_states=2, engine="explicit"))
    assert result.verdict is Verdict.UNKNOWN
    assert "state limit" in result.reason


def test_exit_codes_and_json_through_the_command_line(tmp_path, capsys):
    base = ["check", TREE, "--spec", SPEC, "--format", "json"]
    assert main(base + ["--property", "stops_when_blocked"]) == 0
    assert json.loads(capsys.readouterr().out)["trees"][0]["properties"][0]["verdict"] == \
        "HOLDS"
    assert main(base + ["--property", "stops_eventually", "--max-states", "2",
                        "--engine", "explicit"]) == 3
    capsys.readouterr()
    traces = tmp_path / "traces"
    assert main(base + ["--property", "keeps_moving", "--trace-dir", str(traces)]) == 1
    data = json.loads(capsys.readouterr().out)
    trace_file = data["trees"][0]["properties"][0]["trace_file"]
    assert read_trace(trace_file).property == "keeps_moving"
    assert main(["replay", trace_file]) == 0
    assert "reproduced" in capsys.readouterr().out
    assert main(["check", TREE, "--spec", SPEC, "--property", "nope"]) == 2


def test_unknown_property_name_suggests_the_closest():
    with pytest.raises(InputError) as info:
        check("keeps_movin")
    assert "did you mean `keeps_moving`" in info.value.hint


def test_unknown_node_in_a_formula_points_at_its_column():
    spec = DATA / "unknown_node.toml"
    with pytest.raises(InputError) as info:
        verify(TREE, str(spec))
    line = spec.read_text().splitlines()[info.value.location.line - 1]
    assert info.value.location.file == str(spec)
    assert line[info.value.location.column - 1:].startswith("Mvoe")


def test_a_status_compared_with_a_non_status_is_bad_input():
    spec = DATA / "bad_value.toml"
    with pytest.raises(InputError) as info:
        verify(TREE, str(spec))
    assert "FINISHED" in spec.read_text().splitlines()[info.value.location.line - 1]
    assert "neither a value this can take (IDLE, RUNNING, SUCCESS, FAILURE" in info.value.message


def test_output_file_of_the_user_is_not_overwritten(tmp_path, capsys):
    mine = tmp_path / "notes.txt"
    mine.write_text("mine\n")
    code = main(["check", TREE, "--spec", SPEC, "--property", "stops_when_blocked",
                 "--output", str(mine)])
    assert code == 2 and mine.read_text() == "mine\n"
    report = tmp_path / "report.txt"
    assert main(["check", TREE, "--spec", SPEC, "--property", "stops_when_blocked",
                 "--output", str(report)]) == 0
    assert main(["check", TREE, "--spec", SPEC, "--property", "stops_when_blocked",
                 "--output", str(report)]) == 0
    assert report.read_text().startswith("btverify check report")


def test_replay_notices_a_trace_the_executor_does_not_follow(tmp_path, capsys):
    traces = tmp_path / "traces"
    assert main(["check", TREE, "--spec", SPEC, "--property", "stops_eventually_unfair",
                 "--trace-dir", str(traces)]) == 1
    capsys.readouterr()
    path = traces / "stops_eventually_unfair.json"
    assert main(["replay", str(path)]) == 0
    data = json.loads(path.read_text())
    data["steps"][0]["state"]["world.moving"] = False
    path.write_text(json.dumps(data))
    assert main(["replay", str(path)]) == 1
    out = capsys.readouterr().out
    assert "NOT reproduced at tick 1" in out and "world.moving" in out


def test_show_prints_the_lasso(tmp_path, capsys):
    traces = tmp_path / "traces"
    main(["check", TREE, "--spec", SPEC, "--property", "stops_eventually_unfair",
          "--trace-dir", str(traces)])
    capsys.readouterr()
    assert main(["show", str(traces / "stops_eventually_unfair.json")]) == 0
    out = capsys.readouterr().out
    assert "a lasso" in out and "repeat forever" in out and "status of Move" in out


def test_a_counterexample_that_does_not_replay_is_an_internal_error(monkeypatch):
    import btverify.check as check_module
    from btverify.trace.replay import ReplayOutcome
    from btverify.errors import InternalError

    monkeypatch.setattr(check_module, "replay",
                        lambda *args: ReplayOutcome(False, 2, "status.3 differs"))
    with pytest.raises(InternalError, match="does not replay"):
        check("keeps_moving")
    assert main(["check", TREE, "--spec", SPEC, "--property", "keeps_moving"]) == 4


def test_a_missing_node_in_the_nodes_list_is_a_note():
    report = check("names_a_removed_node")
    assert only(report).verdict is Verdict.HOLDS
    assert [n.id for n in only(report).nodes] == ["MoveTo"]
    assert any('no node is called "Dock"' in note.message for note in report.notes)
