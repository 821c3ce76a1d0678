"""Havoc control: a node with children whose semantics btverify does not know.

A sound over-approximation of every control node or decorator that ticks each child at
most once per tick. In each tick it ticks an ordered selection of its children (any
subset, any order: up to n inputs of `havoc_order(n)`, "none" ending the selection),
may halt each child it ticks right before ticking it, may halt each child that is not
IDLE at the end (BT.CPP `haltChild`: halt it if RUNNING, then IDLE), and returns any
status a tick may return (RUNNING, SUCCESS, FAILURE, SKIPPED). Its `halt()` is
`ControlNode::halt` / `DecoratorNode::halt` (reset every child), as every node built on
them does; a decorator instance's completed child is reset after the tick by
`TickContext.tick`, as `DecoratorNode::executeTick` does. Not covered: a node that ticks
a child twice in one tick (a retry loop inside the tick).

Every choice is an input `choice.<uid>`, read only where it matters (a later position
of the selection only when the earlier one chose a child, a halt only of a child that is
not IDLE), in the order the executor's havoc control (`btverify.executor.controls.
havoc`) asks the same questions.
"""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext
from btverify.compiler.variables import Choice
from btverify.havoc import NOTHING, RESULTS, havoc_order, tick_name
from btverify.instance import Instance
from btverify.ir.expr import BOOL, EnumSort, Expr


HAVOC_RESULT = EnumSort("havoc_result", RESULTS)


class HavocControlCompiler(NodeCompiler):
    source = "(no source: what a control node or decorator may do in one tick)"

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        m = c.m
        sort = havoc_order(len(inst.children))
        site = Choice(inst.uid)
        active = g
        chosen: list[list[Expr]] = [[] for _ in inst.children]
        for k in range(len(inst.children)):
            position = c.input(site, sort, f"child ticked {k + 1}. by {inst.path} (havoc)",
                               active)
            for i, child in enumerate(inst.children):
                picked = m.and_(active, m.eq(position, m.const(tick_name(i), sort)))
                c.require(m.implies(picked, m.not_(m.or_(*chosen[i]))))
                chosen[i].append(picked)
                self._may_halt(c, inst, child, picked, "before its tick")
                c.tick(child, picked)
            active = m.and_(active, m.not_(m.eq(position, m.const(NOTHING, sort))))
        for child in inst.children:
            self._may_halt(c, inst, child, g, "at the end")
        result = c.input(site, HAVOC_RESULT, f"result of {inst.path} (havoc)", g)
        return m.ite_chain([(m.eq(result, m.const(s, HAVOC_RESULT)), c.S(s))
                            for s in RESULTS[:-1]], c.S(RESULTS[-1]))

    @staticmethod
    def _may_halt(c: TickContext, inst: Instance, child: Instance, g: Expr,
                  when: str) -> None:
        m = c.m
        asked = m.and_(g, m.not_(c.is_(c.status(child), "IDLE")))
        if asked.is_false:
            return
        halts = c.input(Choice(inst.uid), BOOL,
                        f"{inst.path} halts {child.path} {when} (havoc)", asked)
        c.reset(child, m.and_(asked, halts))


HAVOC_CONTROL = HavocControlCompiler()
