"""The built-in checks: the tree never throws, every value stays in its spec range.

Each tree is also run on the real engine (behaviortreepy), which witnesses the throw or
the value beyond the range at the tick the counterexample ends with."""

from __future__ import annotations

import dataclasses
import json
import pathlib
import shutil

from lxml import etree

from btverify.check import Options, verify
from btverify.cli import main
from btverify.trace.build import source_line
from btverify.trace.jsonio import read_trace
from btverify.trace.replay import replay
from btverify.engines import Verdict
from btverify.errors import InputError
from btcpp_oracle import run_btcpp
from check_helpers import check_files, result, tree_xml, verdicts

import pytest

COUNTER = """
[blackboard]
x = { type = "int", range = [0, 2], initial = 0 }
[leaves.Act]
kind = "sync_action"
outcomes = ["SUCCESS"]
[property.bounded]
formula = "G (x <= 2)"
"""
COUNTER_TREE = """
    <Sequence>
      <Script code="x := x + 1"/>
      <Act/>
    </Sequence>"""
ACT = {"Act": {"kind": "sync_action", "returns": "SUCCESS"}}


def test_leaving_a_spec_range_is_a_violation_at_the_tick_the_engine_leaves_it(tmp_path):
    report = check_files(tmp_path, COUNTER_TREE, COUNTER)
    ranges = result(report, "stays_in_range")
    assert ranges.verdict is Verdict.VIOLATED
    assert len(ranges.trace.steps) == 3
    assert ranges.location.line == 5 and "x leaves its range 0..2" in ranges.formula
    real = run_btcpp(tree_xml(COUNTER_TREE), ACT, 3, blackboard={"x": 0})
    assert [step.blackboard["x"] for step in real.steps] == [1, 2, 3]
    assert report.exit_code == 1


def test_a_holds_never_rests_on_a_run_cut_at_a_range_limit(tmp_path):
    report = check_files(tmp_path, COUNTER_TREE, COUNTER)
    bounded = result(report, "bounded")
    assert bounded.verdict is Verdict.UNKNOWN and "x leaves its range" in bounded.reason
    quiet = check_files(tmp_path, COUNTER_TREE, COUNTER, builtin_checks=False)
    assert verdicts(quiet) == {"bounded": "UNKNOWN"}


def test_a_wide_enough_range_lets_the_property_be_decided(tmp_path):
    wide = COUNTER.replace("range = [0, 2]", "range = [0, 9]").replace("x <= 2", "x <= 9")
    body = COUNTER_TREE.replace("<Act/>", "<Act/><Script code=\"x := 0\"/>")
    report = check_files(tmp_path, body, wide)
    assert verdicts(report) == {"bounded": "HOLDS", "never_throws": "HOLDS",
                                "stays_in_range": "HOLDS"}


SKIPPED_CONDITION = """
    <Sequence>
      <Script code="x := x + 1"/>
      <IfThenElse>
        <Script code="y := 1" _skipIf="x == 2"/>
        <Act/>
        <Act/>
      </IfThenElse>
    </Sequence>"""
SKIPPED_SPEC = """
[blackboard]
x = { type = "int", range = [0, 5], initial = 0 }
y = { type = "int", range = [0, 1], initial = 0 }
[leaves.Act]
kind = "sync_action"
outcomes = ["SUCCESS"]
[property.below_three]
formula = "G (x < 3)"
"""


def test_an_if_then_else_whose_condition_is_skipped_throws(tmp_path):
    report = check_files(tmp_path, SKIPPED_CONDITION, SKIPPED_SPEC)
    throws = result(report, "never_throws")
    assert throws.verdict is Verdict.VIOLATED
    assert "IfThenElseNode" in throws.formula and throws.location.line == 6
    assert len(throws.trace.steps) == 2
    assert replay(throws.trace).reproduced
    real = run_btcpp(tree_xml(SKIPPED_CONDITION), ACT, 4, blackboard={"x": 0, "y": 0})
    assert [step.error is not None for step in real.steps] == [False, True]
    assert "IfThenElseNode" in real.steps[-1].error


