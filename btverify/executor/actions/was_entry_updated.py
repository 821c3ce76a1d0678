"""WasEntryUpdated (BT.CPP src/actions/updated_action.cpp; port `entry`, a key with
or without braces): SUCCESS if the entry's sequence id changed since this node last
looked (any write counts, even of the same value; a write before the tree was built
counts on the first tick), else FAILURE; FAILURE if the entry does not exist."""

from __future__ import annotations

from btverify.executor.builtin_leaf import BuiltinSyncAction
from btverify.executor.errors import logic_error
from btverify.executor.status import Status
from btverify.pointer import pointer_key


class WasEntryUpdated(BuiltinSyncAction):
    def __init__(self, instance, context):
        super().__init__(instance, context)
        raw = self.ports.get("entry", "")
        if not raw:
            raise logic_error(f"Missing port 'entry' in {self.name}")
        key = pointer_key(raw)
        self.entry_key = raw if key is None else key
        self.sequence_id = 0

    def tick(self) -> Status:
        entry = self.blackboard.get_entry(self.entry_key)
        if entry is None:
            return Status.FAILURE
        previous, self.sequence_id = self.sequence_id, entry.sequence_id
        return Status.SUCCESS if previous != entry.sequence_id else Status.FAILURE
