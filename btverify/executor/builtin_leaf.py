"""Base classes of the builtin leaves (BT.CPP `SyncActionNode`, `ConditionNode`).

Unlike custom leaves they record no callback events: the golden traces show only the
status change of a builtin leaf, straight from IDLE to its result.
"""

from __future__ import annotations

from btverify.executor.errors import logic_error
from btverify.executor.leaves import ConditionNode
from btverify.executor.node import TreeNode
from btverify.executor.status import Status


class BuiltinSyncAction(TreeNode):
    """BT.CPP `SyncActionNode`: returning RUNNING throws; halt resets the status."""

    def execute_tick(self) -> Status:
        result = super().execute_tick()
        if result is Status.RUNNING:
            raise logic_error("SyncActionNode MUST never return RUNNING").located(
                self.path, self.location)
        return result

    def halt(self) -> None:
        self.reset_status()


class BuiltinCondition(TreeNode):
    """BT.CPP `ConditionNode`: halt resets the status."""

    def halt(self) -> None:
        self.reset_status()


def is_condition(node: TreeNode) -> bool:
    """Whether `node` is a condition (BT.CPP `NodeType::CONDITION`), built-in or custom."""
    return isinstance(node, (ConditionNode, BuiltinCondition))
