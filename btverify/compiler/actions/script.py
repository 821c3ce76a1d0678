"""Script (BT.CPP include/behaviortree_cpp/actions/script_node.h; port `code`): runs the
script on the node's blackboard scope and returns SUCCESS (a script error is a run-time
error of the tick, `btverify.compiler.scripts`)."""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext
from btverify.errors import InputError
from btverify.instance import Instance
from btverify.ir.expr import Expr


def code_of(inst: Instance) -> str:
    code = inst.node.port("code")
    if code is None:
        raise InputError(f"{inst.id} needs the port code", inst.node.location)
    return code


class ScriptLeaf(NodeCompiler):
    source = "include/behaviortree_cpp/actions/script_node.h"

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        c.scripts.run(inst.scope, code_of(inst), g, inst.node.location)
        return c.S("SUCCESS")


SCRIPT = ScriptLeaf()
