"""The stateless decorators: Inverter, ForceSuccess, ForceFailure,
KeepRunningUntilFailure (BT.CPP src/decorators/inverter_node.cpp,
include/behaviortree_cpp/decorators/force_success_node.h, force_failure_node.h,
keep_running_until_failure_node.h).

Each sets itself RUNNING, ticks its child and maps the child's result; the completed
child is reset by `DecoratorNode::executeTick` (see `TickContext.tick`).
"""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext
from btverify.instance import Instance
from btverify.ir.expr import Expr


class MappingDecorator(NodeCompiler):
    """`mapping`: child result -> own result; results not listed pass through."""

    def __init__(self, mapping: dict[str, str], source: str):
        self.mapping = mapping
        self.source = source

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        c.set_status(inst, c.S("RUNNING"), g)
        result = c.tick(inst.children[0], g)
        return c.m.ite_chain([(c.is_(result, child), c.S(own))
                              for child, own in self.mapping.items()], result)


INVERTER = MappingDecorator({"SUCCESS": "FAILURE", "FAILURE": "SUCCESS"},
                            "src/decorators/inverter_node.cpp")
FORCE_SUCCESS = MappingDecorator({"FAILURE": "SUCCESS"},
                                 "include/behaviortree_cpp/decorators/force_success_node.h")
FORCE_FAILURE = MappingDecorator({"SUCCESS": "FAILURE"},
                                 "include/behaviortree_cpp/decorators/force_failure_node.h")
KEEP_RUNNING_UNTIL_FAILURE = MappingDecorator(
    {"SUCCESS": "RUNNING", "SKIPPED": "RUNNING"},
    "include/behaviortree_cpp/decorators/keep_running_until_failure_node.h")
