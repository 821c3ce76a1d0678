"""Nav2's control nodes and decorators on the reference executor, tick by tick, as their
sources say (ros-navigation/navigation2 nav2_behavior_tree/plugins/, main d64b6164,
humble 4cefd255; several cases are those of nav2_behavior_tree/test/plugins/).

Children are `Dummy` leaves whose next status the test sets, as Nav2's tests use their
DummyNode; the log records every tick and halt of a leaf."""

from __future__ import annotations

import pytest

from btverify.executor import Blackboard, Executor, LeafFactory
from btverify.executor.leaves import ConditionNode
from btverify.executor.status import Status
from btverify.expand import expand
from btverify.loader import load

PERIOD_MS = 100


class Children:
    """The statuses the Dummy leaves return (by name) and what happened to them."""

    def __init__(self, **statuses: str):
        self.statuses = dict(statuses)
        self.log: list[tuple[str, str]] = []

    def set(self, **statuses: str) -> None:
        self.statuses.update(statuses)

    def take(self) -> list[tuple[str, str]]:
        log, self.log = self.log, []
        return log

    def factory(self) -> LeafFactory:
        children = self

        class Dummy(ConditionNode):
            def tick(self) -> Status:
                children.log.append(("tick", self.name))
                return Status[children.statuses[self.name]]

            def halt(self) -> None:
                children.log.append(("halt", self.name))
                super().halt()

        return LeafFactory({"Dummy": Dummy})


def run(tmp_path, body: str, children: Children, version: int = 4) -> Executor:
    main = ' main_tree_to_execute="Main"'
    path = tmp_path / "tree.xml"
    path.write_text(f'<root BTCPP_format="{version}"{main}><BehaviorTree ID="Main">'
                    f'{body}</BehaviorTree></root>')
    return Executor(expand(load(str(path))), children.factory())


def dummies(*names: str) -> str:
    return "".join(f'<Dummy name="{name}"/>' for name in names)


def tick(executor: Executor) -> str:
    record = executor.tick()
    executor.advance(PERIOD_MS)
    assert record.error is None, record.error.message
    return record.root.name


def ticks(*names: str) -> list[tuple[str, str]]:
    return [("tick", name) for name in names]


# ------------------------------------------------------------ PipelineSequence

def test_pipeline_sequence_reticks_earlier_children_and_stops_at_the_furthest(tmp_path):
    kids = Children(a="SUCCESS", b="RUNNING", c="RUNNING")
    ex = run(tmp_path, f"<PipelineSequence>{dummies('a', 'b', 'c')}</PipelineSequence>", kids)
    assert tick(ex) == "RUNNING" and kids.take() == ticks("a", "b")
    kids.set(b="SUCCESS")
    assert tick(ex) == "RUNNING" and kids.take() == ticks("a", "b", "c")
    kids.set(a="RUNNING", b="RUNNING")
    assert tick(ex) == "RUNNING" and kids.take() == ticks("a", "b", "c")
    kids.set(a="SUCCESS", b="SUCCESS", c="SUCCESS")
    assert tick(ex) == "SUCCESS" and kids.take() == ticks("a", "b", "c")
    assert all(ex.node(uid).status is Status.IDLE for uid in (2, 3, 4))


def test_pipeline_sequence_failure_halts_the_running_children(tmp_path):
    kids = Children(a="SUCCESS", b="RUNNING")
    ex = run(tmp_path, f"<PipelineSequence>{dummies('a', 'b')}</PipelineSequence>", kids)
    tick(ex)
    kids.take()
    kids.set(a="FAILURE")
    assert tick(ex) == "FAILURE"
    assert kids.take() == [("tick", "a"), ("halt", "b")]
    kids.set(a="RUNNING")
    assert tick(ex) == "RUNNING" and kids.take() == ticks("a")


