"""The questions a havoc control answers in one tick, shared by the compiler's model
(`btverify.compiler.controls.havoc`) and the executor's node
(`btverify.executor.controls.havoc`), which must ask them alike: each position of the
selection of children is "none" or "tick i" (`havoc_order`), and the tick's result is
one of `RESULTS`."""

from __future__ import annotations

from functools import lru_cache

from btverify.ir.expr import EnumSort

RESULTS = ("RUNNING", "SUCCESS", "FAILURE", "SKIPPED")
NOTHING = "none"


def tick_name(index: int) -> str:
    return f"tick {index}"


@lru_cache(maxsize=None)
def havoc_order(n: int) -> EnumSort:
    """The sort of one position of the selection of a havoc control with `n` children
    ("none" first: the value of a position that does not matter)."""
    return EnumSort(f"havoc_order_{n}", (NOTHING,) + tuple(tick_name(i) for i in range(n)))
