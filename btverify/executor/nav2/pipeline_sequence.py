"""PipelineSequence (Nav2 nav2_behavior_tree/plugins/control/pipeline_sequence.cpp, main
d64b6164; Humble 4cefd255 is the same without SKIPPED).

Every tick runs children from the first: FAILURE halts all children and fails; SUCCESS
and SKIPPED go on; a RUNNING child at or after the furthest one reached so far
(`last_child_ticked`) stops the tick there and becomes the furthest, while an earlier
RUNNING child is passed over. After the last child: halt all children, SKIPPED if every
child skipped in this tick, else SUCCESS. The node never sets itself RUNNING before
ticking its children. Halt: children halted, `last_child_ticked` 0.
"""

from __future__ import annotations

from btverify.executor.errors import runtime_error
from btverify.executor.node import ControlNode
from btverify.executor.status import Status


class PipelineSequence(ControlNode):
    def __init__(self, instance, context):
        super().__init__(instance, context)
        self.last_child_ticked = 0

    def tick(self) -> Status:
        skipped = 0
        for index, child in enumerate(self.children):
            status = child.execute_tick()
            if status is Status.FAILURE:
                self.reset_children()
                self.last_child_ticked = 0
                return status
            if status is Status.SKIPPED:
                skipped += 1
            elif status is Status.RUNNING and index >= self.last_child_ticked:
                self.last_child_ticked = index
                return status
            elif status is Status.IDLE:
                raise runtime_error(f"Invalid node status. Received status IDLE"
                                    f"from child {child.name}")
        self.reset_children()
        self.last_child_ticked = 0
        return Status.SKIPPED if skipped == len(self.children) else Status.SUCCESS

    def halt(self) -> None:
        super().halt()
        self.last_child_ticked = 0
