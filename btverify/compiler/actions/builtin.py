"""The builtin leaves: AlwaysSuccess, AlwaysFailure, Script, ScriptCondition,
SetBlackboard, Sleep (BT.CPP include/behaviortree_cpp/actions/always_success_node.h,
always_failure_node.h, script_node.h, script_condition.h, set_blackboard_node.h,
src/actions/sleep_node.cpp).
"""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext, literal_int
from btverify.compiler.decorators.timers import timer_ticks
from btverify.errors import InputError
from btverify.instance import Instance
from btverify.ir.expr import Expr


class ConstantLeaf(NodeCompiler):
    def __init__(self, status: str, source: str):
        self.status = status
        self.source = source

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        return c.S(self.status)


class ScriptLeaf(NodeCompiler):
    """`Script` runs `code` and succeeds; `ScriptCondition` returns its truth."""

    def __init__(self, condition: bool, source: str):
        self.condition = condition
        self.source = source

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        code = inst.node.port("code")
        if code is None:
            raise InputError(f"{inst.id} needs the port code", inst.node.location)
        holds = c.scripts.run_condition(inst, code, g)
        if not self.condition:
            return c.S("SUCCESS")
        return c.m.ite(holds, c.S("SUCCESS"), c.S("FAILURE"))


class SetBlackboardLeaf(NodeCompiler):
    source = "include/behaviortree_cpp/actions/set_blackboard_node.h"

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        key = inst.node.port("output_key")
        value = inst.node.port("value")
        if key is None or value is None:
            raise InputError("SetBlackboard needs the ports output_key and value",
                             inst.node.location)
        c.scripts.set_entry(inst, key, value, g)
        return c.S("SUCCESS")


class SleepLeaf(NodeCompiler):
    """A stateful action: `msec` <= 0 succeeds at once; otherwise RUNNING until its
    timer fires (counted in ticks, see `decorators.timers`), then SUCCESS."""

    source = "src/actions/sleep_node.cpp"

    def __init__(self, period_ms: int):
        self.period_ms = period_ms

    def ticks(self, inst: Instance) -> int:
        ms = literal_int(inst, "msec", None)
        return 0 if ms <= 0 else timer_ticks(ms, self.period_ms)

    def declare(self, c: TickContext, inst: Instance) -> None:
        if self.ticks(inst):
            c.int_state(inst, "timer", self.ticks(inst), "ticks until the timer fires")

    def boundary(self, c: TickContext, inst: Instance) -> Expr:
        m = c.m
        if not self.ticks(inst):
            return m.FALSE
        name = f"timer.{inst.uid}"
        pending = m.lt(m.const(0), c.get(name))
        c.set(name, m.sub(c.get(name), m.const(1)), pending)
        return m.and_(pending, m.eq(c.get(name), m.const(0)))

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        m = c.m
        k = self.ticks(inst)
        if not k:
            return c.S("SUCCESS")
        status = c.status(inst)
        name = f"timer.{inst.uid}"
        starts = m.and_(g, c.is_(status, "IDLE"))
        waiting = m.lt(m.const(0), c.get(name))
        c.set(name, m.const(k), starts)
        return m.ite_chain([(c.is_(status, "IDLE"), c.S("RUNNING")),
                            (c.is_(status, "RUNNING"),
                             m.ite(waiting, c.S("RUNNING"), c.S("SUCCESS")))], status)

    def halt(self, c: TickContext, inst: Instance, g: Expr) -> None:
        if self.ticks(inst):
            c.set(f"timer.{inst.uid}", c.m.const(0), g)


ALWAYS_SUCCESS = ConstantLeaf("SUCCESS", "include/behaviortree_cpp/actions/always_success_node.h")
ALWAYS_FAILURE = ConstantLeaf("FAILURE", "include/behaviortree_cpp/actions/always_failure_node.h")
SCRIPT = ScriptLeaf(False, "include/behaviortree_cpp/actions/script_node.h")
SCRIPT_CONDITION = ScriptLeaf(True, "include/behaviortree_cpp/actions/script_condition.h")
SET_BLACKBOARD = SetBlackboardLeaf()
