"""The readings of the robot some Nav2 decorators take, symbolically: each is a boolean
input `choice.<uid>` of the node, free in every tick it is read (any answer, every tick:
a sound over-approximation of the robot), in the order the executor asks them
(`btverify.executor.nav2.readings`)."""

from __future__ import annotations

from btverify.compiler.context import TickContext
from btverify.compiler.variables import Choice
from btverify.instance import Instance
from btverify.ir.expr import BOOL, Expr


def reading(c: TickContext, inst: Instance, question: str, g: Expr) -> Expr:
    """The answer to `question` for `inst`, read under `g`."""
    return c.input(Choice(inst.uid), BOOL, f"{question} ({inst.path})", g)
