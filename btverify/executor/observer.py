"""What each node of a running executor did in the last tick, observed from outside.

`EventObserver(executor)` wraps every node's `execute_tick` and `halt_node` and records,
until `clear()`, which nodes were ticked, started (ticked while IDLE), halted while
RUNNING, and what each returned last: the events the compiled system observes
(`ticked`, `started`, `halted`, `returned`), for replay and the differential tests.
`after_node`, when set, is called each time a node's tick or halt returns (replay reads
the values a tick passes through with it).
"""

from __future__ import annotations


class EventObserver:
    """Per tick: `ticked`, `started`, `halted` (uids) and `returned` (uid -> status)."""

    def __init__(self, executor):
        self.after_node = None
        self.ticked: set[int] = set()
        self.started: set[int] = set()
        self.halted: set[int] = set()
        self.returned: dict[int, str] = {}
        for node in executor.nodes:
            self._wrap(node)

    def clear(self) -> None:
        self.ticked, self.started, self.halted, self.returned = set(), set(), set(), {}

    def _wrap(self, node) -> None:
        execute_tick, halt_node = node.execute_tick, node.halt_node

        def ticked():
            self.ticked.add(node.uid)
            if node.status.name == "IDLE":
                self.started.add(node.uid)
            result = execute_tick()
            self.returned[node.uid] = result.name
            if self.after_node is not None:
                self.after_node()
            return result

        def halted():
            if node.status.name == "RUNNING":
                self.halted.add(node.uid)
            halt_node()
            if self.after_node is not None:
                self.after_node()

        node.execute_tick, node.halt_node = ticked, halted
