"""WhileDoElse (BT.CPP src/controls/while_do_else_node.cpp).

Ticks the condition every tick. RUNNING is returned; SUCCESS resets the else-branch and
ticks the do-branch; FAILURE resets the do-branch and ticks the else-branch (with two
children the result is FAILURE). A RUNNING branch is returned as is, a completed one
resets all children. A SKIPPED condition leaves the result IDLE, which BT.CPP rejects
(a run-time error).
"""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext
from btverify.instance import Instance
from btverify.ir.expr import Expr


class WhileDoElseCompiler(NodeCompiler):
    source = "src/controls/while_do_else_node.cpp"

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        m = c.m
        children = inst.children
        three = len(children) == 3
        c.set_status(inst, c.S("RUNNING"), g)
        cond = c.tick(children[0], g)
        c.error("WhileDoElse: the condition returned SKIPPED (status IDLE is not allowed)",
                m.and_(g, c.is_(cond, "SKIPPED")), inst.node.location)
        do = m.and_(g, c.is_(cond, "SUCCESS"))
        otherwise = m.and_(g, c.is_(cond, "FAILURE"))
        if three:
            c.reset(children[2], do)
        do_result = c.tick(children[1], do)
        if three:
            c.reset(children[1], otherwise)
            else_result = c.tick(children[2], otherwise)
        else:
            else_result = c.S("FAILURE")
        status = m.ite(do, do_result, else_result)
        completed = m.and_(m.or_(do, otherwise), m.not_(c.is_(status, "RUNNING")))
        c.reset_children(inst, completed)
        return m.ite(m.or_(do, otherwise), status, c.S("RUNNING"))


WHILE_DO_ELSE = WhileDoElseCompiler()
