"""What BehaviorTree.CPP 4.8.2 makes of the counts in numeric ports, shared by the
executor and the compiler.

* Parallel's `success_count` / `failure_count` and ParallelAll's `max_failures`
  (src/controls/parallel_node.cpp `successThreshold`, parallel_all_node.cpp
  `setFailureThreshold`): a negative t counts from the end, `children + t + 1`, and
  is clamped at 0 (`failure_count="-4"` with 2 children is 0).
* Repeat's `num_cycles` and RetryUntilSuccessful's `num_attempts`
  (src/decorators/repeat_node.cpp, retry_node.cpp): a cycle remains while
  `count < limit || limit == -1`, so -1 is forever and any other negative count runs
  no cycle at all.
"""

from __future__ import annotations

FOREVER = -1


def parallel_threshold(value: int, children: int) -> int:
    """A threshold port as a number of children."""
    return max(children + value + 1, 0) if value < 0 else value


def loops_forever(limit: int) -> bool:
    return limit == FOREVER


def cycles_remain(count: int, limit: int) -> bool:
    """Whether Repeat / Retry starts another cycle after `count` counted results."""
    return count < limit or loops_forever(limit)


def counted_cycles(limit: int) -> int:
    """How many cycles a limit that is not forever allows (a negative one: none)."""
    return max(limit, 0)
