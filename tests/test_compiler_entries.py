"""Blackboard entries in the compiled system: absent, empty, set; UnsetBlackboard;
watchers (WasEntryUpdated, SkipUnlessUpdated, WaitValueUpdate). Each test runs a small
tree through the compiled system and checks what it says, then checks that the
executor agrees tick by tick (`test_ts_vs_executor.run_case`)."""

from __future__ import annotations

import random

import pytest

from btverify.compiler import compile_tree
from btverify.compiler.variables import NodeReturned
from btverify.errors import InputError
from btverify.expand import expand
from btverify.loader import load
from test_ts_vs_executor import ConcreteSystem, run_case
from btverify.spec.model import Duration, LeafModel, Outcome
from ts_strategies import HERE, document, environment

SEEDS = range(6)


def tree_of(tmp_path, main: str, *subtrees: str):
    path = tmp_path / "tree.xml"
    path.write_text(document(main, *subtrees))
    return expand(load(str(path)))


def run(tmp_path, main: str, *subtrees: str, ticks: int = 3, leaves=None):
    """The states of the compiled system along one path, and how the executor run
    along each of a few paths ended (all of them agreeing)."""
    tree = tree_of(tmp_path, main, *subtrees)
    env = environment(leaves or {})
    comp = compile_tree(tree, env, [NodeReturned(inst.uid) for inst in tree.nodes])
    concrete = ConcreteSystem(comp.system, comp.context.constraints)
    state, states = concrete.initial(), []
    rng = random.Random(0)
    for _ in range(ticks):
        state = concrete.step(state, rng)[0]
        states.append(state)
    endings = {run_case(tree, env, [seed] * ticks, ("Check", "Act", "Job")) for seed in SEEDS}
    return comp, states, endings


def returned(comp, state, name: str | None = None) -> str:
    """What the root (or the node called `name`) returned in the tick to `state`."""
    inst = comp.tree.root if name is None else \
        next(i for i in comp.tree.nodes if i.name == name)
    return state[f"obs.returned.{inst.uid}"]


def test_reading_an_entry_without_initial_value_is_an_error(tmp_path):
    comp, states, endings = run(tmp_path, '<ScriptCondition code="i1 &gt; 0"/>', ticks=1)
    assert states[0]["error"] is True
    assert endings == {"error"}


def test_an_entry_named_by_a_port_starts_empty(tmp_path):
    comp, states, endings = run(
        tmp_path, '<SetBlackboard output_key="s0" value="{s1}"/>', ticks=1)
    assert states[0]["presence.s1"] == "empty"
    assert returned(comp, states[0]) == "FAILURE"
    assert states[0].get("error", False) is False
    assert endings == {"end"}


def test_copying_an_empty_entry_fails_and_creates_the_destination(tmp_path):
    comp, states, endings = run(tmp_path, """
    <Fallback>
      <SetBlackboard output_key="s1" value="{s1}"/>
      <ScriptCondition code="s1 == 'a'"/>
    </Fallback>""", ticks=1)
    assert states[0]["error"] is True
    assert endings == {"error"}


def test_assignment_with_equals_needs_the_entry_to_exist(tmp_path):
    _, states, endings = run(tmp_path, '<Script code="i1 = 2"/>', ticks=1)
    assert states[0]["error"] is True and endings == {"error"}
    _, states, endings = run(tmp_path, '<Script code="i1 := 2"/>', ticks=1)
    assert states[0].get("error", False) is False and states[0]["bb.i1"] == 2
    assert states[0]["presence.i1"] == "set" and endings == {"end"}


def test_unset_blackboard_removes_the_entry(tmp_path):
    _, states, endings = run(tmp_path, """
    <Sequence>
      <Script code="u0 := 1"/>
      <UnsetBlackboard key="u0"/>
      <ScriptCondition code="u0 == 1"/>
    </Sequence>""", ticks=1)
    assert states[0]["presence.u0"] == "absent"
    assert states[0]["error"] is True and endings == {"error"}


