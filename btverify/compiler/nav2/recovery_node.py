"""RecoveryNode (Nav2 nav2_behavior_tree/plugins/control/recovery_node.cpp, main
d64b6164): the executor's `btverify.executor.nav2.recovery_node`, symbolically.

State: `index.<uid>` (0 the action, 1 the recovery) and `retries.<uid>` (recoveries
that succeeded, 0..number_of_retries). The loop of one tick is unrolled: each round is
an action step then a recovery step; a round that continues has counted one more retry,
so number_of_retries + 1 rounds cover every tick. `number_of_retries` must be a literal.
"""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext, literal_int
from btverify.errors import InputError
from btverify.instance import Instance
from btverify.ir.expr import Expr


def retries(inst: Instance) -> int:
    value = literal_int(inst, "number_of_retries", 1)
    if value < 0:
        raise InputError(f"RecoveryNode: number_of_retries=\"{value}\" is negative (Nav2 reads "
                         "it as an unsigned int and keeps 1)", inst.node.location,
                         hint="write a count of retries, 0 or more")
    return value


class RecoveryNodeCompiler(NodeCompiler):
    source = "nav2_behavior_tree/plugins/control/recovery_node.cpp"

    def declare(self, c: TickContext, inst: Instance) -> None:
        c.int_state(inst, "index", 1, "child being ticked (0 action, 1 recovery)")
        c.int_state(inst, "retries", retries(inst), "recoveries that succeeded")

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        m = c.m
        if len(inst.children) != 2:
            c.error(f"Recovery Node '{inst.name}' must only have 2 children.", g,
                    inst.node.location)
            return c.S("FAILURE")
        c.set_status(inst, c.S("RUNNING"), g)
        limit = m.const(retries(inst))
        index, count = f"index.{inst.uid}", f"retries.{inst.uid}"
        action, recovery = inst.children
        outcomes: list[tuple[Expr, Expr]] = []
        at = g
        for _ in range(retries(inst) + 1):
            on_recovery = m.and_(at, m.eq(c.get(index), m.const(1)))
            acting = m.and_(at, m.eq(c.get(index), m.const(0)))
            result = c.tick(action, acting)
            skipped = m.and_(acting, c.is_(result, "SKIPPED"))
            succeeded = m.and_(acting, c.is_(result, "SUCCESS"))
            failed = m.and_(acting, c.is_(result, "FAILURE"))
            retry = m.and_(failed, m.lt(c.get(count), limit))
            gives_up = m.and_(failed, m.not_(m.lt(c.get(count), limit)))
            c.reset(recovery, succeeded)
            self._reset(c, inst, m.or_(skipped, succeeded, gives_up))
            c.reset(action, retry)
            c.set(index, m.const(1), retry)
            outcomes += [(skipped, c.S("SKIPPED")), (succeeded, c.S("SUCCESS")),
                         (m.and_(acting, c.is_(result, "RUNNING")), c.S("RUNNING")),
                         (gives_up, c.S("FAILURE"))]
            recovering = m.or_(on_recovery, retry)
            result = c.tick(recovery, recovering)
            skipped = m.and_(recovering, c.is_(result, "SKIPPED"))
            succeeded = m.and_(recovering, c.is_(result, "SUCCESS"))
            failed = m.and_(recovering, c.is_(result, "FAILURE"))
            c.reset(recovery, m.or_(skipped, succeeded))
            c.set(index, m.const(0), m.or_(skipped, succeeded))
            c.set(count, m.add(c.get(count), m.const(1)), succeeded)
            self._reset(c, inst, failed)
            outcomes += [(skipped, c.S("FAILURE")), (failed, c.S("FAILURE")),
                         (m.and_(recovering, c.is_(result, "RUNNING")), c.S("RUNNING"))]
            at = succeeded
        self._reset(c, inst, at)
        return m.ite_chain(outcomes, c.S("FAILURE"))

    @staticmethod
    def _reset(c: TickContext, inst: Instance, g: Expr) -> None:
        """RecoveryNode::halt() called from its own tick: children halted, status IDLE,
        retry count and index 0 (no halt event, no `_onHalted`)."""
        c.reset_children(inst, g)
        c.set_status(inst, c.S("IDLE"), g)
        c.set(f"retries.{inst.uid}", c.m.const(0), g)
        c.set(f"index.{inst.uid}", c.m.const(0), g)

    def halt(self, c: TickContext, inst: Instance, g: Expr) -> None:
        self._reset(c, inst, g)


RECOVERY_NODE = RecoveryNodeCompiler()