def test_pipeline_sequence_halt_forgets_the_furthest_child(tmp_path):
    kids = Children(a="SUCCESS", b="RUNNING")
    ex = run(tmp_path, f"<PipelineSequence>{dummies('a', 'b')}</PipelineSequence>", kids)
    tick(ex)
    ex.halt()
    kids.take()
    kids.set(a="RUNNING")
    assert tick(ex) == "RUNNING" and kids.take() == ticks("a")


def test_pipeline_sequence_of_skipped_children_skips(tmp_path):
    kids = Children(a="SUCCESS", b="SUCCESS")
    ex = run(tmp_path, '<PipelineSequence><Dummy name="a" _skipIf="true"/>'
                       '<Dummy name="b" _skipIf="true"/></PipelineSequence>', kids)
    assert tick(ex) == "SKIPPED" and kids.take() == []
    assert ex.node(1).status is Status.IDLE


# ------------------------------------------------------------ RecoveryNode

def recovery(retries: int | None = None) -> str:
    port = "" if retries is None else f' number_of_retries="{retries}"'
    return f"<RecoveryNode{port}>{dummies('action', 'fix')}</RecoveryNode>"


def test_recovery_node_retries_within_one_tick_until_the_retries_are_used(tmp_path):
    kids = Children(action="FAILURE", fix="SUCCESS")
    ex = run(tmp_path, recovery(2), kids)
    assert tick(ex) == "FAILURE"
    assert kids.take() == ticks("action", "fix", "action", "fix", "action")


def test_recovery_node_default_is_one_retry(tmp_path):
    kids = Children(action="FAILURE", fix="SUCCESS")
    ex = run(tmp_path, recovery(), kids)
    assert tick(ex) == "FAILURE"
    assert kids.take() == ticks("action", "fix", "action")


def test_recovery_node_success_of_the_action_succeeds(tmp_path):
    kids = Children(action="SUCCESS", fix="SUCCESS")
    assert tick(run(tmp_path, recovery(1), kids)) == "SUCCESS"
    assert kids.take() == ticks("action")


def test_recovery_node_failing_recovery_fails(tmp_path):
    kids = Children(action="FAILURE", fix="FAILURE")
    assert tick(run(tmp_path, recovery(3), kids)) == "FAILURE"
    assert kids.take() == ticks("action", "fix")


def test_recovery_node_retry_count_survives_ticks_until_the_node_completes(tmp_path):
    kids = Children(action="FAILURE", fix="RUNNING")
    ex = run(tmp_path, recovery(1), kids)
    assert tick(ex) == "RUNNING" and kids.take() == ticks("action", "fix")
    assert tick(ex) == "RUNNING" and kids.take() == ticks("fix")
    kids.set(fix="SUCCESS", action="RUNNING")
    assert tick(ex) == "RUNNING" and kids.take() == ticks("fix", "action")
    kids.set(action="FAILURE")
    assert tick(ex) == "FAILURE" and kids.take() == ticks("action")
    kids.set(fix="SUCCESS")
    assert tick(ex) == "FAILURE" and kids.take() == ticks("action", "fix", "action")


def test_recovery_node_halt_clears_the_retry_count(tmp_path):
    kids = Children(action="FAILURE", fix="SUCCESS")
    ex = run(tmp_path, recovery(1), kids)
    kids.set(fix="RUNNING")
    tick(ex)
    kids.set(fix="SUCCESS", action="RUNNING")
    tick(ex)
    ex.halt()
    kids.take()
    kids.set(action="FAILURE")
    assert tick(ex) == "FAILURE" and kids.take() == ticks("action", "fix", "action")


