"""The executor's Python API: custom leaves in the shape of BT.CPP's, ports through the
node's blackboard scope with remapping, records, statuses and blackboards."""

from __future__ import annotations

from btverify.executor import (
    Callback, ConditionNode, LeafFactory, StatefulActionNode, Status, StatusChange,
    SyncActionNode,
)

from executor_helpers import executor_for, tree


class IsBig(ConditionNode):
    def tick(self):
        return Status.SUCCESS if self.get_input("value") > 10 else Status.FAILURE


class Double(SyncActionNode):
    def tick(self):
        self.set_output("out", self.get_input("value") * 2)
        return Status.SUCCESS


class Walk(StatefulActionNode):
    steps = 0

    def on_start(self):
        self.left = 2
        return Status.RUNNING

    def on_running(self):
        self.left -= 1
        return Status.SUCCESS if self.left == 0 else Status.RUNNING

    def on_halted(self):
        self.write("halted", True)


MODELS = """<TreeNodesModel>
<Condition ID="IsBig"><input_port name="value" type="int"/></Condition>
<Action ID="Double"><input_port name="value" type="int"/><output_port name="out" type="int"/></Action>
</TreeNodesModel>
"""


def factory():
    return LeafFactory({"IsBig": IsBig, "Double": Double, "Walk": Walk})


def test_ports_read_literals_and_entries_and_write_outputs(tmp_path):
    executor = executor_for(tmp_path, tree(
        '<Sequence name="s">\n<Double name="d" value="{n}" out="{m}"/>\n'
        '<IsBig name="big" value="{m}"/>\n</Sequence>', MODELS), factory(), {"n": 6})
    record = executor.tick()
    assert record.root is Status.SUCCESS
    assert executor.blackboard().get_entry("m").value == 12
    assert [c.name for c in record.callbacks] == ["tick", "tick"]
    assert record.callbacks[0].written == (("out", 12),)


def test_stateful_leaf_runs_resumes_and_is_halted(tmp_path):
    executor = executor_for(tmp_path, tree('<Sequence name="s">\n<Walk name="w"/>\n</Sequence>'),
                            factory())
    first = executor.tick()
    assert first.root is Status.RUNNING
    assert first.status_of("w") is Status.RUNNING
    halted = executor.halt()
    assert [e for e in halted.events if isinstance(e, Callback)][0].name == "onHalted"
    assert halted.status_of("w") is Status.IDLE
    assert executor.blackboard().get_entry("halted").value is True


def test_events_are_in_order_and_statuses_by_uid(tmp_path):
    executor = executor_for(tmp_path, tree(
        '<Fallback name="f">\n<AlwaysFailure name="no"/>\n<AlwaysSuccess name="yes"/>\n'
        '</Fallback>'))
    record = executor.tick()
    changes = [(e.path, e.old.value, e.new.value) for e in record.events
               if isinstance(e, StatusChange)]
    assert changes[:3] == [("f", "IDLE", "RUNNING"), ("no", "IDLE", "FAILURE"),
                           ("yes", "IDLE", "SUCCESS")]
    assert changes[-1] == ("f", "SUCCESS", "IDLE")
    assert set(record.statuses) == {1, 2, 3}
    assert executor.status(1) is Status.IDLE


def test_subtree_scope_is_reachable_by_uid(tmp_path):
    executor = executor_for(tmp_path, tree(
        '<SubTree ID="Sub" name="sub" a="{x}" lit="hello"/>',
        '<BehaviorTree ID="Sub">\n<Script name="s" code="b := a + 1"/>\n</BehaviorTree>\n'),
        blackboard={"x": 1})
    assert executor.tick().root is Status.SUCCESS
    local = executor.blackboard(1).snapshot()
    assert local == {"b": 2, "lit": "hello"}
    assert "b" not in executor.blackboard().snapshot()
