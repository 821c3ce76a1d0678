"""What every node of one running tree shares: the clock, the wake-up signal, the
event log the executor reads after each step, and the oracle that answers the readings
of the robot some Nav2 decorators take (distance travelled, speed, goal updates, path
length: `btverify.executor.nav2.readings`), None when nothing answers them.

The wake-up signal is BT.CPP's `WakeUpSignal` (include/behaviortree_cpp/utils/
wakeup_signal.hpp): `emit` raises it and it stays raised until `consume` (the re-tick
loop of `tickOnce`) takes it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from btverify.executor.clock import Clock
from btverify.executor.events import Event


@dataclass
class Runtime:
    clock: Clock
    tick_number: int = 0
    events: list[Event] = field(default_factory=list)
    wake_up_pending: bool = False
    oracle: object | None = None

    def record(self, event: Event) -> None:
        self.events.append(event)

    def take_events(self) -> list[Event]:
        """The events since the last call, emptying the log."""
        events, self.events = self.events, []
        return events

    def emit_wake_up(self) -> None:
        self.wake_up_pending = True

    def consume_wake_up(self) -> bool:
        pending, self.wake_up_pending = self.wake_up_pending, False
        return pending