def test_a_run_that_throws_ends_there(tmp_path):
    """x would reach 3 at tick 3, had the throw at tick 2 not ended the run."""
    report = check_files(tmp_path, SKIPPED_CONDITION, SKIPPED_SPEC)
    assert result(report, "below_three").verdict is Verdict.HOLDS
    assert result(report, "stays_in_range").verdict is Verdict.HOLDS


def test_a_throw_trace_replays_from_its_file_and_a_wrong_ending_does_not(tmp_path, capsys):
    tree = tmp_path / "tree.xml"
    tree.write_text(tree_xml(SKIPPED_CONDITION))
    spec = tmp_path / "spec.toml"
    spec.write_text(SKIPPED_SPEC)
    traces = tmp_path / "traces"
    assert main(["check", str(tree), "--spec", str(spec), "--trace-dir", str(traces)]) == 1
    out = capsys.readouterr().out
    assert "tick 2 raises: Something unexpected happened in IfThenElseNode" in out
    assert main(["replay", str(traces / "never_throws.json")]) == 0
    trace = read_trace(str(traces / "never_throws.json"))
    early = type(trace)(**{**trace.__dict__, "steps": trace.steps[:1],
                           "replay": {**trace.replay,
                                      "choices": trace.replay["choices"][:1]}})
    assert not replay(early).reproduced


def test_the_built_in_checks_can_be_left_out(tmp_path, capsys):
    tree = tmp_path / "tree.xml"
    tree.write_text(tree_xml(SKIPPED_CONDITION))
    spec = tmp_path / "spec.toml"
    spec.write_text(SKIPPED_SPEC)
    assert main(["check", str(tree), "--spec", str(spec), "--no-builtin-checks"]) == 0
    assert "never_throws" not in capsys.readouterr().out


def test_a_property_named_like_a_built_in_check_is_refused(tmp_path):
    spec = SKIPPED_SPEC + '[property.never_throws]\nformula = "G true"\n'
    with pytest.raises(InputError, match="built-in check") as raised:
        check_files(tmp_path, SKIPPED_CONDITION, spec)
    assert "--no-builtin-checks" in raised.value.hint


def test_reading_a_missing_entry_throws_at_the_script(tmp_path):
    body = """
    <Sequence>
      <Act/>
      <Script code="x := y + 1"/>
    </Sequence>"""
    spec = """
[blackboard]
x = { type = "int", range = [0, 5], initial = 0 }
y = { type = "int", range = [0, 5] }
[leaves.Act]
kind = "sync_action"
outcomes = ["SUCCESS"]
"""
    report = check_files(tmp_path, body, spec)
    throws = result(report, "never_throws")
    assert throws.verdict is Verdict.VIOLATED and throws.location.line == 6
    real = run_btcpp(tree_xml(body), ACT, 1, blackboard={"x": 0})
    assert real.steps[0].error is not None


def test_the_report_says_which_tick_loop_was_verified(tmp_path, capsys):
    report = check_files(tmp_path, COUNTER_TREE, COUNTER)
    assert report.tick_mode == "tickExactlyOnce"
    tree = tmp_path / "tree.xml"
    assert main(["check", str(tree), "--spec", str(tmp_path / "spec.toml"),
                 "--format", "json"]) == 1
    (data,) = json.loads(capsys.readouterr().out)["trees"]
    assert data["tick_mode"] == "tickExactlyOnce"
    assert [c["name"] for c in data["builtin_checks"]] == ["never_throws", "stays_in_range"]
    assert [p["name"] for p in data["properties"]] == ["bounded"]


def test_a_range_ending_replays_only_where_the_executor_leaves_the_range(tmp_path):
    report = check_files(tmp_path, COUNTER_TREE, COUNTER)
    trace = result(report, "stays_in_range").trace
    assert trace.replay["ends_with"]["range"] == [0, 2]
    assert replay(trace).reproduced
    ending = {**trace.replay["ends_with"], "range": [0, 3]}
    widened = dataclasses.replace(trace, replay={**trace.replay, "ends_with": ending})
    outcome = replay(widened)
    assert not outcome.reproduced and "inside it" in outcome.difference


