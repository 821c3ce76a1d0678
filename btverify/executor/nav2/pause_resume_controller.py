"""PauseResumeController (Nav2 nav2_behavior_tree/plugins/control/
pause_resume_controller.cpp, main d64b6164; not in Humble).

Children: RESUMED (mandatory), then optional PAUSED, ON_PAUSE and ON_RESUME; more than
four, or none, is an error at the tick (`std::runtime_error`). Starting from IDLE the
state is RESUMED. Every tick the node serves the pause and resume service calls that
arrived (readings, `readings`): a resume call, asked only while PAUSED, requests
ON_RESUME; then a pause call, refused while still PAUSED, requests ON_PAUSE (these two
answers give every state any sequence of calls in one spin leaves). A request resets
all children and enters ON_PAUSE or ON_RESUME. The child of the state is ticked; a
state without its child moves on at once (ON_PAUSE to PAUSED, ON_RESUME to RESUMED) and
returns RUNNING. The child's RUNNING is RUNNING, its FAILURE fails the node, its
SUCCESS or SKIPPED succeeds in RESUMED, and otherwise moves on (ON_PAUSE to PAUSED,
ON_RESUME to RESUMED, PAUSED stays) with RUNNING; completed children are not reset.
Halt: the state goes back to RESUMED, the children are halted (ControlNode::halt).
"""

from __future__ import annotations

from btverify.executor.errors import runtime_error
from btverify.executor.nav2.readings import reading
from btverify.executor.node import ControlNode
from btverify.executor.status import Status

RESUMED, PAUSED, ON_PAUSE, ON_RESUME = range(4)
NEXT = {RESUMED: RESUMED, PAUSED: PAUSED, ON_PAUSE: PAUSED, ON_RESUME: RESUMED}
RESUME_CALL = "a resume service call arrived"
PAUSE_CALL = "a pause service call arrived"


class PauseResumeController(ControlNode):
    def __init__(self, instance, context):
        super().__init__(instance, context)
        self.state = RESUMED

    def tick(self) -> Status:
        count = len(self.children)
        if count < 1 or count > 4:
            raise runtime_error("PauseNode must have at least one and at most four children "
                                f"(currently has {count})")
        if self.status is Status.IDLE:
            self.state = RESUMED
        self.set_status(Status.RUNNING)
        self._serve_calls()
        if self.state >= count:
            self.state = NEXT[self.state]
            return Status.RUNNING
        status = self.children[self.state].execute_tick()
        if status is Status.RUNNING or status is Status.FAILURE:
            return status
        if status is Status.IDLE:
            raise runtime_error("A child node must never return IDLE")
        if self.state == RESUMED:
            return Status.SUCCESS
        self.state = NEXT[self.state]
        return Status.RUNNING

    def _serve_calls(self) -> None:
        """`spin_some()` and the requested transition (PAUSE_REQUESTED, RESUME_REQUESTED)."""
        requested = None
        if self.state == PAUSED and reading(self, RESUME_CALL):
            requested = ON_RESUME
        if reading(self, PAUSE_CALL) and (self.state != PAUSED or requested is not None):
            requested = ON_PAUSE
        if requested is not None:
            self.reset_children()
            self.state = requested

    def halt(self) -> None:
        self.state = RESUMED
        super().halt()
