"""The node base classes: BT.CPP `TreeNode`, `ControlNode`, `DecoratorNode`
(src/tree_node.cpp, src/control_node.cpp, src/decorator_node.cpp).

`execute_tick` is BT.CPP's `executeTick`: pre-conditions (`_failureIf`, `_successIf`,
`_skipIf` while IDLE; `_while` while IDLE or RUNNING), else `tick()`; post-conditions on
SUCCESS/FAILURE (`_onSuccess`/`_onFailure`, then `_post`); the result is stored unless
it is SKIPPED. `halt_node` is `haltNode`: `halt()`, then the `_onHalted` script.

Ports follow `TreeNode::getInput` / `setOutput`: the raw value is the XML attribute, else
the manifest's default; `{key}` (or `{=}`) reads the blackboard entry, anything else is a
literal converted to the port's type.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping

from btverify.document import Location, PortDeclaration
from btverify.executor.blackboard import Blackboard
from btverify.executor.errors import EngineError, TickError, logic_error, runtime_error
from btverify.executor.events import StatusChange
from btverify.executor.runtime import Runtime
from btverify.executor.scripting import Script
from btverify.executor.status import Status
from btverify.executor.types import ConversionError, STRING_TYPE, cast, from_string
from btverify.instance import Instance
from btverify.pointer import remapped_key
from btverify.script.values import EMPTY

PRE_CONDITIONS = ("_failureIf", "_successIf", "_skipIf", "_while")


@dataclass
class NodeContext:
    """What the builder gives a node: the shared runtime, its blackboard scope, its raw
    port values (XML attributes), and its manifest's ports (None: no manifest known)."""

    runtime: Runtime
    blackboard: Blackboard
    ports: Mapping[str, str] = field(default_factory=dict)
    manifest: Mapping[str, PortDeclaration] | None = None


class PortError(Exception):
    """`getInput` / `setOutput` failed; the text is BT.CPP's."""


