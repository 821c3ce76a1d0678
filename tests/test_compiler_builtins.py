"""Builtin node kinds in the compiled system, each on a small tree: what the system
says, and that the executor agrees tick by tick (`test_ts_vs_executor.run_case`).
Named after the behaviour each test pins down; several were disagreements once."""

from __future__ import annotations

import pytest

from btverify.compiler import compile_tree
from btverify.errors import InputError
from btverify.spec.model import Duration, LeafModel, Outcome, Source
from test_compiler_entries import returned, run, tree_of
from ts_strategies import HERE, environment


def test_loop_int_pops_its_static_queue_into_value(tmp_path):
    comp, states, endings = run(tmp_path, """
    <LoopInt queue="1;2" value="{i1}">
      <ScriptCondition name="check" code="i1 &gt; 0"/>
    </LoopInt>""", ticks=3)
    assert [s["bb.i1"] for s in states[:2]] == [1, 2]
    assert [returned(comp, s) for s in states] == ["RUNNING", "RUNNING", "SUCCESS"]
    assert returned(comp, states[2], "check") == "NONE"
    assert endings == {"end"}


def test_loop_starts_its_queue_again_from_idle(tmp_path):
    comp, states, endings = run(tmp_path, """
    <LoopString queue="a;b" value="{s1}" if_empty="FAILURE">
      <AlwaysSuccess/>
    </LoopString>""", ticks=4)
    assert [returned(comp, s) for s in states] == ["RUNNING", "RUNNING", "FAILURE", "RUNNING"]
    assert [s["bb.s1"] for s in states] == ["a", "b", "b", "a"]
    assert endings == {"end"}


def test_loop_stops_at_the_first_child_failure(tmp_path):
    comp, states, endings = run(tmp_path, """
    <LoopBool queue="true;false;true" value="{b0}">
      <ScriptCondition code="b0"/>
    </LoopBool>""", ticks=3)
    assert [returned(comp, s) for s in states] == ["RUNNING", "FAILURE", "RUNNING"]
    assert endings == {"end"}


def test_loop_over_a_blackboard_queue_is_refused(tmp_path):
    tree = tree_of(tmp_path, '<LoopInt queue="{i0}" value="{i1}"><AlwaysSuccess/></LoopInt>')
    with pytest.raises(InputError, match="queue") as raised:
        compile_tree(tree, environment({}))
    assert "literally" in raised.value.hint


def test_switch_matches_cases_by_their_number_when_one_is_missing(tmp_path):
    comp, states, endings = run(tmp_path, """
    <Switch3 variable="{s0}" case_2="a" case_3="b">
      <AlwaysFailure name="first"/>
      <AlwaysSuccess name="second"/>
      <AlwaysFailure name="third"/>
      <AlwaysFailure name="default"/>
    </Switch3>""", ticks=1)
    assert returned(comp, states[0], "second") == "SUCCESS"
    assert returned(comp, states[0]) == "SUCCESS"
    assert endings == {"end"}


def test_switch_on_an_entry_without_value_takes_the_default(tmp_path):
    comp, states, endings = run(tmp_path, """
    <Switch2 variable="{s1}" case_1="a" case_2="b">
      <AlwaysFailure/>
      <AlwaysFailure/>
      <AlwaysSuccess name="default"/>
    </Switch2>""", ticks=1)
    assert returned(comp, states[0], "default") == "SUCCESS"
    assert states[0].get("error", False) is False
    assert endings == {"end"}


def test_a_script_value_is_not_cast_to_a_condition(tmp_path):
    comp, states, endings = run(tmp_path, "<Script code=\"s0 := 'b'\"/>", ticks=1)
    assert states[0]["bb.s0"] == "b" and returned(comp, states[0]) == "SUCCESS"
    assert endings == {"end"}


def test_a_leaf_without_model_writes_any_value_to_its_output_ports(tmp_path):
    comp, states, endings = run(tmp_path, """
    <Sequence>
      <Act name="act" out="{i1}"/>
      <ScriptCondition code="i1 &gt;= 0"/>
    </Sequence>""", ticks=4)
    inputs = {i.name for i in comp.system.inputs}
    act = next(i for i in comp.tree.nodes if i.name == "act")
    assert f"write.{act.uid}.out" in inputs
    assert endings <= {"end"}


def test_leaf_models_read_the_blackboard_as_scripts_do(tmp_path):
    check = LeafModel("Check", "condition", HERE, outcomes=(
        Outcome("SUCCESS", Source.expression("s0 == 'a' && i0 < 1", HERE)),))
    act = LeafModel("Act", "sync_action", HERE, outcomes=(Outcome("SUCCESS"),),
                    writes={"out": Source.expression("i0 + 1", HERE)})
    comp, states, endings = run(tmp_path, """
    <Sequence>
      <Check name="check"/>
      <Act name="act" out="{i0}"/>
    </Sequence>""", ticks=2, leaves={"Check": check, "Act": act})
    assert [returned(comp, s, "check") for s in states] == ["SUCCESS", "FAILURE"]
    assert states[0]["bb.i0"] == 1
    assert endings == {"end"}


