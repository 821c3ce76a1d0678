"""Virtual time for the wall-clock nodes (Delay, Timeout, Sleep).

BT.CPP runs their timers on a `TimerQueue` thread (include/behaviortree_cpp/utils/
timer_queue.h). Here time only moves when the caller says so: a tick takes no time, and
`advance(ms)` between ticks fires, in deadline order, every timer that falls due. A timer
callback may change the tree (a Timeout halting its child); the executor records what it
does as the events that happened before the next tick.
"""

from __future__ import annotations

import heapq
import itertools
from typing import Callable


class Clock:
    """Milliseconds since the start; timers fire only inside `advance`."""

    def __init__(self, now_ms: float = 0.0):
        self.now_ms = float(now_ms)
        self._queue: list[tuple[float, int, Callable[[], None]]] = []
        self._cancelled: set[int] = set()
        self._ids = itertools.count(1)

    def add_timer(self, delay_ms: float, callback: Callable[[], None]) -> int:
        """Schedule `callback` at now + `delay_ms`; returns an id for `cancel`."""
        timer_id = next(self._ids)
        heapq.heappush(self._queue, (self.now_ms + float(delay_ms), timer_id, callback))
        return timer_id

    def cancel(self, timer_id: int | None) -> None:
        """Cancel a pending timer (no effect if it fired or is unknown)."""
        if timer_id is not None:
            self._cancelled.add(timer_id)

    def advance(self, ms: float) -> None:
        """Move time forward by `ms`, firing the timers that fall due, earliest first."""
        target = self.now_ms + float(ms)
        while self._queue and self._queue[0][0] <= target:
            deadline, timer_id, callback = heapq.heappop(self._queue)
            self.now_ms = max(self.now_ms, deadline)
            if timer_id in self._cancelled:
                self._cancelled.discard(timer_id)
                continue
            callback()
        self.now_ms = target
