"""Parallel (BT.CPP src/controls/parallel_node.cpp; ports `success_count` default -1,
`failure_count` default 1; a negative threshold t means children + t + 1).

Each tick, in child order, ticks every child not yet completed in this activation, and
after each child (ticked or not) checks: successes >= S, or (success_count < 0 and
successes + children skipped in this tick >= S) -> SUCCESS; (children - failures) < S,
or failures == F -> FAILURE. Either way it clears its counters, resetChildren, and
returns at once (later children are not ticked). Otherwise, after the last child:
SKIPPED if every child was skipped in this tick, else RUNNING. A threshold above the
number of children throws at tick. Halt clears the counters.
"""

from __future__ import annotations

from btverify.counts import parallel_threshold as threshold
from btverify.executor.errors import logic_error
from btverify.executor.node import ControlNode
from btverify.executor.status import Status


class Parallel(ControlNode):
    def __init__(self, instance, context):
        super().__init__(instance, context)
        self.completed: set[int] = set()
        self.successes = 0
        self.failures = 0

    def tick(self) -> Status:
        success_port = self.required_input("success_count", "ParallelNode")
        failure_port = self.required_input("failure_count", "ParallelNode")
        count = len(self.children)
        needed = threshold(success_port, count)
        failure_limit = threshold(failure_port, count)
        if count < needed:
            raise logic_error("Number of children is less than threshold. Can never succeed.")
        if count < failure_limit:
            raise logic_error("Number of children is less than threshold. Can never fail.")
        self.set_status(Status.RUNNING)
        skipped = 0
        for index, child in enumerate(self.children):
            if index not in self.completed:
                result = child.execute_tick()
                if result is Status.SKIPPED:
                    skipped += 1
                elif result is Status.SUCCESS:
                    self.completed.add(index)
                    self.successes += 1
                elif result is Status.FAILURE:
                    self.completed.add(index)
                    self.failures += 1
                elif result is not Status.RUNNING:
                    raise self.child_returned_idle()
            if self.successes >= needed or (
                    success_port < 0 and self.successes + skipped >= needed):
                self._clear()
                self.reset_children()
                return Status.SUCCESS
            if count - self.failures < needed or self.failures == failure_limit:
                self._clear()
                self.reset_children()
                return Status.FAILURE
        return Status.SKIPPED if skipped == count else Status.RUNNING

    def _clear(self) -> None:
        self.completed.clear()
        self.successes = 0
        self.failures = 0

    def halt(self) -> None:
        self._clear()
        super().halt()
