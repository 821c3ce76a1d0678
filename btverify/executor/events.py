"""What a tick did, in the order it happened, and what it left behind.

`StatusChange` is BT.CPP's status-change signal (`TreeNode::setStatus` /
`resetStatus` when the status really changes); `Callback` is a leaf callback
(`tick()`, `onStart()`, `onRunning()`, `onHalted()`) with its result and the blackboard
entries it wrote. A `TickRecord` is one call of `Executor.tick()` or `Executor.halt()`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping, Union

from btverify.executor.errors import TickError
from btverify.executor.status import Status


@dataclass(frozen=True)
class StatusChange:
    uid: int
    path: str
    old: Status
    new: Status


@dataclass(frozen=True)
class Callback:
    """`name` is "tick", "onStart", "onRunning" or "onHalted" (the last has no result)."""

    uid: int
    path: str
    name: str
    result: Status | None = None
    written: tuple[tuple[str, object], ...] = ()
    write_errors: tuple[str, ...] = ()


Event = Union[StatusChange, Callback]


@dataclass
class TickRecord:
    """One step.

    `root`: what the call returned (None when it threw: then `error` is set).
    `events_before`: what timers did between the previous step and this one.
    `events`: status changes and callbacks of this step, interleaved in order;
    `callbacks`: the callbacks alone. `statuses`: every node's status by uid afterwards;
    `paths`: uid -> path, to read `statuses` by path. `blackboard`: the root
    blackboard afterwards (faithful values: a bool stays a bool).
    """

    root: Status | None
    events_before: list[Event] = field(default_factory=list)
    events: list[Event] = field(default_factory=list)
    statuses: Mapping[int, Status] = field(default_factory=dict)
    paths: Mapping[int, str] = field(default_factory=dict)
    blackboard: Mapping[str, object] = field(default_factory=dict)
    error: TickError | None = None

    @property
    def callbacks(self) -> list[Callback]:
        return [event for event in self.events if isinstance(event, Callback)]

    def status_of(self, path: str) -> Status:
        """The status of the node at `path` after this step (KeyError if no such node)."""
        for uid, node_path in self.paths.items():
            if node_path == path:
                return self.statuses[uid]
        raise KeyError(path)
