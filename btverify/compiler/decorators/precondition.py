"""Precondition (BT.CPP include/behaviortree_cpp/decorators/script_precondition.h).

If the child is not running and the `if` script is false, return `else` (default
FAILURE) without ticking the child; otherwise tick the child, and do not evaluate `if`
again until the child completes. Halting does not clear the "child running" memory (a
BT.CPP quirk), so after a halt the child runs again without the check.
"""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext
from btverify.errors import InputError
from btverify.instance import Instance
from btverify.ir.expr import Expr

_RESULTS = ("SUCCESS", "FAILURE", "RUNNING", "SKIPPED")


class PreconditionCompiler(NodeCompiler):
    source = "include/behaviortree_cpp/decorators/script_precondition.h"

    def declare(self, c: TickContext, inst: Instance) -> None:
        c.bool_state(inst, "children_running", "child running")

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        m = c.m
        otherwise = (inst.node.port("else") or "FAILURE").strip()
        if otherwise not in _RESULTS:
            raise InputError(f"Precondition: else=\"{otherwise}\" is not a status",
                             inst.node.location, hint="use SUCCESS, FAILURE, RUNNING or SKIPPED")
        script = inst.node.port("if")
        if script is None:
            raise InputError("Precondition needs the port if", inst.node.location)
        flag = f"children_running.{inst.uid}"
        running = c.get(flag)
        check = m.and_(g, m.not_(running))
        holds = c.scripts.run_condition(inst, script, check)
        ticks = m.and_(g, m.or_(running, holds))
        c.set(flag, m.TRUE, ticks)
        result = c.tick(inst.children[0], ticks)
        completed = m.and_(ticks, c.is_(result, "SUCCESS", "FAILURE"))
        c.reset(inst.children[0], completed)
        c.set(flag, m.FALSE, completed)
        return m.ite(ticks, result, c.S(otherwise))

    def halt(self, c: TickContext, inst: Instance, g: Expr) -> None:
        c.reset_children(inst, g)


PRECONDITION = PreconditionCompiler()
