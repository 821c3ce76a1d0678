"""Nodes with children that btverify has no semantics for: havoc controls.

A havoc control may tick any ordered selection of its children (each at most once per
tick), halt them, and return any status; every counterexample through one replays on
the reference executor (`verify` replays each one, and raises if it does not)."""

from __future__ import annotations

from pathlib import Path

import pytest

from btverify.check import Options, verify
from btverify.cli import main
from btverify.compiler import has_semantics
from btverify.trace.replay import replay
from btverify.engines import Verdict
from btverify.errors import InputError
from btverify.lint import lint
from btverify.loader import load
from btverify.spec.load import load as load_spec
from check_helpers import check_files, result, tree_xml, verdicts

DRIVE = """
[world.moving]
type = "bool"
initial = false
[leaves.Drive]
kind = "sync_action"
outcomes = ["SUCCESS"]
on_success = "world.moving = true"
[property.never_moves]
formula = "G !world.moving"
"""


def test_an_unknown_control_ticks_its_children(tmp_path):
    report = check_files(tmp_path, "<ScanSequence><Drive/></ScanSequence>", DRIVE)
    moving = result(report, "never_moves")
    assert moving.verdict is Verdict.VIOLATED
    assert replay(moving.trace).reproduced
    (havoc,) = [n for n in report.havoc if n.id == "ScanSequence"]
    assert havoc.location.line == 3


def test_a_control_declared_in_the_palette_is_havoc_not_refused(tmp_path):
    palette = """  <TreeNodesModel>
    <Control ID="TeamRecovery"><input_port name="number_of_retries"/></Control>
    <Decorator ID="TeamRate"><input_port name="hz"/></Decorator>
  </TreeNodesModel>
"""
    body = """<TeamRecovery number_of_retries="2">
      <TeamRate hz="1.0"><Drive/></TeamRate>
      <Drive name="other"/>
    </TeamRecovery>"""
    report = check_files(tmp_path, body, DRIVE, extra=palette)
    assert result(report, "never_moves").verdict is Verdict.VIOLATED
    assert {n.id for n in report.havoc} == {"TeamRecovery", "TeamRate"}


ORDER = """
[blackboard]
v = { type = "int", range = [0, 8], initial = 0 }
[property.first_then_second]
formula = "G v != 5"
[property.second_then_first]
formula = "G v != 7"
[property.first_twice]
formula = "G v != 4"
[property.second_twice]
formula = "G v != 8"
[property.only_these]
formula = "G (v == 0 || v == 1 || v == 2 || v == 5 || v == 7)"
"""


def test_a_havoc_control_ticks_its_children_in_any_order_each_at_most_once(tmp_path):
    """Each tick starts from v = 0; the first child makes v 3v+1, the second 3v+2, so v
    tells which children ran and in what order."""
    body = """<ReactiveSequence>
      <Script code="v := 0"/>
      <Custom><Script code="v := v * 3 + 1"/><Script code="v := v * 3 + 2"/></Custom>
    </ReactiveSequence>"""
    report = check_files(tmp_path, body, ORDER)
    assert verdicts(report) == {
        "first_then_second": "VIOLATED", "second_then_first": "VIOLATED",
        "first_twice": "HOLDS", "second_twice": "HOLDS", "only_these": "HOLDS",
        "never_throws": "HOLDS", "stays_in_range": "HOLDS"}


HALT = """
[world.halted]
type = "bool"
initial = false
[leaves.Work]
kind = "async_action"
running = [1, "inf"]
outcomes = ["SUCCESS"]
on_halted = "world.halted = true"
[property.never_halted]
formula = "G !world.halted"
[property.halted_only_while_running]
formula = "G (halted(Work) -> ticked(Work) || Y running(Work))"
"""


@pytest.mark.parametrize("tag", ["Control", "Decorator"])
def test_a_havoc_node_may_halt_a_running_child(tmp_path, tag):
    palette = f"  <TreeNodesModel><{tag} ID=\"Custom\"/></TreeNodesModel>\n"
    report = check_files(tmp_path, "<Custom><Work/></Custom>", HALT, extra=palette)
    halted = result(report, "never_halted")
    assert halted.verdict is Verdict.VIOLATED
    assert len(halted.trace.steps) == 1  # ticked, left RUNNING, halted at the end
    assert result(report, "halted_only_while_running").verdict is Verdict.HOLDS


SAFE_BUILTINS = ["Sequence", "Fallback", "ReactiveSequence", "ReactiveFallback",
                 "SequenceWithMemory", "ParallelAll"]