def test_recovery_node_skipped_recovery_fails_and_keeps_the_count(tmp_path):
    kids = Children(action="FAILURE", fix="RUNNING")
    path = tmp_path / "tree.xml"
    path.write_text('<root BTCPP_format="4" main_tree_to_execute="Main"><BehaviorTree '
                    'ID="Main"><RecoveryNode number_of_retries="2"><Dummy name="action"/>'
                    '<Dummy name="fix" _skipIf="skip"/></RecoveryNode></BehaviorTree></root>')
    board = Blackboard()
    board.set("skip", False)
    ex = Executor(expand(load(str(path))), kids.factory(), blackboard=board)
    tick(ex)
    kids.set(fix="SUCCESS", action="RUNNING")
    assert tick(ex) == "RUNNING"
    board.set("skip", True)
    kids.set(action="FAILURE")
    kids.take()
    assert tick(ex) == "FAILURE" and kids.take() == ticks("action")
    board.set("skip", False)
    assert tick(ex) == "FAILURE" and kids.take() == ticks("action", "fix", "action")


def test_recovery_node_skipped_action_skips(tmp_path):
    kids = Children(action="SUCCESS", fix="SUCCESS")
    body = '<RecoveryNode><Dummy name="action" _skipIf="true"/><Dummy name="fix"/></RecoveryNode>'
    ex = run(tmp_path, f"<Sequence>{body}<Dummy name=\"fix\"/></Sequence>", kids)
    assert tick(ex) == "SUCCESS"
    assert kids.take() == ticks("fix")


# ------------------------------------------------------------ RoundRobin

def round_robin(wrap: str | None) -> str:
    port = "" if wrap is None else f' wrap_around="{wrap}"'
    return f"<RoundRobin{port}>{dummies('a', 'b', 'c')}</RoundRobin>"


def test_round_robin_follows_navigation2s_behaviour_test(tmp_path):
    """test_round_robin_node.cpp `test_behavior` (a fixture with wrap_around)."""
    kids = Children(a="RUNNING", b="IDLE", c="IDLE")
    ex = run(tmp_path, round_robin("true"), kids)
    assert tick(ex) == "RUNNING"
    kids.set(a="FAILURE", b="RUNNING")
    assert tick(ex) == "RUNNING"
    kids.set(b="SUCCESS")
    assert tick(ex) == "SUCCESS"
    kids.set(c="RUNNING")
    assert tick(ex) == "RUNNING"
    kids.set(a="RUNNING", c="FAILURE")
    assert tick(ex) == "RUNNING"
    kids.set(a="FAILURE", b="SUCCESS")
    assert tick(ex) == "SUCCESS"
    assert [ex.node(uid).status for uid in (2, 3, 4)] == [Status.IDLE] * 3


def test_round_robin_counts_failures_across_ticks(tmp_path):
    kids = Children(a="FAILURE", b="RUNNING", c="FAILURE")
    ex = run(tmp_path, round_robin("true"), kids)
    assert tick(ex) == "RUNNING" and kids.take() == ticks("a", "b")
    kids.set(b="FAILURE")
    assert tick(ex) == "FAILURE" and kids.take() == ticks("b", "c")


def test_round_robin_without_wrap_around_fails_at_the_last_child_even_on_success(tmp_path):
    kids = Children(a="FAILURE", b="FAILURE", c="SUCCESS")
    ex = run(tmp_path, round_robin(None), kids)
    assert tick(ex) == "FAILURE" and kids.take() == ticks("a", "b", "c")
    kids.set(a="SUCCESS")
    assert tick(ex) == "SUCCESS" and kids.take() == ticks("a")


def test_round_robin_humble_moves_on_after_success_and_wraps(tmp_path):
    kids = Children(a="SUCCESS", b="SUCCESS", c="FAILURE")
    ex = run(tmp_path, round_robin(None), kids, version=3)
    assert tick(ex) == "SUCCESS" and kids.take() == ticks("a")
    assert tick(ex) == "SUCCESS" and kids.take() == ticks("b")
    kids.set(a="FAILURE")
    assert tick(ex) == "SUCCESS" and kids.take() == ticks("c", "a", "b")


