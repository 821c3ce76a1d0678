"""Virtual time: Delay, Timeout and Sleep on a clock the caller moves, the wake-up
signal of `tick_mode: once`."""

from __future__ import annotations

from btverify.executor import Clock, Status, StatusChange

from executor_helpers import executor_for, tree

JOB = {"Job": {"kind": "stateful_action", "episodes": [{"running": 5, "result": "SUCCESS"}]}}


def test_clock_fires_due_timers_in_order_and_skips_cancelled():
    clock, fired = Clock(), []
    clock.add_timer(30, lambda: fired.append("b"))
    clock.add_timer(10, lambda: fired.append("a"))
    cancelled = clock.add_timer(20, lambda: fired.append("x"))
    clock.cancel(cancelled)
    clock.advance(25)
    assert fired == ["a"] and clock.now_ms == 25
    clock.advance(5)
    assert fired == ["a", "b"]


def test_delay_waits_for_the_clock_not_for_ticks(tmp_path):
    executor = executor_for(tmp_path, tree(
        '<Delay name="d" delay_msec="100">\n<AlwaysSuccess name="a"/>\n</Delay>'))
    for _ in range(3):
        assert executor.tick().root is Status.RUNNING
    assert executor.status(2) is Status.IDLE
    executor.advance(100)
    assert executor.tick().root is Status.SUCCESS


def test_timeout_halts_its_child_between_ticks(tmp_path):
    executor = executor_for(tmp_path, tree(
        '<Timeout name="t" msec="100">\n<Job name="j"/>\n</Timeout>'), JOB)
    assert executor.tick().root is Status.RUNNING
    executor.advance(150)
    record = executor.tick()
    assert [(e.path, e.new) for e in record.events_before
            if isinstance(e, StatusChange)] == [("j", Status.IDLE)]
    assert [c.name for c in record.callbacks] == []
    assert [c.name for c in record.events_before if not isinstance(c, StatusChange)] == \
        ["onHalted"]
    assert record.root is Status.FAILURE


def test_sleep_zero_succeeds_and_sleep_runs_until_its_timer(tmp_path):
    executor = executor_for(tmp_path, tree(
        '<Sequence name="s">\n<Sleep name="z" msec="0"/>\n<Sleep name="w" msec="50"/>\n'
        '</Sequence>'))
    assert executor.tick().root is Status.RUNNING
    assert executor.tick().root is Status.RUNNING
    executor.advance(50)
    assert executor.tick().root is Status.SUCCESS


def test_once_mode_reticks_while_a_node_yields(tmp_path):
    xml = tree('<Repeat name="r" num_cycles="3">\n<AlwaysSuccess name="a"/>\n</Repeat>')
    assert executor_for(tmp_path, xml).tick("once").root is Status.SUCCESS
    stepwise = executor_for(tmp_path, xml)
    assert [stepwise.tick().root for _ in range(3)] == \
        [Status.RUNNING, Status.RUNNING, Status.SUCCESS]
