"""PersistentSequence on the reference executor, tick by tick, as its source says
(ros-navigation/navigation2 nav2_behavior_tree/plugins/control/persistent_sequence.cpp,
main 2f741fdd; the first cases are those of
nav2_behavior_tree/test/plugins/control/test_persistent_sequence.cpp), and on the
compiler: the index it keeps lives in a blackboard entry, read and written as an int."""

from __future__ import annotations

from btverify.check import Options, verify
from btverify.engines import Verdict
from btverify.executor import Blackboard, Executor
from btverify.expand import expand
from btverify.loader import load

from test_nav2_nodes import Children, dummies, ticks

THREE = f'<PersistentSequence current_child_idx="{{idx}}">{dummies("a", "b", "c")}' \
        '</PersistentSequence>'


def build(tmp_path, body: str, children: Children, board: Blackboard) -> Executor:
    path = tmp_path / "tree.xml"
    path.write_text('<root BTCPP_format="4" main_tree_to_execute="Main"><BehaviorTree '
                    f'ID="Main">{body}</BehaviorTree></root>')
    return Executor(expand(load(str(path))), children.factory(), blackboard=board)


def index_board(value) -> Blackboard:
    board = Blackboard()
    board.set("idx", value)
    return board


def index(board: Blackboard):
    return board.get_entry("idx").value


def status(executor: Executor) -> str:
    record = executor.tick()
    assert record.error is None, record.error.message
    return record.root.name


def test_persistent_sequence_without_its_index_port_throws(tmp_path):
    ex = build(tmp_path, f"<PersistentSequence>{dummies('a')}</PersistentSequence>",
               Children(a="SUCCESS"), Blackboard())
    record = ex.tick()
    assert record.error is not None and "Missing required input" in record.error.message


def test_persistent_sequence_keeps_its_place_in_the_entry(tmp_path):
    kids, board = Children(a="RUNNING", b="RUNNING", c="RUNNING"), index_board(0)
    ex = build(tmp_path, THREE, kids, board)
    assert status(ex) == "RUNNING" and index(board) == 0
    kids.set(a="SUCCESS")
    assert status(ex) == "RUNNING" and index(board) == 1
    kids.set(b="FAILURE")
    kids.take()
    assert status(ex) == "FAILURE" and index(board) == 0
    assert kids.take() == ticks("b")
    board.set("idx", 1)
    kids.set(a="FAILURE", b="SKIPPED", c="RUNNING")
    assert status(ex) == "RUNNING" and index(board) == 2
    assert kids.take() == ticks("b", "c")
    kids.set(c="SUCCESS")
    assert status(ex) == "SUCCESS" and index(board) == 0
    assert kids.take() == ticks("c")


def test_persistent_sequence_past_its_children_succeeds_without_ticking(tmp_path):
    kids, board = Children(a="FAILURE", b="FAILURE", c="FAILURE"), index_board(5)
    ex = build(tmp_path, THREE, kids, board)
    assert status(ex) == "SUCCESS" and index(board) == 0 and kids.take() == []


def test_persistent_sequence_index_survives_a_halt(tmp_path):
    kids, board = Children(a="SUCCESS", b="RUNNING", c="SUCCESS"), index_board(0)
    body = f'<ReactiveSequence><Dummy name="go"/>{THREE}</ReactiveSequence>'
    kids.set(go="SUCCESS")
    ex = build(tmp_path, body, kids, board)
    assert status(ex) == "RUNNING" and index(board) == 1
    kids.set(go="FAILURE")
    kids.take()
    assert status(ex) == "FAILURE" and ("halt", "b") in kids.take()
    assert index(board) == 1
    kids.set(go="SUCCESS", b="SUCCESS")
    assert status(ex) == "SUCCESS" and kids.take() == ticks("go", "b", "c")


def test_persistent_sequence_reads_a_string_entry_as_an_int(tmp_path):
    kids, board = Children(a="SUCCESS", b="SUCCESS", c="RUNNING"), index_board("2abc")
    ex = build(tmp_path, THREE, kids, board)
    assert status(ex) == "RUNNING" and kids.take() == ticks("c")


def test_persistent_sequence_with_an_entry_that_is_no_int_throws(tmp_path):
    for value in ("two", "", -1):
        ex = build(tmp_path, THREE, Children(a="SUCCESS", b="SUCCESS", c="SUCCESS"),
                   index_board(value))
        assert ex.tick().error is not None, value


def test_persistent_sequence_with_a_literal_index_never_writes(tmp_path):
    kids, board = Children(a="SUCCESS", b="RUNNING"), Blackboard()
    body = f'<PersistentSequence current_child_idx="1">{dummies("a", "b")}</PersistentSequence>'
    ex = build(tmp_path, body, kids, board)
    assert status(ex) == "RUNNING" and kids.take() == ticks("b")
    kids.set(b="SUCCESS")
    assert status(ex) == "SUCCESS" and status(ex) == "SUCCESS"
    assert kids.take() == ticks("b", "b")


SPEC = """
[blackboard]
idx = {{ type = "int", range = [-1, 3], initial = {initial} }}
other = {{ type = "int", range = [0, 3] }}
[property.index_back_to_zero]
formula = "G idx == 0"
"""


def verdicts(tmp_path, children: str, initial: int = 0, key: str = "idx") -> dict:
    tree = tmp_path / "tree.xml"
    tree.write_text('<root BTCPP_format="4" main_tree_to_execute="Main"><BehaviorTree '
                    f'ID="Main"><PersistentSequence current_child_idx="{{{key}}}">'
                    f'{children}</PersistentSequence></BehaviorTree></root>')
    spec = tmp_path / "spec.toml"
    spec.write_text(SPEC.format(initial=initial))
    report = verify(str(tree), str(spec), Options())
    return {r.name: r.verdict for r in report.verdicts}


def test_compiled_persistent_sequence_writes_the_index_back_on_failure(tmp_path):
    found = verdicts(tmp_path, "<AlwaysSuccess/><AlwaysFailure/>")
    assert found["index_back_to_zero"] is Verdict.HOLDS
    assert found["never_throws"] is Verdict.HOLDS


def test_compiled_persistent_sequence_keeps_the_index_of_a_running_child(tmp_path):
    found = verdicts(tmp_path, '<AlwaysSuccess/><Sleep msec="1000"/>')
    assert found["index_back_to_zero"] is Verdict.VIOLATED


def test_compiled_persistent_sequence_errs_on_an_empty_or_negative_index(tmp_path):
    assert verdicts(tmp_path, "<AlwaysSuccess/>", key="other")["never_throws"] \
        is Verdict.VIOLATED
    assert verdicts(tmp_path, "<AlwaysSuccess/>", initial=-1)["never_throws"] \
        is Verdict.VIOLATED