def test_round_robin_humble_fails_when_every_child_failed_in_a_row(tmp_path):
    kids = Children(a="FAILURE", b="FAILURE", c="FAILURE")
    ex = run(tmp_path, round_robin(None), kids, version=3)
    assert tick(ex) == "FAILURE" and kids.take() == ticks("a", "b", "c")


# ------------------------------------------------------------ NonblockingSequence

def test_nonblocking_sequence_ticks_running_children_again(tmp_path):
    kids = Children(a="RUNNING", b="SUCCESS", c="RUNNING")
    ex = run(tmp_path, f"<NonblockingSequence>{dummies('a', 'b', 'c')}</NonblockingSequence>",
             kids)
    assert tick(ex) == "RUNNING" and kids.take() == ticks("a", "b", "c")
    kids.set(a="SUCCESS")
    assert tick(ex) == "RUNNING" and kids.take() == ticks("a", "b", "c")
    kids.set(c="SUCCESS")
    assert tick(ex) == "SUCCESS" and kids.take() == ticks("a", "b", "c")


def test_nonblocking_sequence_failure_halts_the_others(tmp_path):
    kids = Children(a="RUNNING", b="RUNNING")
    ex = run(tmp_path, f"<NonblockingSequence>{dummies('a', 'b')}</NonblockingSequence>", kids)
    tick(ex)
    kids.take()
    kids.set(b="FAILURE")
    assert tick(ex) == "FAILURE"
    assert kids.take() == [("tick", "a"), ("tick", "b"), ("halt", "a")]


def test_nonblocking_sequence_refuses_a_skipped_child(tmp_path):
    kids = Children(a="SUCCESS")
    ex = run(tmp_path, '<NonblockingSequence><Dummy name="a" _skipIf="true"/>'
                       '</NonblockingSequence>', kids)
    record = ex.tick()
    assert record.error is not None and "Invalid node status" in record.error.message


# ------------------------------------------------------------ SingleTrigger

def test_single_trigger_fires_once_per_activation(tmp_path):
    kids = Children(a="RUNNING", b="RUNNING")
    body = f"<PipelineSequence><SingleTrigger>{dummies('a')}</SingleTrigger>" \
           f"{dummies('b')}</PipelineSequence>"
    ex = run(tmp_path, body, kids)
    assert tick(ex) == "RUNNING" and kids.take() == ticks("a")
    kids.set(a="SUCCESS")
    assert tick(ex) == "RUNNING" and kids.take() == ticks("a", "b")
    assert tick(ex) == "FAILURE" and kids.take() == [("halt", "b")]
    assert tick(ex) == "RUNNING" and kids.take() == ticks("a", "b")


# ------------------------------------------------------------ RateController

def test_rate_controller_ticks_its_child_once_per_period(tmp_path):
    kids = Children(a="SUCCESS", b="RUNNING")
    body = f'<PipelineSequence><RateController hz="2">{dummies("a")}</RateController>' \
           f'{dummies("b")}</PipelineSequence>'
    ex = run(tmp_path, body, kids)
    seen = []
    for _ in range(11):
        tick(ex)
        seen.append(("tick", "a") in kids.take())
    assert seen == [True, False, False, False, False, True, False, False, False, False, True]


def test_rate_controller_ticks_a_running_child_every_tick(tmp_path):
    kids = Children(a="RUNNING")
    ex = run(tmp_path, f'<RateController hz="1">{dummies("a")}</RateController>', kids)
    for _ in range(3):
        assert tick(ex) == "RUNNING" and kids.take() == ticks("a")
    kids.set(a="SUCCESS")
    assert tick(ex) == "SUCCESS" and kids.take() == ticks("a")


def test_rate_controller_restarts_its_clock_when_started_again(tmp_path):
    kids = Children(a="FAILURE")
    ex = run(tmp_path, f'<RateController hz="2">{dummies("a")}</RateController>', kids)
    assert tick(ex) == "FAILURE" and kids.take() == ticks("a")
    assert tick(ex) == "FAILURE" and kids.take() == ticks("a")
