"""Fallback and AsyncFallback (BT.CPP src/controls/fallback_node.cpp).

The mirror image of Sequence: FAILURE or SKIPPED moves to the next child, RUNNING is
resumed next time, the first SUCCESS resets every child and returns SUCCESS; after the
last child: resetChildren, FAILURE (SKIPPED if all were skipped). AsyncFallback yields
(wake-up, RUNNING) after a child that failed synchronously with children left.
Halt: index 0, resetChildren.
"""

from __future__ import annotations

from btverify.executor.controls.sequence import Sequence
from btverify.executor.status import Status


class Fallback(Sequence):
    stops_on = Status.SUCCESS
    moves_on = Status.FAILURE


class AsyncFallback(Fallback):
    asynchronous = True
