"""AlwaysSuccess and AlwaysFailure (BT.CPP include/behaviortree_cpp/actions/
always_success_node.h, always_failure_node.h): return SUCCESS / FAILURE, no state."""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext
from btverify.instance import Instance
from btverify.ir.expr import Expr


class ConstantLeaf(NodeCompiler):
    def __init__(self, status: str, source: str):
        self.status = status
        self.source = source

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        return c.S(self.status)


ALWAYS_SUCCESS = ConstantLeaf("SUCCESS", "include/behaviortree_cpp/actions/always_success_node.h")
ALWAYS_FAILURE = ConstantLeaf("FAILURE", "include/behaviortree_cpp/actions/always_failure_node.h")