@pytest.mark.parametrize("mode,call", [("once", "tickOnce()"),
                                       ("while-running", "tickWhileRunning()")])
def test_a_tick_loop_other_than_tick_exactly_once_is_refused(tmp_path, capsys, mode, call):
    tree = tmp_path / "tree.xml"
    tree.write_text(tree_xml(COUNTER_TREE))
    spec = tmp_path / "spec.toml"
    spec.write_text(COUNTER)
    assert main(["check", str(tree), "--spec", str(spec), "--tick-mode", mode]) == 2
    err = capsys.readouterr().err
    assert f"{call} is not verified" in err and "--tick-mode exactly-once" in err


def test_a_liveness_property_is_not_proved_on_runs_that_throw(tmp_path):
    """Every run throws at tick 2: there is no infinite run for `G F` to speak of."""
    spec = SKIPPED_SPEC + '[property.live]\nformula = "G F x == 5"\n'
    report = check_files(tmp_path, SKIPPED_CONDITION, spec)
    live = result(report, "live")
    assert live.verdict is Verdict.UNKNOWN and "never_throws" in live.reason
    quiet = check_files(tmp_path, SKIPPED_CONDITION, spec, builtin_checks=False)
    assert result(quiet, "live").verdict is Verdict.HOLDS


THROW_THEN_SET = """
    <Sequence>
      <Fallback>
        <ScriptCondition code="y == 1"/>
        <Act/>
      </Fallback>
      <Script code="y := 1"/>
      <Act name="Finish"/>
    </Sequence>"""
THROW_THEN_SET_SPEC = """
[blackboard]
y = { type = "int", range = [0, 2] }
[leaves.Act]
kind = "sync_action"
outcomes = ["SUCCESS"]
[property.after_y]
formula = "G ((Y y == 1) -> started(Finish))"
"""


@pytest.mark.parametrize("engine", ["explicit", "smt"])
def test_no_run_goes_on_past_a_throw_in_a_slice_that_does_not_read_the_error(tmp_path,
                                                                             engine):
    """Tick 1 throws at the condition (y has no value); the values the abstraction
    computes for that tick set y. The vacuity probe `G !(Y y == 1)` reads no error
    variable, yet its slice must stop where the run does: its trigger never happens."""
    report = check_files(tmp_path, THROW_THEN_SET, THROW_THEN_SET_SPEC, engine=engine)
    after_y = result(report, "after_y")
    assert after_y.verdict is Verdict.HOLDS
    assert any("trigger `Y y == 1` never happens" in r for r in after_y.vacuous)
    throws = result(report, "never_throws")
    assert throws.verdict is Verdict.VIOLATED and len(throws.trace.steps) == 1
    assert replay(throws.trace).reproduced


ROOT = pathlib.Path(__file__).resolve().parent.parent


def _check_before_set(tmp_path) -> pathlib.Path:
    """The look-for-user tree with the user compared before the recogniser sets it (the
    two children of DeliverIfRightUser swapped)."""
    document = etree.parse(str(ROOT / "trees" / "look_for_user.xml"))
    (deliver,) = document.xpath("//Sequence[@name='DeliverIfRightUser']")
    recognise, compare = [child for child in deliver if isinstance(child.tag, str)]
    recognise.addprevious(compare)
    shutil.copytree(ROOT / "trees" / "subtrees", tmp_path / "subtrees")
    tree = tmp_path / "look_for_user.xml"
    document.write(str(tree))
    return tree


def test_comparing_the_user_before_it_is_recognised_throws_and_the_throw_replays(tmp_path):
    report = verify(str(_check_before_set(tmp_path)),
                    str(ROOT / "properties" / "look_for_user.toml"),
                    Options(engine="explicit", properties=("target_gets_reminder",)))
    throws = result(report, "never_throws")
    assert throws.verdict is Verdict.VIOLATED
    assert "username == name" in source_line(throws.location)
    assert replay(throws.trace).reproduced
    reminder = result(report, "target_gets_reminder")
    assert reminder.verdict is Verdict.HOLDS
    assert any("never happens" in reason for reason in reminder.vacuous)
