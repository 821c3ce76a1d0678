"""Switch2 .. Switch6 (BT.CPP include/behaviortree_cpp/controls/switch_node.h).

Each tick reads `variable`; the first `case_i` equal to it selects child i-1, otherwise
the last child (the default; also when `variable` cannot be read: an entry without a
value). A different child that was RUNNING is halted first; then
the selected child is ticked. RUNNING is remembered, SKIPPED returned as is, a completed
result resets all children. The node does not set itself RUNNING before its child.
"""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext
from btverify.compiler.variables import NodeMemory
from btverify.instance import Instance
from btverify.ir.expr import Expr, IntSort


class SwitchCompiler(NodeCompiler):
    source = "include/behaviortree_cpp/controls/switch_node.h"

    def __init__(self, cases: int):
        self.cases = cases

    def declare(self, c: TickContext, inst: Instance) -> None:
        c.state(NodeMemory(inst.uid, "running_child"), IntSort(-1, self.cases),
                f"running child of {inst.path}", -1, inst.node.location)

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        m = c.m
        if len(inst.children) != self.cases + 1:
            c.error(f"{inst.id} needs {self.cases + 1} children", g, inst.node.location)
        variable = inst.node.port("variable")
        matches: list[tuple[Expr, Expr]] = []
        if variable is not None:
            value, readable = c.scripts.port_reading(inst, variable)
            for k in range(self.cases):
                case = inst.node.port(f"case_{k + 1}")
                if case is not None:
                    same = c.scripts.matches(value, case, m.and_(g, readable),
                                             inst.node.location)
                    matches.append((m.and_(readable, same), m.const(k)))
        selected = m.ite_chain(matches, m.const(self.cases))
        running = f"running_child.{inst.uid}"
        before = c.get(running)
        for k, child in enumerate(inst.children):
            c.reset(child, m.and_(g, m.eq(before, m.const(k)), m.not_(m.eq(selected, m.const(k)))))
        results = []
        for k, child in enumerate(inst.children):
            ticks = m.and_(g, m.eq(selected, m.const(k)))
            results.append((ticks, c.tick(child, ticks)))
        result = m.ite_chain(results[:-1], results[-1][1])
        c.set(running, m.ite(c.is_(result, "RUNNING"), selected, m.const(-1)), g)
        c.reset_children(inst, m.and_(g, c.is_(result, "SUCCESS", "FAILURE")))
        return result

    def halt(self, c: TickContext, inst: Instance, g: Expr) -> None:
        c.set(f"running_child.{inst.uid}", c.m.const(-1), g)
        c.reset_children(inst, g)


SWITCHES = {f"Switch{n}": SwitchCompiler(n) for n in range(2, 7)}
