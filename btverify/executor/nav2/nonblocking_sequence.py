"""NonblockingSequence (Nav2 nav2_behavior_tree/plugins/control/nonblocking_sequence.cpp,
main d64b6164; not in Humble).

Every tick ticks every child in order, RUNNING ones too: a FAILURE halts all children
and fails at once; when every child succeeded in this tick, all are halted and the node
succeeds; otherwise (some child RUNNING) RUNNING. A SKIPPED child is an error
(`std::runtime_error` "Invalid node status"). No memory; the node never sets itself
RUNNING before ticking its children.
"""

from __future__ import annotations

from btverify.executor.errors import runtime_error
from btverify.executor.node import ControlNode
from btverify.executor.status import Status


class NonblockingSequence(ControlNode):
    def tick(self) -> Status:
        all_success = True
        for child in self.children:
            status = child.execute_tick()
            if status is Status.FAILURE:
                self.reset_children()
                return status
            if status is Status.RUNNING:
                all_success = False
            elif status is not Status.SUCCESS:
                raise runtime_error(f"Invalid node status. Received status {status.value}"
                                    f"from child {child.name}")
        if all_success:
            self.reset_children()
            return Status.SUCCESS
        return Status.RUNNING
