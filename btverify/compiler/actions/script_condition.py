"""ScriptCondition (BT.CPP include/behaviortree_cpp/actions/script_condition.h; port
`code`): SUCCESS when the script's value is true, else FAILURE."""

from __future__ import annotations

from btverify.compiler.actions.script import code_of
from btverify.compiler.context import NodeCompiler, TickContext
from btverify.instance import Instance
from btverify.ir.expr import Expr


class ScriptConditionLeaf(NodeCompiler):
    source = "include/behaviortree_cpp/actions/script_condition.h"

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        holds = c.scripts.run_condition(inst, code_of(inst), g)
        return c.m.ite(holds, c.S("SUCCESS"), c.S("FAILURE"))


SCRIPT_CONDITION = ScriptConditionLeaf()
