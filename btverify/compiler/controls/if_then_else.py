"""IfThenElse (BT.CPP src/controls/if_then_else_node.cpp).

While no branch is active it ticks the condition (child 0): RUNNING is returned,
SUCCESS selects branch 1, FAILURE branch 2 or, with two children, returns FAILURE
without resetting anything. The selected branch is ticked; while it runs the condition
is not re-ticked; when it completes everything is reset. A SKIPPED condition is a
run-time error ("Something unexpected happened in IfThenElseNode").
"""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext
from btverify.instance import Instance
from btverify.ir.expr import Expr


class IfThenElseCompiler(NodeCompiler):
    source = "src/controls/if_then_else_node.cpp"

    def declare(self, c: TickContext, inst: Instance) -> None:
        c.int_state(inst, "branch", len(inst.children) - 1, "active branch")

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        m = c.m
        three = len(inst.children) == 3
        branch = f"branch.{inst.uid}"
        c.set_status(inst, c.S("RUNNING"), g)
        active = c.get(branch)
        choosing = m.and_(g, m.eq(active, m.const(0)))
        cond = c.tick(inst.children[0], choosing)
        c.error("Something unexpected happened in IfThenElseNode",
                m.and_(choosing, c.is_(cond, "SKIPPED")), inst.node.location)
        then_now = m.and_(choosing, c.is_(cond, "SUCCESS"))
        else_now = m.and_(choosing, c.is_(cond, "FAILURE"))
        c.set(branch, m.const(1), then_now)
        if three:
            c.set(branch, m.const(2), else_now)
        selected = c.get(branch)
        results = []
        completes = []
        for k, child in enumerate(inst.children[1:], start=1):
            ticks = m.and_(g, m.eq(selected, m.const(k)))
            result = c.tick(child, ticks)
            results.append((ticks, result))
            completes.append(m.and_(ticks, m.not_(c.is_(result, "RUNNING"))))
        done = m.or_(*completes)
        c.reset_children(inst, done)
        c.set(branch, m.const(0), done)
        outcome = m.ite_chain(results, c.S("RUNNING"))
        if not three:
            outcome = m.ite(else_now, c.S("FAILURE"), outcome)
        return m.ite(m.and_(choosing, c.is_(cond, "RUNNING")), c.S("RUNNING"), outcome)

    def halt(self, c: TickContext, inst: Instance, g: Expr) -> None:
        c.set(f"branch.{inst.uid}", c.m.const(0), g)
        c.reset_children(inst, g)


IF_THEN_ELSE = IfThenElseCompiler()
