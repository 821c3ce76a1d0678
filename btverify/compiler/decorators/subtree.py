"""SubTree (BT.CPP src/decorators/subtree_node.cpp).

Sets itself RUNNING, ticks the root of the tree it instantiates and returns its result;
the completed root is reset (by `DecoratorNode::executeTick`). Its blackboard scope is
handled where keys are resolved (`btverify.compiler.scripts`).
"""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext
from btverify.instance import Instance
from btverify.ir.expr import Expr


class SubTreeCompiler(NodeCompiler):
    source = "src/decorators/subtree_node.cpp"

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        if not inst.children:
            return c.S("SUCCESS")
        c.set_status(inst, c.S("RUNNING"), g)
        return c.tick(inst.children[0], g)


SUBTREE = SubTreeCompiler()
