"""The reference executor: a tree built as BT.CPP 4.8.2 builds it, ticked as
`Tree::tickExactlyOnce` / `Tree::tickOnce` tick it (src/behavior_tree.cpp,
`Tree::tickRoot`), halted as `Tree::haltTree` halts it.

* `tick("exactly_once")`: one `executeTick` of the root; `tick("once")`: then, while
  the result is RUNNING and the wake-up signal is raised, the root is ticked again
  inside the same step. A completed result resets the root only (docs/semantics/SEMANTICS.md §1.1).
* An engine exception aborts the step: statuses stay as they were; the record holds
  the error and no root status (docs/semantics/SEMANTICS.md §1.5).
* `advance(ms)` moves the virtual clock; what timers do then (a Timeout halting its
  child) is reported as `events_before` of the next step.
* `halt()`: the root's `haltNode`, then `haltNode` of every node in uid order (so
  every `_onHalted` script runs, twice on nodes that were RUNNING), then the root reset.
"""

from __future__ import annotations

from btverify.executor.blackboard import Blackboard
from btverify.executor.build import TreeBuilder
from btverify.executor.clock import Clock
from btverify.executor.errors import TickError
from btverify.executor.events import TickRecord
from btverify.executor.leaves import LeafFactory
from btverify.executor.node import TreeNode
from btverify.executor.runtime import Runtime
from btverify.executor.status import Status
from btverify.instance import InstanceTree

TICK_MODES = ("exactly_once", "once")


class Executor:
    """Runs one `InstanceTree`. `leaves` builds the custom nodes; `clock` (default: a
    new one at 0 ms) drives Delay/Timeout/Sleep; `blackboard` is the root blackboard
    (written before the tree is built, as BT.CPP's `createTree(id, blackboard)`).
    Building raises `CreationError` where BT.CPP's `createTree` throws."""

    def __init__(self, tree: InstanceTree, leaves: LeafFactory | None = None,
                 clock: Clock | None = None, blackboard: Blackboard | None = None):
        self.tree = tree
        self.clock = clock or Clock()
        self.runtime = Runtime(self.clock, oracle=leaves.oracle if leaves else None)
        self.root_blackboard = blackboard if blackboard is not None else Blackboard()
        self.nodes: list[TreeNode] = TreeBuilder(
            tree, leaves or LeafFactory(), self.runtime, self.root_blackboard).build()
        self.runtime.take_events()
        self.steps = 0

    @property
    def root(self) -> TreeNode:
        return self.nodes[0]

    def node(self, uid: int) -> TreeNode:
        return self.nodes[uid - 1]

    def status(self, uid: int) -> Status:
        return self.node(uid).status

    def blackboard(self, scope: int = 0) -> Blackboard:
        """The root blackboard (0) or the scope of the SubTree instance with that uid."""
        if scope == 0:
            return self.root_blackboard
        return self.node(scope).children[0].blackboard

    def advance(self, ms: float) -> None:
        """Let `ms` of virtual time pass before the next step (timers may fire)."""
        self.clock.advance(ms)

    def tick(self, mode: str = "exactly_once") -> TickRecord:
        if mode not in TICK_MODES:
            raise ValueError(f"tick mode must be one of {TICK_MODES}, not {mode!r}")
        before = self.runtime.take_events()
        self.steps += 1
        self.runtime.tick_number = self.steps
        result: Status | None = None
        error: TickError | None = None
        try:
            result = self.root.execute_tick()
            while (mode == "once" and result is Status.RUNNING
                   and self.runtime.consume_wake_up()):
                result = self.root.execute_tick()
            if result.completed:
                self.root.reset_status()
        except TickError as raised:
            result, error = None, raised
        return self._record(result, before, error)

    def halt(self) -> TickRecord:
        """BT.CPP `Tree::haltTree`."""
        before = self.runtime.take_events()
        error: TickError | None = None
        try:
            self.root.halt_node()
            for node in self.nodes:
                node.halt_node()
            self.root.reset_status()
        except TickError as raised:
            error = raised
        return self._record(None, before, error)

    def _record(self, result: Status | None, before: list, error: TickError | None
                ) -> TickRecord:
        return TickRecord(
            root=result, events_before=before, events=self.runtime.take_events(),
            statuses={node.uid: node.status for node in self.nodes},
            paths={node.uid: node.path for node in self.nodes},
            blackboard=self.root_blackboard.snapshot(), error=error)
