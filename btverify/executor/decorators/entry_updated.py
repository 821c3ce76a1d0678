"""SkipUnlessUpdated and WaitValueUpdate (BT.CPP src/decorators/updated_decorator.cpp,
`EntryUpdatedDecorator`; port `entry`, a key with or without braces).

While the child is RUNNING it is ticked again. Otherwise, if the entry's sequence id
changed since the node last looked (an entry written before the tree was built counts on
the first tick), the child is ticked; if not, or the entry does not exist, the result is
SKIPPED (SkipUnlessUpdated) or RUNNING (WaitValueUpdate) without ticking the child. The
node does not set itself RUNNING first. Quirk kept from BT.CPP: `halt` only forgets that
the child was running; it neither halts nor resets the child, nor itself (its parent
resets it), so a RUNNING child is left RUNNING and later resumed with onRunning.
"""

from __future__ import annotations

from btverify.executor.errors import logic_error
from btverify.executor.node import DecoratorNode
from btverify.executor.status import Status
from btverify.pointer import pointer_key


class EntryUpdated(DecoratorNode):
    if_not_updated = Status.SKIPPED

    def __init__(self, instance, context):
        super().__init__(instance, context)
        raw = self.ports.get("entry", "")
        if not raw:
            raise logic_error(f"Missing port 'entry' in {self.name}")
        key = pointer_key(raw)
        self.entry_key = raw if key is None else key
        self.sequence_id = 0
        self.child_running = False

    def tick(self) -> Status:
        if self.child_running:
            result = self.child.execute_tick()
            self.child_running = result is Status.RUNNING
            return result
        entry = self.blackboard.get_entry(self.entry_key)
        if entry is None:
            return self.if_not_updated
        previous, self.sequence_id = self.sequence_id, entry.sequence_id
        if previous == entry.sequence_id:
            return self.if_not_updated
        result = self.child.execute_tick()
        self.child_running = result is Status.RUNNING
        return result

    def halt(self) -> None:
        self.child_running = False


class SkipUnlessUpdated(EntryUpdated):
    if_not_updated = Status.SKIPPED


class WaitValueUpdate(EntryUpdated):
    if_not_updated = Status.RUNNING
