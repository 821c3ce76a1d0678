"""Node statuses (BT.CPP `NodeStatus`, include/behaviortree_cpp/basic_types.h).

SKIPPED is only ever *returned*: `TreeNode.execute_tick` never stores it, so a node that
returns SKIPPED keeps the status it had.
"""

from __future__ import annotations

import enum


class Status(enum.Enum):
    IDLE = "IDLE"
    RUNNING = "RUNNING"
    SUCCESS = "SUCCESS"
    FAILURE = "FAILURE"
    SKIPPED = "SKIPPED"

    @property
    def completed(self) -> bool:
        """BT.CPP `isStatusCompleted`: SUCCESS or FAILURE."""
        return self in (Status.SUCCESS, Status.FAILURE)

    @classmethod
    def parse(cls, text: str) -> "Status":
        """BT.CPP `convertFromString<NodeStatus>`; ValueError on anything else."""
        try:
            return cls(text)
        except ValueError:
            raise ValueError(f"Cannot convert this to NodeStatus: {text}") from None

    def __str__(self) -> str:
        return self.value
