"""A value that leaves its spec range and comes back within the same tick.

The compiled system cuts the run at the write that leaves the range, so the
counterexample of `stays_in_range` ends with that tick; the replay on the reference
executor must see the value outside the range at some moment of the tick (after some
node's tick or halt), not only at its end, where it is back inside. Found by the
soundness campaign (seed 300035: a WhileDoElse whose condition writes 4 into a 0..3
entry and whose branch writes 1), which `check` stopped with an internal error."""

from __future__ import annotations

from btverify.engines import Verdict
from btverify.trace.replay import replay
from btcpp_oracle import run_btcpp
from check_helpers import check_files, result, tree_xml

SPEC = """
[blackboard]
i0 = { type = "int", range = [0, 3], initial = 0 }
[property.small]
formula = "G (i0 <= 3)"
"""
TREE = """
    <Sequence>
      <SetBlackboard output_key="i0" value="4"/>
      <SetBlackboard output_key="i0" value="1"/>
    </Sequence>"""


def test_a_range_left_and_reentered_in_one_tick_is_a_replayed_violation(tmp_path):
    report = check_files(tmp_path, TREE, SPEC)
    ranges = result(report, "stays_in_range")
    assert ranges.verdict is Verdict.VIOLATED
    assert len(ranges.trace.steps) == 1
    assert replay(ranges.trace).reproduced
    assert result(report, "small").verdict is Verdict.UNKNOWN
    real = run_btcpp(tree_xml(TREE), {}, 1, blackboard={"i0": 0})
    assert real.steps[0].blackboard["i0"] == 1


def test_a_range_left_in_no_moment_of_the_tick_does_not_replay_as_left(tmp_path):
    from btverify.builtin_checks import check_ending
    from btverify.compiler.variables import Entry
    record = {"kind": "range", "variable": "bb.i0", "range": [0, 3]}

    class Board:
        def get_entry(self, key):
            return type("E", (), {"value": 1})()
    assert check_ending(record, None, Board(), {}, Entry(0, "i0"), [0, 2, 1]) != ""
    assert check_ending(record, None, Board(), {}, Entry(0, "i0"), [0, 4, 1]) == ""
