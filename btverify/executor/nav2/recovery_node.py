"""RecoveryNode (Nav2 nav2_behavior_tree/plugins/control/recovery_node.cpp, main d64b6164;
Humble 4cefd255 is the same without SKIPPED).

Two children: the action and its recovery. The action's SUCCESS succeeds (the recovery
is halted), its RUNNING runs, its SKIPPED skips the whole node; its FAILURE ticks the
recovery in the same tick while fewer than `number_of_retries` recoveries have
succeeded, else the node fails. The recovery's SUCCESS counts a retry and ticks the
action again in the same tick; its FAILURE fails the node; its SKIPPED fails it without
counting a retry (the index goes back to the action, the retry count survives). Every
completion except that last one resets the node (`halt()`: children halted, retry
count and index 0). `number_of_retries` is read at every tick (default 1); a value
getInput cannot read leaves the previous one.
"""

from __future__ import annotations

from btverify.executor.errors import logic_error, runtime_error
from btverify.executor.node import ControlNode, PortError
from btverify.executor.status import Status


class RecoveryNode(ControlNode):
    def __init__(self, instance, context):
        super().__init__(instance, context)
        self.current = 0
        self.retries = 1
        self.retry_count = 0

    def tick(self) -> Status:
        self._read_retries()
        if len(self.children) != 2:
            raise runtime_error(f"Recovery Node '{self.name}' must only have 2 children.")
        self.set_status(Status.RUNNING)
        while self.current < 2 and self.retry_count <= self.retries:
            status = self.children[self.current].execute_tick()
            if status is Status.IDLE:
                raise logic_error("A child node must never return IDLE")
            result = self._after_action(status) if self.current == 0 \
                else self._after_recovery(status)
            if result is not None:
                return result
        self.halt()
        return Status.FAILURE

    def _after_action(self, status: Status) -> Status | None:
        if status is Status.SKIPPED:
            self.halt()
            return Status.SKIPPED
        if status is Status.SUCCESS:
            self.halt_child(1)
            self.halt()
            return Status.SUCCESS
        if status is Status.RUNNING:
            return Status.RUNNING
        if self.retry_count < self.retries:
            self.halt_child(0)
            self.current = 1
            return None
        self.halt()
        return Status.FAILURE

    def _after_recovery(self, status: Status) -> Status | None:
        if status is Status.SKIPPED:
            self.current = 0
            self.halt_child(1)
            return Status.FAILURE
        if status is Status.RUNNING:
            return Status.RUNNING
        if status is Status.SUCCESS:
            self.halt_child(1)
            self.retry_count += 1
            self.current = 0
            return None
        self.halt()
        return Status.FAILURE

    def _read_retries(self) -> None:
        try:
            self.retries = self.get_input("number_of_retries", "unsigned int")
        except PortError:
            pass

    def halt(self) -> None:
        super().halt()
        self.retry_count = 0
        self.current = 0
