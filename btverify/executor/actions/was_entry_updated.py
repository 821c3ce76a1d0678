"""WasEntryUpdated (BT.CPP src/actions/updated_action.cpp; port `entry`, a key with
or without braces): SUCCESS if the entry's sequence id changed since this node last
looked (any write counts, even of the same value; a write before the tree was built
counts on the first tick), else FAILURE; FAILURE if the entry does not exist."""

from __future__ import annotations

from btverify.executor.builtin_leaf import BuiltinSyncAction
from btverify.executor.errors import logic_error
from btverify.executor.status import Status


class WasEntryUpdated(BuiltinSyncAction):
    def __init__(self, instance, context):
        super().__init__(instance, context)
        raw = self.ports.get("entry", "")
        if not raw:
            raise logic_error(f"Missing port 'entry' in {self.name}")
        stripped = raw.strip(" ")
        is_pointer = len(stripped) >= 3 and stripped[0] == "{" and stripped[-1] == "}"
        self.entry_key = stripped[1:-1] if is_pointer else raw
        self.sequence_id = 0

    def tick(self) -> Status:
        entry = self.blackboard.get_entry(self.entry_key)
        if entry is None:
            return Status.FAILURE
        previous, self.sequence_id = self.sequence_id, entry.sequence_id
        return Status.SUCCESS if previous != entry.sequence_id else Status.FAILURE
