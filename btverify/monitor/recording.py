"""A recorded run of a behaviour tree: the status changes a logger saw, cut into ticks.

BehaviorTree.CPP's loggers (`StatusChangeLogger`: FileLogger2, Nav2's RosTopicLogger)
record a node only when its status changes, with a timestamp, and nothing marks where
one tick ends. `ticks(recording, period_ms)` therefore cuts the changes into *bursts*
(a pause longer than half the tick period separates two), and numbers each burst by
its time since the first one, in tick periods: a tick in which no status changed (every
running node still running) leaves no trace, but keeps its number. Tick 1 is the tick
of the first recorded change. A recording whose bursts do not fit the period (two in
one tick period) is refused: give the period the robot ticks at (`--tick-ms`).
A Nav2 log marks ticks itself (one message per tick with changes): its `bursts` are
given and only numbered.
"""

from __future__ import annotations

from dataclasses import dataclass

from btverify.document import Location
from btverify.errors import InputError

STATUSES = ("IDLE", "RUNNING", "SUCCESS", "FAILURE", "SKIPPED")


@dataclass(frozen=True)
class Change:
    """Node `uid` (BT.CPP `TreeNode::UID()`) changed to `status` at `time_us`; `name` is
    the node's name where the log gives it."""

    time_us: int
    uid: int
    status: str
    name: str = ""


@dataclass(frozen=True)
class Recording:
    """`tree_xml`: the tree as the logger wrote it (FileLogger2), else None; `bursts`:
    the changes already grouped by tick when the log says so, else one group."""

    path: str
    format: str
    bursts: tuple[tuple[Change, ...], ...]
    tree_xml: bytes | None = None
    grouped: bool = False


def ticks(recording: Recording, period_ms: int) -> list[tuple[Change, ...]]:
    """The changes of each tick, tick 1 first (see the module docstring)."""
    period = period_ms * 1000
    bursts = list(recording.bursts) if recording.grouped else _bursts(recording, period)
    bursts = [b for b in bursts if b]
    if not bursts:
        return []
    first = bursts[0][0].time_us
    numbered: dict[int, tuple[Change, ...]] = {}
    for burst in bursts:
        tick = 1 + round((burst[0].time_us - first) / period)
        if tick in numbered:
            raise InputError(
                f"two groups of status changes {burst[0].time_us - first} us after the "
                f"first fall in tick {tick} of {period_ms} ms",
                Location(recording.path, 1),
                hint="give the period the tree was ticked at (--tick-ms); the spec says "
                     f"{period_ms} ms")
        numbered[tick] = burst
    return [numbered.get(t, ()) for t in range(1, max(numbered) + 1)]


def _bursts(recording: Recording, period: int) -> list[tuple[Change, ...]]:
    changes = sorted((c for burst in recording.bursts for c in burst),
                     key=lambda c: c.time_us)
    bursts: list[list[Change]] = []
    for change in changes:
        if not bursts or change.time_us - bursts[-1][-1].time_us > period // 2:
            bursts.append([])
        bursts[-1].append(change)
    return [tuple(b) for b in bursts]