class TreeNode:
    """One node of the running tree. Subclasses define `tick()` and `halt()`."""

    def __init__(self, instance: Instance, context: NodeContext):
        self.instance = instance
        self.uid = instance.uid
        self.path = instance.path
        self.name = instance.name
        self.runtime = context.runtime
        self.blackboard = context.blackboard
        self.ports = dict(context.ports)
        self.manifest = context.manifest
        self.children: list[TreeNode] = []
        self._status = Status.IDLE
        location = instance.node.location
        self._scripts = {attribute: Script(code, location)
                         for attribute, code in instance.node.conditions}

    # --- status ---------------------------------------------------------------------

    @property
    def status(self) -> Status:
        return self._status

    def set_status(self, new: Status) -> None:
        """BT.CPP `setStatus`: IDLE is refused (use `reset_status`)."""
        if new is Status.IDLE:
            raise runtime_error(
                f"Node [{self.name}]: you are not allowed to set manually the status to "
                "IDLE. If you know what you are doing (?) use resetStatus() instead.")
        self._change(new)

    def reset_status(self) -> None:
        self._change(Status.IDLE)

    def _change(self, new: Status) -> None:
        old, self._status = self._status, new
        if old is not new:
            self.runtime.record(StatusChange(self.uid, self.path, old, new))

    @property
    def location(self) -> Location:
        return self.instance.node.location

    # --- ticking --------------------------------------------------------------------

    def execute_tick(self) -> Status:
        try:
            result = self._pre_condition()
            if result is None:
                result = self._tick_body()
            if result.completed:
                self._post_conditions(result)
            if result is not Status.SKIPPED:
                self.set_status(result)
            return result
        except EngineError as error:
            raise error.located(self.path, self.location)

    def tick(self) -> Status:
        raise NotImplementedError

    def _tick_body(self) -> Status:
        """What `execute_tick` runs when no pre-condition decided: `tick()` (leaves wrap
        it to record the callback)."""
        return self.tick()

    def halt(self) -> None:
        raise NotImplementedError

    def halt_node(self) -> None:
        """BT.CPP `haltNode`: `halt()`, then the `_onHalted` script."""
        self.halt()
        self._run_script("_onHalted")

    def _pre_condition(self) -> Status | None:
        for attribute in PRE_CONDITIONS:
            script = self._scripts.get(attribute)
            if script is None:
                continue
            if self._status is Status.IDLE:
                holds = script.holds(self.blackboard)
                if attribute == "_while":
                    if not holds:
                        return Status.SKIPPED
                elif holds:
                    return {"_failureIf": Status.FAILURE, "_successIf": Status.SUCCESS,
                            "_skipIf": Status.SKIPPED}[attribute]
            elif self._status is Status.RUNNING and attribute == "_while":
                if not script.holds(self.blackboard):
                    self.halt_node()
                    return Status.SKIPPED
        return None

    def _post_conditions(self, result: Status) -> None:
        self._run_script("_onSuccess" if result is Status.SUCCESS else "_onFailure")
        self._run_script("_post")

    def _run_script(self, attribute: str) -> None:
        script = self._scripts.get(attribute)
        if script is not None:
            script.run(self.blackboard)

    # --- ports ----------------------------------------------------------------------

    def _port_info(self, name: str) -> PortDeclaration | None:
        return (self.manifest or {}).get(name)

    def raw_port(self, name: str) -> str | None:
        """The XML value of port `name`, else the manifest's default, else None."""
        if name in self.ports:
            return self.ports[name]
        info = self._port_info(name)
        return info.default if info is not None else None

    def get_input(self, name: str, cpp_type: str | None = None) -> object:
        """BT.CPP `getInput<T>`, T = `cpp_type` (default: the port's declared type).
        Raises `PortError` where BT.CPP's Expected holds an error."""
        info = self._port_info(name)
        if cpp_type is None and info is not None:
            cpp_type = info.type
        raw = self.raw_port(name)
        if raw is None:
            raise PortError(f"getInput() of node '{self.path}' failed because nor the "
                            f"manifest or the XML contain the key: [{name}]")
        key = remapped_key(name, raw)
        try:
            if key is None:
                return from_string(raw, cpp_type)
            entry = self.blackboard.get_entry(key)
            if entry is not None and entry.value is not EMPTY:
                if cpp_type != STRING_TYPE and isinstance(entry.value, str):
                    return from_string(entry.value, cpp_type)
                return cast(entry.value, cpp_type)
        except ConversionError as error:
            raise PortError(f"getInput(): {error}") from None
        raise PortError(f"getInput() failed because it was unable to find the key [{key}] "
                        f"remapped to [{name}]")

    def set_output(self, name: str, value: object, cpp_type: str | None = None) -> None:
        """BT.CPP `setOutput`: write through the port's `{key}` into the blackboard."""
        raw = self.ports.get(name)
        if raw is None:
            raise PortError("setOutput() failed: NodeConfig::output_ports does not "
                            f"contain the key: [{name}]")
        key = remapped_key(name, raw)
        if key is None:
            raise PortError("setOutput requires a blackboard pointer. Use {}")
        info = self._port_info(name)
        self.blackboard.set(key, value, cpp_type or (info.type if info else None))

    def required_input(self, name: str, owner: str) -> object:
        """`get_input`, or BT.CPP's `Missing parameter [name] in <owner>` error."""
        try:
            return self.get_input(name)
        except PortError:
            raise runtime_error(f"Missing parameter [{name}] in {owner}") from None


class ControlNode(TreeNode):
    """BT.CPP `ControlNode`: children halted in index order on `halt`."""

    def halt(self) -> None:
        self.reset_children()
        self.reset_status()

    def halt_child(self, index: int) -> None:
        """BT.CPP `haltChild`: halt the child if RUNNING, then reset it to IDLE."""
        child = self.children[index]
        if child.status is Status.RUNNING:
            child.halt_node()
        child.reset_status()

    def reset_children(self) -> None:
        """BT.CPP `resetChildren`: `halt_child` for every child, child 0 first."""
        for index in range(len(self.children)):
            self.halt_child(index)

    def child_returned_idle(self) -> TickError:
        return logic_error(f"[{self.name}]: A children should not return IDLE")


class DecoratorNode(TreeNode):
    """BT.CPP `DecoratorNode`: one child, reset after the decorator's tick whenever it
    is left SUCCESS or FAILURE."""

    @property
    def child(self) -> TreeNode:
        return self.children[0]

    def execute_tick(self) -> Status:
        result = super().execute_tick()
        if self.child.status.completed:
            self.child.reset_status()
        return result

    def halt(self) -> None:
        self.reset_child()
        self.reset_status()

    def reset_child(self) -> None:
        """BT.CPP `resetChild`: halt the child if RUNNING, then set it IDLE."""
        if self.child.status is Status.RUNNING:
            self.child.halt_node()
        self.child.reset_status()

    def child_returned_idle(self) -> TickError:
        return logic_error(f"[{self.name}]: A children should not return IDLE")
