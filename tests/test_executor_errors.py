"""Errors: trees BT.CPP refuses to build, and exceptions that abort a tick with the
statuses as they were, with BT.CPP's message and the node that threw."""

from __future__ import annotations

import pytest

from btverify.executor import CreationError, Status

from executor_helpers import executor_for, tree


def test_unknown_node_names_path_and_line(tmp_path):
    with pytest.raises(CreationError) as raised:
        executor_for(tmp_path, tree('<Sequence name="s">\n<DoorOpen name="door"/>\n</Sequence>'))
    assert raised.value.message == "Error at line 4: -> Node not recognized: DoorOpen"
    assert raised.value.path == "door"
    assert raised.value.location.line == 4


def test_decorator_without_child_is_refused(tmp_path):
    with pytest.raises(CreationError, match="must have exactly 1 child"):
        executor_for(tmp_path, tree('<Inverter name="i"/>'))


def test_port_type_conflict_at_creation(tmp_path):
    with pytest.raises(CreationError, match=r"port \[v\] was initially created with type \[int\]"):
        executor_for(tmp_path, tree(
            '<Switch2 name="sw" variable="{v}" case_1="1" case_2="2">\n<AlwaysSuccess/>\n'
            '<AlwaysSuccess/>\n<AlwaysFailure/>\n</Switch2>'), blackboard={"v": 1})


def test_script_error_aborts_the_tick_and_keeps_statuses(tmp_path):
    executor = executor_for(tmp_path, tree(
        '<Sequence name="s">\n<AlwaysSuccess name="ok"/>\n<Script name="bad" code="y := q + 1"/>\n'
        '</Sequence>'))
    record = executor.tick()
    assert record.root is None
    assert record.error.message == "Error in script [y := q + 1]\nVariable not found: q"
    assert record.error.path == "bad" and record.error.location.line == 5
    assert record.status_of("s") is Status.RUNNING
    assert record.status_of("ok") is Status.SUCCESS


def test_sync_action_returning_running_is_an_error(tmp_path):
    executor = executor_for(tmp_path, tree('<Act name="a"/>'),
                            {"Act": {"kind": "sync_action", "returns": "RUNNING"}})
    record = executor.tick()
    assert record.error.message == "SyncActionNode MUST never return RUNNING"
    assert record.status_of("a") is Status.RUNNING


def test_parallel_threshold_above_children_throws_at_tick(tmp_path):
    executor = executor_for(tmp_path, tree(
        '<Parallel name="p" success_count="3">\n<AlwaysSuccess/>\n</Parallel>'))
    assert executor.tick().error.message == \
        "Number of children is less than threshold. Can never succeed."
