"""PersistentSequence (Nav2 nav2_behavior_tree/plugins/control/persistent_sequence.cpp,
main 2f741fdd, the last commit touching it; not in Humble).

A sequence whose place is a blackboard entry: every tick reads the port
`current_child_idx` as an `int` (`getInput<int>`: a missing port, an entry without a
value or one that does not convert is `BT::RuntimeError` "Missing required input"),
sets itself RUNNING and ticks children from that index: RUNNING returns RUNNING (the
entry unchanged); FAILURE halts all children, writes 0 and fails; SUCCESS and SKIPPED
write the next index and go on. Past the last child (also when the index read was
already there): children halted, 0 written, SUCCESS. The writes are `setOutput<int>`,
whose result the source ignores (a literal port is never written). A negative index
indexes `children_nodes_` out of bounds in the source (undefined behaviour): an
error here. Halt is ControlNode's: children halted, the entry kept.
"""

from __future__ import annotations

from btverify.executor.errors import runtime_error
from btverify.executor.node import ControlNode, PortError
from btverify.executor.status import Status

PORT = "current_child_idx"
MISSING = ("Missing required input [current_child_idx] in PersistentSequenceNode. "
           "Set via <Script code=\"current_child_idx := 0\" />")
NEGATIVE = "PersistentSequence: current_child_idx is negative (out of bounds)"


class PersistentSequence(ControlNode):
    def tick(self) -> Status:
        try:
            index = self.get_input(PORT, "int")
        except PortError:
            raise runtime_error(MISSING) from None
        if index < 0:
            raise runtime_error(NEGATIVE)
        self.set_status(Status.RUNNING)
        while index < len(self.children):
            status = self.children[index].execute_tick()
            if status is Status.RUNNING:
                return status
            if status is Status.FAILURE:
                self.reset_children()
                self._write(0)
                return status
            if status is Status.IDLE:
                raise runtime_error("A child node must never return IDLE")
            index += 1
            self._write(index)
        self.reset_children()
        self._write(0)
        return Status.SUCCESS

    def halt(self) -> None:
        super().halt()

    def _write(self, index: int) -> None:
        try:
            self.set_output(PORT, index, "int")
        except PortError:
            pass
