"""UnsetBlackboard (BT.CPP include/behaviortree_cpp/actions/unset_blackboard_node.h;
port `key`): removes the entry from the node's own scope (BT.CPP's `unset` does not
follow remapping), SUCCESS."""

from __future__ import annotations

from btverify.executor.builtin_leaf import BuiltinSyncAction
from btverify.executor.errors import runtime_error
from btverify.executor.node import PortError
from btverify.executor.status import Status
from btverify.executor.types import STRING_TYPE


class UnsetBlackboard(BuiltinSyncAction):
    def tick(self) -> Status:
        try:
            key = self.get_input("key", STRING_TYPE)
        except PortError:
            raise runtime_error("missing input port [key]") from None
        self.blackboard.unset(key)
        return Status.SUCCESS
