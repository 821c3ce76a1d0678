"""Custom leaves in Python, shaped like BT.CPP's leaf classes (src/action_node.cpp,
src/condition_node.cpp), and the `LeafFactory` that maps node IDs to them.

Subclass one of:

* `ConditionNode`: define `tick() -> Status` (BT.CPP `ConditionNode`/`SimpleConditionNode`:
  status goes straight from IDLE to the result; RUNNING is accepted);
* `SyncActionNode`: define `tick()`; returning RUNNING is an error, as in BT.CPP;
  `SimpleActionNode` is BT.CPP's `SimpleActionNode` (what `register_simple_action`
  builds): it goes RUNNING before calling `tick()`;
* `StatefulActionNode`: define `on_start()`, `on_running()`, `on_halted()`.

A leaf reads and writes through its ports (`get_input`, `set_output`) or directly on
its blackboard scope (`write`). Every callback is recorded as a `Callback` event with
the result and the entries written during it.
"""

from __future__ import annotations

from typing import Callable, Mapping

from btverify.executor.errors import EngineError, logic_error
from btverify.executor.events import Callback
from btverify.executor.node import NodeContext, TreeNode
from btverify.executor.status import Status
from btverify.instance import Instance

LeafConstructor = Callable[[Instance, NodeContext], TreeNode]


class LeafNode(TreeNode):
    """Shared by the leaf classes: callback recording and blackboard writes."""

    def __init__(self, instance: Instance, context: NodeContext):
        super().__init__(instance, context)
        self._written: list[tuple[str, object]] = []
        self._write_errors: list[str] = []

    def write(self, key: str, value: object) -> None:
        """Write `key` on this node's blackboard scope (BT.CPP `Blackboard::set`, typed
        as the binding types Python values). A refused write is reported in the
        callback's `write_errors`, as the golden-trace harness reports it."""
        self._written.append((key, value))
        try:
            self.blackboard.set(key, value)
        except EngineError as error:
            self._write_errors.append(f"{key}: {error.message}")

    def set_output(self, name: str, value: object, cpp_type: str | None = None) -> None:
        super().set_output(name, value, cpp_type)
        self._written.append((name, value))

    def _callback(self, name: str, method: Callable[[], Status | None]) -> Status | None:
        self._written, self._write_errors = [], []
        result = method()
        self.runtime.record(Callback(self.uid, self.path, name, result, tuple(self._written),
                                     tuple(self._write_errors)))
        return result

    def halt(self) -> None:
        self.reset_status()


class ConditionNode(LeafNode):
    """BT.CPP `ConditionNode`: subclasses define `tick()`."""

    def _tick_body(self) -> Status:
        return self._callback("tick", self.tick)


class SyncActionNode(LeafNode):
    """BT.CPP `SyncActionNode`: subclasses define `tick()`, which must complete."""

    def _tick_body(self) -> Status:
        return self._callback("tick", self.tick)

    def execute_tick(self) -> Status:
        result = super().execute_tick()
        if result is Status.RUNNING:
            raise logic_error("SyncActionNode MUST never return RUNNING").located(
                self.path, self.location)
        return result


class SimpleActionNode(SyncActionNode):
    """BT.CPP `SimpleActionNode` (what the binding's `register_simple_action` builds):
    set RUNNING before the callback when IDLE, and store the result right after it
    (so a SKIPPED result is stored, as BT.CPP's `setStatus` there does)."""

    def _tick_body(self) -> Status:
        previous = self.status
        if previous is Status.IDLE:
            self.set_status(Status.RUNNING)
            previous = Status.RUNNING
        result = self._callback("tick", self.tick)
        if result is not previous:
            self.set_status(result)
        return result


class StatefulActionNode(LeafNode):
    """BT.CPP `StatefulActionNode`: `on_start` from IDLE, `on_running` while RUNNING;
    ticked while it still holds SUCCESS/FAILURE it returns that, calling nothing."""

    def on_start(self) -> Status:
        raise NotImplementedError

    def on_running(self) -> Status:
        raise NotImplementedError

    def on_halted(self) -> None:
        raise NotImplementedError

    def tick(self) -> Status:
        previous = self.status
        if previous is Status.IDLE:
            result = self._callback("onStart", self.on_start)
            if result is Status.IDLE:
                raise logic_error("StatefulActionNode::onStart() must not return IDLE")
            return result
        if previous is Status.RUNNING:
            result = self._callback("onRunning", self.on_running)
            if result is Status.IDLE:
                raise logic_error("StatefulActionNode::onRunning() must not return IDLE")
            return result
        return previous

    def halt(self) -> None:
        if self.status is Status.RUNNING:
            self._callback("onHalted", self.on_halted)
        self.reset_status()


class LeafFactory:
    """Node ID -> constructor `(instance, context) -> TreeNode` of a custom leaf, and
    the oracle (if any) that answers the nodes' nondeterministic questions (the
    executor's `Runtime.oracle`)."""

    def __init__(self, constructors: Mapping[str, LeafConstructor] | None = None,
                 oracle: object | None = None):
        self._constructors: dict[str, LeafConstructor] = dict(constructors or {})
        self.oracle = oracle

    def register(self, node_id: str, constructor: LeafConstructor) -> None:
        self._constructors[node_id] = constructor

    def get(self, node_id: str) -> LeafConstructor | None:
        return self._constructors.get(node_id)

    def __contains__(self, node_id: str) -> bool:
        return node_id in self._constructors
