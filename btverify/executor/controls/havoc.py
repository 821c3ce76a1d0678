"""Havoc control: a node with children whose semantics btverify does not know, run as
the compiler over-approximates it (`btverify.compiler.controls.havoc`).

No BT.CPP source: each tick, the oracle chooses which children it ticks and in what
order, which it halts (`haltChild`), and the status it returns. Halting it is
`ControlNode::halt` (src/control_node.cpp) or, for a decorator instance,
`DecoratorNode::halt` (src/decorator_node.cpp): every child reset.
"""

from __future__ import annotations

from btverify.havoc import NOTHING, RESULTS, havoc_order, tick_name
from btverify.document import NodeKind
from btverify.executor.node import ControlNode, DecoratorNode, TreeNode
from btverify.executor.status import Status

_HALTS = [False, True]


class _Havoc:
    """The choices of a havoc node, asked of `oracle` (`outcome(instance, allowed)`, as
    a leaf model's are) in the compiler's order: the children to tick, in order, each
    at most once (only those not yet ticked are offered; "none" ends the selection),
    whether to halt each one before its tick (when not IDLE), then whether to halt
    each child that is not IDLE, then the result."""

    oracle = None

    def tick(self: "_Havoc | TreeNode") -> Status:
        remaining = list(havoc_order(len(self.children)).values())
        ticks = {tick_name(i): child for i, child in enumerate(self.children)}
        for _ in self.children:
            picked = self.oracle.outcome(self.instance, remaining)
            if picked == NOTHING:
                break
            remaining.remove(picked)
            self._may_halt(ticks[picked])
            ticks[picked].execute_tick()
        for child in self.children:
            self._may_halt(child)
        return Status[self.oracle.outcome(self.instance, list(RESULTS))]

    def _may_halt(self: "_Havoc | TreeNode", child: TreeNode) -> None:
        """BT.CPP `haltChild`, if the oracle says so (asked only of a child not IDLE)."""
        if child.status is Status.IDLE or not self.oracle.outcome(self.instance, _HALTS):
            return
        if child.status is Status.RUNNING:
            child.halt_node()
        child.reset_status()


class HavocControl(_Havoc, ControlNode):
    pass


class HavocDecorator(_Havoc, DecoratorNode):
    pass


def havoc_node(instance, context, oracle) -> TreeNode:
    """The havoc node of `instance` (a decorator instance gets the decorator form)."""
    cls = HavocDecorator if instance.kind is NodeKind.DECORATOR else HavocControl
    node = cls(instance, context)
    node.oracle = oracle
    return node
