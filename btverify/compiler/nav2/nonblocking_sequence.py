"""NonblockingSequence (Nav2 nav2_behavior_tree/plugins/control/nonblocking_sequence.cpp,
main d64b6164): the executor's `btverify.executor.nav2.nonblocking_sequence`,
symbolically. No memory: every child is ticked every tick until one fails; a SKIPPED
child is a run-time error."""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext
from btverify.instance import Instance
from btverify.ir.expr import Expr


class NonblockingSequenceCompiler(NodeCompiler):
    source = "nav2_behavior_tree/plugins/control/nonblocking_sequence.cpp"

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        m = c.m
        at, all_success = g, m.TRUE
        failures = []
        for child in inst.children:
            result = c.tick(child, at)
            fails = m.and_(at, c.is_(result, "FAILURE"))
            c.error("Invalid node status. Received status SKIPPED"
                    f"from child {child.name}", m.and_(at, c.is_(result, "SKIPPED")),
                    inst.node.location)
            failures.append(fails)
            all_success = m.and_(all_success, c.is_(result, "SUCCESS"))
            at = m.and_(at, c.is_(result, "SUCCESS", "RUNNING"))
        failed = m.or_(*failures)
        succeeded = m.and_(at, all_success)
        c.reset_children(inst, m.or_(failed, succeeded))
        return m.ite(failed, c.S("FAILURE"), m.ite(succeeded, c.S("SUCCESS"), c.S("RUNNING")))


NONBLOCKING_SEQUENCE = NonblockingSequenceCompiler()