SAMPLE = """
[world.a]
type = "bool"
initial = false
[sensors.ok]
type = "bool"
[leaves.A]
kind = "async_action"
running = [0, 1]
outcomes = ["SUCCESS", "FAILURE"]
on_start = "world.a = true"
on_halted = "world.a = false"
[leaves.B]
kind = "condition"
outcomes = { SUCCESS = "sensor.ok", FAILURE = "!sensor.ok" }
[property.b_needs_a]
formula = "G (ticked(B) -> world.a)"
[property.never_both]
formula = "G !(ticked(A) && ticked(B))"
[property.a_halted]
formula = "G !halted(A)"
[property.b_never]
formula = "G !ticked(B)"
[property.root_never_fails]
formula = "G returned(root) != FAILURE"
[property.halts_only_what_runs]
formula = "G (halted(A) -> ticked(A) || Y running(A))"
[property.starts_set_a]
formula = "G (started(A) -> world.a)"
[property.b_reads_the_sensor]
formula = "G (returned(B) == SUCCESS -> sensor.ok)"
"""


@pytest.mark.parametrize("builtin", SAFE_BUILTINS)
def test_a_havoc_control_over_approximates_builtin_controls(tmp_path, builtin):
    """Whatever holds of the havoc control holds of each builtin control that ticks a
    child at most once per tick: the havoc has every behaviour they have."""
    def body(tag):
        return f'<{tag} name="root"><A/><B/></{tag}>'
    exact = check_files(tmp_path, body(builtin), SAMPLE)
    havoc = check_files(tmp_path, body("Custom"), SAMPLE)
    held = [name for name, verdict in verdicts(havoc).items() if verdict == "HOLDS"]
    assert {"halts_only_what_runs", "b_reads_the_sensor"} <= set(held)
    assert all(verdicts(exact)[name] == "HOLDS" for name in held), (builtin, held)
    assert verdicts(havoc)["b_never"] == verdicts(havoc)["a_halted"] == "VIOLATED"


def test_a_leaf_model_for_a_node_with_children_is_refused(tmp_path):
    spec = DRIVE + '[leaves.Wrapper]\nkind = "sync_action"\noutcomes = ["SUCCESS"]\n'
    with pytest.raises(InputError, match="has children") as raised:
        check_files(tmp_path, "<Wrapper><Drive/></Wrapper>", spec)
    assert raised.value.location.line == 3


def test_the_report_lists_havoc_nodes_with_their_place(tmp_path, capsys):
    tree = tmp_path / "tree.xml"
    tree.write_text(tree_xml("<ScanSequence><Drive/></ScanSequence>"))
    spec = tmp_path / "spec.toml"
    spec.write_text(DRIVE)
    assert main(["check", str(tree), "--spec", str(spec)]) == 1
    out = capsys.readouterr().out
    assert f"ScanSequence::1 [ScanSequence] at {tree}:3:1" in out


def test_lint_says_what_check_does_with_a_node_it_has_no_semantics_for(tmp_path):
    tree = tmp_path / "tree.xml"
    tree.write_text(tree_xml("<ScanSequence><Drive/><Drive/></ScanSequence>"))
    spec = tmp_path / "spec.toml"
    spec.write_text(DRIVE.replace("[leaves.Drive]", "[leaves.Other]"))
    notes = [f for f in lint(load(str(tree)), load_spec(str(spec))) if f.rule == "havoc-node"]
    assert [(f.location.line, f.severity) for f in notes] == [(3, "note")] * 3
    assert "havoc control" in notes[0].message and "2 children" in notes[0].message
    assert "havoc leaf" in notes[1].message


NAV2 = (Path(__file__).resolve().parent / "corpus" / "ros-navigation__navigation2@humble"
        / "nav2_bt_navigator" / "behavior_trees"
        / "navigate_to_pose_w_replanning_and_recovery.xml")


def test_what_runs_below_unknown_controls_is_not_taken_to_be_idle(tmp_path):
    """Nav2's reference tree with its control nodes renamed to IDs no pack knows (as a
    team's own copies of them would be): each is a havoc control, and the recovery
    actions below them (Spin) are reachable."""
    controls = ("RecoveryNode", "PipelineSequence", "RateController", "RoundRobin")
    text = NAV2.read_text()
    for node_id in controls:
        text = text.replace(f"<{node_id}", f"<Team{node_id}").replace(
            f"</{node_id}>", f"</Team{node_id}>")
    tree = tmp_path / "team_nav.xml"
    tree.write_text(text)
    spec = tmp_path / "nav.toml"
    spec.write_text('[blackboard]\ngoal = { type = "enum", values = ["g1"], initial = "g1" }\n'
                    'path = { type = "enum", values = ["p1"] }\n'
                    '[property.never_spins]\nformula = "G !ticked(Spin)"\n')
    report = verify(str(tree), str(spec), Options(builtin_checks=False, engine="explicit"))
    (spins,) = report.results
    assert spins.verdict is Verdict.VIOLATED
    document = load(str(tree))
    assert not any(has_semantics(f"Team{i}", document) for i in controls)
    assert {f"Team{i}" for i in controls} <= {n.id for n in report.havoc}
