"""Time as Nav2's rate-limited nodes measure it, shared by their executor class and
their compiler model so that both decide "has the period passed" alike.

RateController (nav2_behavior_tree/plugins/decorator/rate_controller.cpp) computes the
elapsed time with `std::chrono::duration<float>` (nanoseconds converted to a `float`
number of seconds, in float arithmetic) and compares it with the period `1.0 / hz` as a
double. The tree is ticked every tick period of the spec, and ticks take no time, so
the elapsed time is a whole number of tick periods.
"""

from __future__ import annotations

import math
import struct


def _float32(value: float) -> float:
    return struct.unpack("f", struct.pack("f", value))[0]


def period_elapsed(elapsed_ms: float, hz: float) -> bool:
    """`seconds.count() >= 1.0 / hz` for an elapsed time of `elapsed_ms`."""
    if hz == 0:
        return False
    seconds = _float32(_float32(round(elapsed_ms * 1e6)) / _float32(1e9))
    return seconds >= 1.0 / hz


def ticks_per_period(hz: float, tick_period_ms: int) -> int:
    """The fewest whole tick periods after which `period_elapsed` holds (hz > 0)."""
    ticks = max(0, math.floor(1000.0 / hz / tick_period_ms) - 1)
    while not period_elapsed(ticks * tick_period_ms, hz):
        ticks += 1
    return ticks