def test_a_leaf_model_reading_an_absent_entry_is_an_error(tmp_path):
    check = LeafModel("Check", "condition", HERE,
                      outcomes=(Outcome("SUCCESS", Source.expression("i1 > 0", HERE)),))
    _, states, endings = run(tmp_path, '<Check/>', ticks=1, leaves={"Check": check})
    assert states[0]["error"] is True and endings == {"error"}


def test_async_leaf_model_effects_reach_the_world(tmp_path):
    job = LeafModel("Job", "async_action", HERE, outcomes=(Outcome("SUCCESS"),),
                    running=Duration(1, 1),
                    effects={"on_start": Source.script("world.moving = true", HERE),
                             "on_success": Source.script("world.moving = false", HERE)})
    _, states, endings = run(tmp_path, '<Job/>', ticks=2, leaves={"Job": job})
    assert [s["world.moving"] for s in states] == [True, False]
    assert endings == {"end"}


def test_async_leaf_model_reads_its_conditions_only_when_it_may_complete(tmp_path):
    job = LeafModel("Job", "async_action", HERE, running=Duration(1, None),
                    outcomes=(Outcome("SUCCESS", Source.expression("i1 > 0", HERE)),))
    _, states, endings = run(tmp_path, '<Job/>', ticks=2, leaves={"Job": job})
    assert [s["error"] for s in states] == [False, True]
    assert endings == {"error"}


def test_a_status_already_enabled_does_not_read_its_later_conditions(tmp_path):
    check = LeafModel("Check", "condition", HERE, outcomes=(
        Outcome("SUCCESS", Source.expression("i0 == 0", HERE)),
        Outcome("SUCCESS", Source.expression("i1 > 0", HERE))))
    _, states, endings = run(tmp_path, '<Check/>', ticks=1, leaves={"Check": check})
    assert states[0]["error"] is False and endings == {"end"}


def test_sequence_with_memory_skipped_again_after_an_all_skipped_pass(tmp_path):
    """BT.CPP resets `skipped_count_` when a pass reaches the end: re-ticked while
    RUNNING, an all-skipped SequenceWithMemory returns SKIPPED again (engine: 3 x SKIPPED)."""
    comp, states, endings = run(tmp_path, """
    <SequenceWithMemory>
      <LoopBool queue="" value="{b0}" if_empty="SKIPPED"><AlwaysSuccess/></LoopBool>
    </SequenceWithMemory>""", ticks=3)
    assert [returned(comp, s) for s in states] == ["SKIPPED", "SKIPPED", "SKIPPED"]
    assert endings == {"end"}


def test_sequence_counts_a_child_skipped_after_running_as_skipped(tmp_path):
    # BT.CPP's skipped_count_: a child that was RUNNING and then returns SKIPPED is
    # counted, so a Sequence whose only child does that returns SKIPPED (and, as the
    # root, stays RUNNING), not SUCCESS.
    comp, states, endings = run(tmp_path, """
    <Sequence name="seq">
      <LoopString queue="a" value="{s0}" if_empty="SKIPPED"><AlwaysSuccess/></LoopString>
    </Sequence>""", ticks=2)
    assert [returned(comp, s) for s in states] == ["RUNNING", "SKIPPED"]
    root = comp.tree.root.uid
    assert states[1][f"status.{root}"] == "RUNNING"
    assert endings == {"end"}


def choice_inputs(comp) -> list[str]:
    return [i.name for i in comp.system.inputs if i.name.startswith("choice.")]


def test_condition_decided_by_a_sensor_has_no_choice_input(tmp_path):
    check = LeafModel("Check", "condition", HERE, outcomes=(
        Outcome("SUCCESS", Source.expression("sensor.n < 1", HERE)),
        Outcome("FAILURE", Source.expression("sensor.n >= 1", HERE))))
    comp, states, endings = run(tmp_path, '<Check name="check"/>', ticks=3,
                                leaves={"Check": check})
    assert choice_inputs(comp) == []
    assert {returned(comp, s, "check") for s in states} <= {"SUCCESS", "FAILURE"}
    assert endings == {"end"}


def test_condition_whose_outcomes_overlap_keeps_its_choice(tmp_path):
    check = LeafModel("Check", "condition", HERE, outcomes=(
        Outcome("SUCCESS", Source.expression("sensor.n < 2", HERE)),
        Outcome("FAILURE", Source.expression("sensor.n >= 1", HERE))))
    comp, _, endings = run(tmp_path, '<Check/>', ticks=3, leaves={"Check": check})
    assert len(choice_inputs(comp)) == 1
    assert endings == {"end"}


def test_async_action_keeps_its_choice_even_when_its_outcomes_are_exclusive(tmp_path):
    job = LeafModel("Job", "async_action", HERE, running=Duration(0, None), outcomes=(
        Outcome("SUCCESS", Source.expression("sensor.f", HERE)),
        Outcome("FAILURE", Source.expression("!sensor.f", HERE))))
    comp, _, endings = run(tmp_path, '<Job/>', ticks=3, leaves={"Job": job})
    assert len(choice_inputs(comp)) == 1
    assert endings == {"end"}
