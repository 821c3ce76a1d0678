"""ParallelAll (BT.CPP src/controls/parallel_all_node.cpp; port `max_failures`
default 1, negative as in Parallel).

Each tick ticks every child not yet completed (no early exit). All skipped in this
tick: SKIPPED. When every child has completed or been skipped: resetChildren, FAILURE if
failures >= max_failures else SUCCESS, counters cleared. Otherwise RUNNING. More
max_failures than children throws at tick. Halt clears the counters.
"""

from __future__ import annotations

from btverify.counts import parallel_threshold as threshold
from btverify.executor.errors import logic_error
from btverify.executor.node import ControlNode
from btverify.executor.status import Status


class ParallelAll(ControlNode):
    def __init__(self, instance, context):
        super().__init__(instance, context)
        self.completed: set[int] = set()
        self.failures = 0

    def tick(self) -> Status:
        count = len(self.children)
        limit = threshold(self.required_input("max_failures", "ParallelNode"), count)
        if count < limit:
            raise logic_error("Number of children is less than threshold. Can never fail.")
        self.set_status(Status.RUNNING)
        skipped = 0
        for index, child in enumerate(self.children):
            if index in self.completed:
                continue
            result = child.execute_tick()
            if result is Status.SUCCESS:
                self.completed.add(index)
            elif result is Status.FAILURE:
                self.completed.add(index)
                self.failures += 1
            elif result is Status.SKIPPED:
                skipped += 1
            elif result is not Status.RUNNING:
                raise self.child_returned_idle()
        if skipped == count:
            return Status.SKIPPED
        if skipped + len(self.completed) >= count:
            self.reset_children()
            self.completed.clear()
            result = Status.FAILURE if self.failures >= limit else Status.SUCCESS
            self.failures = 0
            return result
        return Status.RUNNING

    def halt(self) -> None:
        self.completed.clear()
        self.failures = 0
        super().halt()
