"""ReactiveFallback (BT.CPP src/controls/reactive_fallback.cpp).

Every tick starts at child 0. FAILURE: next child. SKIPPED: reset that child, next.
RUNNING at child i: halt every other child in index order and return RUNNING. SUCCESS:
resetChildren (a later RUNNING child is halted), SUCCESS. After the last child:
resetChildren; SKIPPED if all were skipped, else FAILURE.
"""

from __future__ import annotations

from btverify.executor.controls.reactive_sequence import ReactiveSequence
from btverify.executor.status import Status


class ReactiveFallback(ReactiveSequence):
    stops_on = Status.SUCCESS
    moves_on = Status.FAILURE
