"""A recorded run of a behaviour tree: the status changes a logger saw, cut into ticks.

BehaviorTree.CPP's loggers (`StatusChangeLogger`: FileLogger2, Nav2's RosTopicLogger)
record a node only when its status changes, with a timestamp, and nothing marks where
one tick ends. `ticks(recording, period_ms)` therefore cuts the changes into *bursts*
(a pause longer than half the tick period separates two), and numbers each burst by
its time since the first one, in tick periods: a tick in which no status changed (every
running node still running) leaves no trace, but keeps its number. Tick 1 is the tick
of the first recorded change. A tick that starts late (a loaded machine) lies between
two numbers: each burst takes the number just below or just above its time, the
choice that keeps the numbers increasing and is nearest to the times in all (so a
late tick followed by one on time is not read as two ticks in one period). A recording
whose bursts cannot be numbered so (more bursts than periods) is refused: give the
period the robot ticks at (`--tick-ms`).
A Nav2 log marks ticks itself (one message per tick with changes): its `bursts` are
given and only numbered.
"""

from __future__ import annotations

import math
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
    numbers = _numbers([(b[0].time_us - first) / period for b in bursts])
    if numbers is None:
        raise InputError(
            f"{len(bursts)} groups of status changes do not fit ticks of {period_ms} ms "
            "(two would share a tick)", Location(recording.path, 1),
            hint="give the period the tree was ticked at (--tick-ms); the spec says "
                 f"{period_ms} ms")
    numbered = dict(zip(numbers, bursts))
    return [numbered.get(t, ()) for t in range(1, numbers[-1] + 1)]


def _numbers(offsets: list[float]) -> list[int] | None:
    """Tick numbers for bursts at `offsets` (in periods since the first burst, which is
    tick 1): strictly increasing, each 1 + the whole number just below or above its
    offset (the offset itself when whole), with the least total distance from 1 +
    offset; None if there are none. Dynamic programming over each burst's two choices."""
    costs = {1: 0.0}
    steps: list[dict[int, int]] = []
    for offset in offsets[1:]:
        back: dict[int, int] = {}
        reached: dict[int, float] = {}
        for number in {math.floor(offset) + 1, math.ceil(offset) + 1}:
            earlier = [previous for previous in costs if previous < number]
            if earlier:
                previous = min(earlier, key=costs.__getitem__)
                back[number] = previous
                reached[number] = costs[previous] + abs(offset + 1 - number)
        if not reached:
            return None
        costs = reached
        steps.append(back)
    number = min(costs, key=costs.__getitem__)
    chosen = [number]
    for back in reversed(steps):
        number = back[number]
        chosen.append(number)
    return chosen[::-1]


def _bursts(recording: Recording, period: int) -> list[tuple[Change, ...]]:
    changes = sorted((c for burst in recording.bursts for c in burst),
                     key=lambda c: c.time_us)
    bursts: list[list[Change]] = []
    for change in changes:
        if not bursts or change.time_us - bursts[-1][-1].time_us > period // 2:
            bursts.append([])
        bursts[-1].append(change)
    return [tuple(b) for b in bursts]
