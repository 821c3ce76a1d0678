"""GoalUpdater (Nav2 nav2_behavior_tree/plugins/decorator/goal_updater_node.cpp): main
d64b6164 (`GOAL_UPDATER`) and Humble 4cefd255 (`GOAL_UPDATER_HUMBLE`); the executor's
`btverify.executor.nav2.goal_updater`, symbolically: every tick each output port that
points at an entry gets any value of the entry's domain (an input `write.<uid>.<port>`,
as a leaf without a model writes), then the child is ticked."""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext
from btverify.compiler.variables import PortWrite
from btverify.executor.nav2.goal_updater import OUTPUTS_HUMBLE, OUTPUTS_MAIN
from btverify.instance import Instance
from btverify.ir.expr import Expr


class GoalUpdaterCompiler(NodeCompiler):
    source = "nav2_behavior_tree/plugins/decorator/goal_updater_node.cpp"

    def __init__(self, outputs: tuple[str, ...]):
        self.outputs = outputs

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        scripts = c.scripts
        for port in self.outputs:
            text = inst.node.port(port)
            entry = None if text is None else scripts.port_entry(inst, text)
            if entry is None:
                continue
            sort = scripts.entries.variable(entry, inst.node.location).sort
            written = c.input(PortWrite(inst.uid, port), sort,
                              f"goal {inst.path} writes to {port}", g)
            scripts.stores.cpp_store(entry, written, scripts.written_type(inst, port, written),
                                     scripts.is_local(inst, text, entry), g,
                                     inst.node.location)
        return c.tick(inst.children[0], g)


GOAL_UPDATER = GoalUpdaterCompiler(OUTPUTS_MAIN)
GOAL_UPDATER_HUMBLE = GoalUpdaterCompiler(OUTPUTS_HUMBLE)