def test_unset_in_a_subtree_leaves_a_remapped_entry_alone(tmp_path):
    comp, states, endings = run(tmp_path, """
    <Sequence>
      <Script code="u0 := 1"/>
      <SubTree ID="Sub0" u0="{u0}"/>
    </Sequence>""", """
    <Sequence>
      <UnsetBlackboard key="u0"/>
      <ScriptCondition code="u0 == 1"/>
    </Sequence>""", ticks=2)
    assert [returned(comp, s) for s in states] == ["SUCCESS", "SUCCESS"]
    assert states[0]["presence.u0"] == "set"
    assert endings == {"end"}


def test_was_entry_updated_sees_writes_since_it_last_looked(tmp_path):
    comp, states, endings = run(tmp_path, """
    <Sequence>
      <ForceSuccess><WasEntryUpdated name="seen" entry="i0"/></ForceSuccess>
      <ForceSuccess><WasEntryUpdated name="seen_i1" entry="{i1}"/></ForceSuccess>
      <Script code="i1 := 1"/>
    </Sequence>""", ticks=3)
    seen = next(i for i in comp.tree.nodes if i.name == "seen")
    seen_i1 = next(i for i in comp.tree.nodes if i.name == "seen_i1")
    assert [returned(comp, s, "seen") for s in states] == ["SUCCESS", "FAILURE", "FAILURE"]
    assert [returned(comp, s, "seen_i1") for s in states] == ["FAILURE", "SUCCESS", "SUCCESS"]
    assert [s[f"updated.{seen.uid}"] for s in states] == [False, False, False]
    assert [s[f"updated.{seen_i1.uid}"] for s in states] == [True, True, True]
    assert endings == {"end"}


def test_watching_an_entry_that_can_be_removed_is_refused(tmp_path):
    tree = tree_of(tmp_path, """
    <Sequence>
      <UnsetBlackboard key="u0"/>
      <WasEntryUpdated entry="u0"/>
    </Sequence>""")
    with pytest.raises(InputError, match="UnsetBlackboard"):
        compile_tree(tree, environment({}))


def test_skip_unless_updated_ticks_its_child_after_a_write(tmp_path):
    comp, states, endings = run(tmp_path, """
    <Sequence>
      <SkipUnlessUpdated entry="{s0}"><AlwaysSuccess name="inner"/></SkipUnlessUpdated>
      <Script code="s0 := 'b'"/>
    </Sequence>""", ticks=2)
    assert [returned(comp, s, "inner") for s in states] == ["SUCCESS", "SUCCESS"]
    assert endings == {"end"}
    comp, states, endings = run(tmp_path, """
    <Sequence>
      <SkipUnlessUpdated entry="{s0}"><AlwaysSuccess name="inner"/></SkipUnlessUpdated>
    </Sequence>""", ticks=2)
    assert [returned(comp, s, "inner") for s in states] == ["SUCCESS", "NONE"]
    assert [returned(comp, s) for s in states] == ["SUCCESS", "SKIPPED"]
    assert endings == {"end"}


def test_halting_wait_value_update_leaves_its_child_running(tmp_path):
    job = LeafModel("Job", "async_action", HERE, outcomes=(Outcome("SUCCESS"),),
                    running=Duration(1, None))
    comp, states, endings = run(tmp_path, """
    <Timeout msec="100">
      <WaitValueUpdate name="wait" entry="i0"><Job name="job"/></WaitValueUpdate>
    </Timeout>""", ticks=2, leaves={"Job": job})
    uid = {i.name: i.uid for i in comp.tree.nodes}
    assert states[0][f"status.{uid['job']}"] == "RUNNING"
    assert returned(comp, states[1]) == "FAILURE"
    assert states[1][f"status.{uid['job']}"] == "RUNNING"
    assert states[1][f"status.{uid['wait']}"] == "IDLE"
    assert endings == {"end"}
