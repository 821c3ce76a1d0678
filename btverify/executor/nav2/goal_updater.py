"""GoalUpdater (Nav2 nav2_behavior_tree/plugins/decorator/goal_updater_node.cpp): main
d64b6164 (ports `output_goal` and `output_goals`) and Humble 4cefd255 (`output_goal`
only), which differ only in that.

Every tick writes to each of its output ports that points at an entry (`{key}`; a
missing or literal port is a `setOutput` that fails, and Nav2 ignores it) the goal it
chose: the input goal, or the last goal received on the goal_update topic when that
one is newer. Which goal that is, and its value, is the robot's: the oracle writes any
value (`oracle.write`, as for a leaf without a model). Then the child is ticked and
its status returned. No memory modelled; halt: DecoratorNode::halt (no override).
"""

from __future__ import annotations

from btverify.executor.errors import runtime_error
from btverify.executor.node import DecoratorNode
from btverify.executor.status import Status
from btverify.pointer import remapped_key

OUTPUTS_MAIN = ("output_goal", "output_goals")
OUTPUTS_HUMBLE = ("output_goal",)


class GoalUpdater(DecoratorNode):
    outputs = OUTPUTS_MAIN

    def tick(self) -> Status:
        for port in self.outputs:
            raw = self.ports.get(port)
            if raw is not None and remapped_key(port, raw) is not None:
                self.set_output(port, self._received(port))
        return self.child.execute_tick()

    def _received(self, port: str) -> object:
        oracle = self.runtime.oracle
        if oracle is None:
            raise runtime_error(f"{self.name}: nothing answers the goal received for "
                                f"{port} (run the tree with an oracle)")
        return oracle.write(self.instance, port)

    def halt(self) -> None:
        """DecoratorNode::halt: the child is halted."""
        super().halt()


class GoalUpdaterHumble(GoalUpdater):
    outputs = OUTPUTS_HUMBLE
