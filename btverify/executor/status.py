"""Node statuses: the executor's name for `btverify.status` (which sits below the
executor so that `btverify.convert` can read a `BT::NodeStatus` without importing it)."""

from btverify.status import Status

__all__ = ["Status"]
