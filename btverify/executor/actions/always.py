"""AlwaysSuccess and AlwaysFailure (BT.CPP include/behaviortree_cpp/actions/
always_success_node.h, always_failure_node.h): synchronous actions that return
SUCCESS / FAILURE (IDLE -> result directly)."""

from __future__ import annotations

from btverify.executor.builtin_leaf import BuiltinSyncAction
from btverify.executor.status import Status


class AlwaysSuccess(BuiltinSyncAction):
    def tick(self) -> Status:
        return Status.SUCCESS


class AlwaysFailure(BuiltinSyncAction):
    def tick(self) -> Status:
        return Status.FAILURE
