"""Decorators that map their child's result: set RUNNING, tick the child, map the
result (`mapping`; results not listed pass through). The completed child is reset by
`DecoratorNode::executeTick` (see `TickContext.tick`). Inverter, ForceSuccess,
ForceFailure and KeepRunningUntilFailure are instances, one module each.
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
