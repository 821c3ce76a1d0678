"""A Timeout's timer halts its child between two ticks, when the clock advances to the
next one (BT.CPP src/decorators/timeout_node.cpp: the timer callback calls
`haltChild()`); the compiled system, the executor search and the replay all count that
halt as an event of the next tick. The replay cleared the events after advancing the
clock, so a counterexample with `halted(child)` did not replay, and `check` stopped with
an internal error (soundness campaign, seed 300017)."""

from __future__ import annotations

from btverify.engines import Verdict
from btverify.trace.replay import replay
from check_helpers import check_files, result

SPEC = """
tick_period_ms = 100
[property.never_halted]
formula = "G !halted(s)"
[property.halted_only_after_running]
formula = "G (halted(s) -> Y running(s))"
"""
TREE = """
    <Timeout msec="100">
      <Sleep name="s" msec="1000"/>
    </Timeout>"""


def test_the_timers_halt_is_a_halted_event_of_the_tick_the_clock_advances_to(tmp_path):
    report = check_files(tmp_path, TREE, SPEC)
    never = result(report, "never_halted")
    assert never.verdict is Verdict.VIOLATED
    assert len(never.trace.steps) == 2
    assert replay(never.trace).reproduced
    assert result(report, "halted_only_after_running").verdict is Verdict.HOLDS
