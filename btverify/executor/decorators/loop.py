"""LoopInt, LoopBool, LoopDouble, LoopString (BT.CPP include/behaviortree_cpp/
decorators/loop_node.h; ports `queue`, `value`, `if_empty` default SUCCESS).

A static queue (`queue="1;2;3"`) is parsed when the tree is built and copied each time
the node starts from IDLE; a `{key}` queue is the blackboard's list, consumed in place.
Each tick, if the child is not running, the next item is popped into `value`; with
nothing popped (and no running child) the result is `if_empty`. Otherwise the node sets
RUNNING, ticks the child, resets it if it completed, and returns FAILURE after a child
FAILURE, else RUNNING (also after SKIPPED, which uses up the item).
"""

from __future__ import annotations

from btverify.executor.errors import runtime_error
from btverify.executor.node import DecoratorNode, PortError
from btverify.executor.status import Status
from btverify.convert import split_string
from btverify.executor.types import ConversionError, from_string
from btverify.pointer import remapped_key


class Loop(DecoratorNode):
    """`item_type` is the C++ type of the queue items (set by the subclasses)."""

    item_type = "std::string"

    def __init__(self, instance, context):
        super().__init__(instance, context)
        raw = self.raw_port("queue") or ""
        self.static_queue: list | None = None
        if remapped_key("queue", raw) is None:
            try:
                self.static_queue = [from_string(item, self.item_type)
                                     for item in split_string(raw)]
            except ConversionError as error:
                raise runtime_error(str(error)) from None
        self.current: list = []
        self.child_running = False

    def tick(self) -> Status:
        popped = False
        if self.status is Status.IDLE:
            self.child_running = False
            if self.static_queue is not None:
                self.current = list(self.static_queue)
        if not self.child_running:
            if self.static_queue is None:
                self.current = self._blackboard_queue()
            if self.current:
                value = self.current.pop(0)
                popped = True
                self.set_output("value", value, self.item_type)
        if not popped and not self.child_running:
            try:
                return self.get_input("if_empty")
            except PortError as error:
                raise runtime_error(str(error)) from None
        if self.status is Status.IDLE:
            self.set_status(Status.RUNNING)
        result = self.child.execute_tick()
        self.child_running = result is Status.RUNNING
        if result.completed:
            self.reset_child()
        return Status.FAILURE if result is Status.FAILURE else Status.RUNNING

    def _blackboard_queue(self) -> list:
        key = remapped_key("queue", self.raw_port("queue") or "")
        entry = self.blackboard.get_entry(key) if key is not None else None
        if entry is None or not isinstance(entry.value, list):
            return []
        return entry.value


class LoopInt(Loop):
    item_type = "int"


class LoopBool(Loop):
    item_type = "bool"


class LoopDouble(Loop):
    item_type = "double"


class LoopString(Loop):
    item_type = "std::string"
